#include "lsma/core/state_archive.hpp"

#include <zlib.h>

#include <bit>
#include <cstring>

#include "lsma/core/error.hpp"

namespace lsma {

static_assert(sizeof(long) == 8 && sizeof(int) == 4, "i64 records are longs, i32 ints");

namespace {

constexpr char magic[8] = {'L', 'S', 'M', 'A', 'C', 'K', 'P', 'T'};

std::size_t type_size(char type) {
  switch (type) {
    case 'd':
    case 'q':
      return 8;
    case 'i':
      return 4;
    case 'b':
      return 1;
    default:
      return 0;
  }
}

const char* type_name(char type) {
  switch (type) {
    case 'd':
      return "f64";
    case 'q':
      return "i64";
    case 'i':
      return "i32";
    default:
      return "u8";
  }
}

// Values are stored little-endian: on a big-endian host each one is reversed on the way in
// and out (the archive is the same bytes on every machine).
void to_little_endian(char* p, std::size_t size, std::size_t count) {
  if constexpr (std::endian::native == std::endian::little) return;
  for (std::size_t k = 0; k < count; ++k, p += size)
    for (std::size_t a = 0, b = size - 1; a < b; ++a, --b) std::swap(p[a], p[b]);
}

template <class T>
void append_scalar(std::string& s, T x) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  to_little_endian(b, sizeof(T), 1);
  s.append(b, sizeof(T));
}

template <class T>
T read_scalar(const std::string& s, std::size_t at) {
  char b[sizeof(T)];
  std::memcpy(b, s.data() + at, sizeof(T));
  to_little_endian(b, sizeof(T), 1);
  T x;
  std::memcpy(&x, b, sizeof(T));
  return x;
}

std::uint32_t crc_of(const char* p, std::size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n > 0) {  // crc32 takes a uInt length
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(p), chunk);
    p += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace

void StateWriter::add(std::string_view name, char type, const void* data, std::size_t count) {
  LSMA_REQUIRE(!name.empty() && name.size() < 65536, "state archive: bad record name");
  append_scalar<std::uint16_t>(records_, static_cast<std::uint16_t>(name.size()));
  records_.append(name);
  records_.push_back(type);
  append_scalar<std::uint64_t>(records_, count);
  const std::size_t size = type_size(type), at = records_.size();
  if (count > 0) records_.append(static_cast<const char*>(data), size * count);
  to_little_endian(records_.data() + at, size, count);
  ++count_;
}

void StateWriter::copy(const StateReader& in, std::string_view name) {
  const StateReader::Record& r = in.find(name);
  // The values as they are stored (little-endian): appended without conversion.
  LSMA_REQUIRE(!name.empty() && name.size() < 65536, "state archive: bad record name");
  append_scalar<std::uint16_t>(records_, static_cast<std::uint16_t>(name.size()));
  records_.append(name);
  records_.push_back(r.type);
  append_scalar<std::uint64_t>(records_, r.count);
  records_.append(in.bytes_, r.offset, type_size(r.type) * r.count);
  ++count_;
}

std::string StateWriter::bytes() const {
  std::string s(magic, sizeof magic);
  append_scalar<std::uint32_t>(s, state_archive_version);
  append_scalar<std::uint32_t>(s, count_);
  s += records_;
  append_scalar<std::uint32_t>(s, crc_of(s.data(), s.size()));
  return s;
}

StateReader::StateReader(std::string bytes, std::string source)
    : bytes_(std::move(bytes)), source_(std::move(source)) {
  const std::size_t n = bytes_.size();
  if (n < sizeof magic + 12 || std::memcmp(bytes_.data(), magic, sizeof magic) != 0)
    throw InputError(source_ + ": not an lsma checkpoint (its first bytes are not LSMACKPT)");
  const auto version = read_scalar<std::uint32_t>(bytes_, 8);
  if (version != state_archive_version)
    throw InputError(source_ + ": checkpoint format version " + std::to_string(version) +
                     "; this lsma reads version " + std::to_string(state_archive_version));
  if (read_scalar<std::uint32_t>(bytes_, n - 4) != crc_of(bytes_.data(), n - 4))
    throw InputError(source_ +
                     ": the checkpoint's checksum does not match its contents (the file is "
                     "corrupt or truncated)");
  const auto records = read_scalar<std::uint32_t>(bytes_, 12);
  std::size_t at = 16;
  const std::size_t end = n - 4;
  auto corrupt = [&] {
    return InputError(source_ + ": the checkpoint's records run past its end (corrupt file)");
  };
  for (std::uint32_t r = 0; r < records; ++r) {
    if (at + 2 > end) throw corrupt();
    const auto len = read_scalar<std::uint16_t>(bytes_, at);
    at += 2;
    if (at + len + 9 > end) throw corrupt();
    std::string name = bytes_.substr(at, len);
    at += len;
    const char type = bytes_[at++];
    const auto count = read_scalar<std::uint64_t>(bytes_, at);
    at += 8;
    const std::size_t size = type_size(type);
    if (size == 0 || count > (end - at) / size) throw corrupt();
    index_[name] = Record{type, count, at};
    order_.push_back(std::move(name));
    at += size * count;
  }
  if (at != end) throw corrupt();
}

const StateReader::Record& StateReader::find(std::string_view name) const {
  const auto it = index_.find(name);
  if (it == index_.end())
    throw InputError(source_ + ": the checkpoint has no record '" + std::string(name) +
                     "' (written by another kind of run or another version of lsma)");
  return it->second;
}

long StateReader::count(std::string_view name) const { return static_cast<long>(find(name).count); }

const StateReader::Record& StateReader::find(std::string_view name, char type,
                                             long expected) const {
  const Record& r = find(name);
  if (r.type != type)
    throw InputError(source_ + ": checkpoint record '" + std::string(name) + "' holds " +
                     type_name(r.type) + " values, this run reads " + type_name(type));
  if (expected >= 0 && r.count != static_cast<std::uint64_t>(expected))
    throw InputError(source_ + ": checkpoint record '" + std::string(name) + "' has " +
                     std::to_string(r.count) + " values where this run has " +
                     std::to_string(expected) +
                     " (the checkpoint belongs to another deck or mesh)");
  return r;
}

void StateReader::copy(const Record& r, void* out) const {
  if (r.count == 0) return;  // out may be an empty vector's null data()
  const std::size_t size = type_size(r.type);
  std::memcpy(out, bytes_.data() + r.offset, size * r.count);
  to_little_endian(static_cast<char*>(out), size, r.count);
}

template <class T>
void StateReader::values(std::string_view name, char type, std::vector<T>& v, long expected) const {
  const Record& r = find(name, type, expected);
  v.resize(r.count);
  copy(r, v.data());
}

template <class T>
T StateReader::scalar(std::string_view name, char type) const {
  T x;
  copy(find(name, type, 1), &x);
  return x;
}

void StateReader::get(std::string_view name, std::vector<double>& v, long expected) const {
  values(name, 'd', v, expected);
}
void StateReader::get(std::string_view name, std::vector<long>& v, long expected) const {
  values(name, 'q', v, expected);
}
void StateReader::get(std::string_view name, std::vector<int>& v, long expected) const {
  values(name, 'i', v, expected);
}
void StateReader::get(std::string_view name, std::vector<std::uint8_t>& v, long expected) const {
  values(name, 'b', v, expected);
}
void StateReader::get(std::string_view name, std::vector<char>& v, long expected) const {
  values(name, 'b', v, expected);
}
double StateReader::get_double(std::string_view name) const { return scalar<double>(name, 'd'); }
long StateReader::get_long(std::string_view name) const { return scalar<long>(name, 'q'); }
int StateReader::get_int(std::string_view name) const { return scalar<int>(name, 'i'); }
bool StateReader::get_bool(std::string_view name) const {
  return scalar<std::uint8_t>(name, 'b') != 0;
}
std::string StateReader::get_text(std::string_view name) const {
  const Record& r = find(name, 'b', -1);
  return bytes_.substr(r.offset, r.count);
}

}  // namespace lsma
