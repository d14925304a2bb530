// A run's state as named, typed arrays: what a checkpoint holds (docs/checkpoint.md).
// Each stateful part of a run (the integrator, the fracture, the walls, the ledger's checks,
// the run loop) writes its members under its own prefix ("dynamics.", "fracture.", ...) and
// reads them back by name, so that records can be checked one by one (a wrong length names
// the record) and their order does not matter.
//
// The bytes, little-endian on every host:
//   "LSMACKPT"                     8 bytes, the magic
//   u32 version                    state_archive_version
//   u32 N                          the number of records
//   N records:  u16 L, L bytes of name (ASCII), u8 type ('d' f64, 'q' i64, 'i' i32,
//               'b' u8), u64 count, count values
//   u32 CRC-32 of all bytes before it (zlib's crc32, the ISO-HDLC polynomial)
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace lsma {

inline constexpr std::uint32_t state_archive_version = 2;

class StateReader;

class StateWriter {
 public:
  void put(std::string_view name, const std::vector<double>& v) {
    add(name, 'd', v.data(), v.size());
  }
  void put(std::string_view name, const std::vector<long>& v) {
    add(name, 'q', v.data(), v.size());
  }
  void put(std::string_view name, const std::vector<int>& v) { add(name, 'i', v.data(), v.size()); }
  void put(std::string_view name, const std::vector<std::uint8_t>& v) {
    add(name, 'b', v.data(), v.size());
  }
  void put(std::string_view name, const std::vector<char>& v) {
    add(name, 'b', v.data(), v.size());
  }
  void put(std::string_view name, double x) { add(name, 'd', &x, 1); }
  void put(std::string_view name, long x) { add(name, 'q', &x, 1); }
  void put(std::string_view name, int x) { add(name, 'i', &x, 1); }
  void put(std::string_view name, bool x) {
    const std::uint8_t b = x ? 1 : 0;
    add(name, 'b', &b, 1);
  }
  void put(std::string_view name, std::string_view text) {
    add(name, 'b', text.data(), text.size());
  }
  /// Appends record `name` of `in` as it is there (a checkpoint assembled from another
  /// archive's records: parallel/distributed_checkpoint.hpp). InputError if `in` lacks it.
  void copy(const StateReader& in, std::string_view name);
  /// The archive's bytes: header, records, checksum.
  std::string bytes() const;

 private:
  void add(std::string_view name, char type, const void* data, std::size_t count);
  std::string records_;
  std::uint32_t count_ = 0;
};

class StateReader {
 public:
  /// Checks the magic, the version and the checksum and indexes the records. `source` names
  /// the file in messages. Throws InputError("<source>: ...") when the bytes are not an
  /// archive this version of lsma reads.
  StateReader(std::string bytes, std::string source);

  bool has(std::string_view name) const { return index_.count(std::string(name)) > 0; }
  /// The record's values into v. `expected`: the length the run needs (-1: any). Throws
  /// InputError naming the source and the record when it is missing, of another type or
  /// of another length.
  void get(std::string_view name, std::vector<double>& v, long expected = -1) const;
  void get(std::string_view name, std::vector<long>& v, long expected = -1) const;
  void get(std::string_view name, std::vector<int>& v, long expected = -1) const;
  void get(std::string_view name, std::vector<std::uint8_t>& v, long expected = -1) const;
  void get(std::string_view name, std::vector<char>& v, long expected = -1) const;
  double get_double(std::string_view name) const;
  long get_long(std::string_view name) const;
  int get_int(std::string_view name) const;
  bool get_bool(std::string_view name) const;
  std::string get_text(std::string_view name) const;
  const std::string& source() const { return source_; }
  /// The records' names in the order they were written.
  const std::vector<std::string>& names() const { return order_; }
  /// The number of values of record `name` (InputError if there is none).
  long count(std::string_view name) const;

 private:
  struct Record {
    char type;
    std::uint64_t count;
    std::size_t offset;  // of the first value in bytes_
  };
  const Record& find(std::string_view name, char type, long expected) const;
  void copy(const Record& r, void* out) const;
  template <class T>
  void values(std::string_view name, char type, std::vector<T>& v, long expected) const;
  template <class T>
  T scalar(std::string_view name, char type) const;
  friend class StateWriter;  // copy()
  const Record& find(std::string_view name) const;
  std::string bytes_, source_;
  std::map<std::string, Record, std::less<>> index_;
  std::vector<std::string> order_;
};

}  // namespace lsma
