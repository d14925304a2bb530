// An output file that grows as the run goes (timeseries.csv, breaks.csv): text is gathered
// and handed to the kernel by flush() in one write(2), so that a reader, or a run killed at
// any moment (SIGKILL), sees the file end at a whole flush. The bytes written and their
// CRC-32 are kept, so that a checkpoint can name how far the file had come and a
// continuation can check that the file still holds that part before it cuts it back there.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace lsma {

class StreamedFile {
 public:
  /// Creates (or truncates) `path`.
  explicit StreamedFile(std::string path);
  /// Reopens `path` for a continuation: its first `bytes` must have CRC-32 `crc` (else
  /// InputError naming the file); the rest, written after the checkpoint, is cut off.
  StreamedFile(std::string path, std::uint64_t bytes, std::uint32_t crc);
  StreamedFile(const StreamedFile&) = delete;
  StreamedFile& operator=(const StreamedFile&) = delete;
  ~StreamedFile();

  void add(std::string_view text) { pending_ += text; }
  /// Writes what was added since the last flush (InputError naming the file on failure).
  void flush();
  std::uint64_t bytes() const { return bytes_; }
  std::uint32_t crc() const { return crc_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_, pending_;
  int fd_ = -1;
  std::uint64_t bytes_ = 0;
  std::uint32_t crc_ = 0;
};

}  // namespace lsma
