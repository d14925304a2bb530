#include "lsma/run/streamed_file.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "lsma/core/error.hpp"

namespace lsma {

namespace {

std::uint32_t crc_update(std::uint32_t crc, const char* p, std::size_t n) {
  uLong c = crc;
  while (n > 0) {
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    c = crc32(c, reinterpret_cast<const Bytef*>(p), chunk);
    p += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(c);
}

}  // namespace

StreamedFile::StreamedFile(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path_ + ": cannot write output file: " + std::strerror(errno));
  crc_ = static_cast<std::uint32_t>(crc32(0L, Z_NULL, 0));
}

StreamedFile::StreamedFile(std::string path, std::uint64_t bytes, std::uint32_t crc)
    : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0)
    throw InputError(path_ +
                     ": cannot reopen the run's file to continue it: " + std::strerror(errno));
  std::uint32_t c = static_cast<std::uint32_t>(crc32(0L, Z_NULL, 0));
  std::vector<char> buf(1 << 20);
  std::uint64_t read_bytes = 0;
  while (read_bytes < bytes) {
    const ssize_t n =
        ::read(fd_, buf.data(), std::min<std::uint64_t>(buf.size(), bytes - read_bytes));
    if (n <= 0) break;
    c = crc_update(c, buf.data(), static_cast<std::size_t>(n));
    read_bytes += static_cast<std::uint64_t>(n);
  }
  if (read_bytes < bytes || c != crc) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path_ + ": does not hold what the checkpoint recorded of it (" +
                     std::to_string(bytes) + " bytes with CRC-32 " + std::to_string(crc) +
                     "): the file was changed or belongs to another run");
  }
  if (::ftruncate(fd_, static_cast<off_t>(bytes)) != 0 ||
      ::lseek(fd_, static_cast<off_t>(bytes), SEEK_SET) < 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path_ +
                     ": cannot cut the file back to the checkpoint: " + std::strerror(errno));
  }
  bytes_ = bytes;
  crc_ = crc;
}

StreamedFile::~StreamedFile() {
  if (fd_ >= 0) ::close(fd_);
}

void StreamedFile::flush() {
  std::size_t done = 0;
  while (done < pending_.size()) {
    const ssize_t n = ::write(fd_, pending_.data() + done, pending_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(path_ + ": write failed: " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
  crc_ = crc_update(crc_, pending_.data(), pending_.size());
  bytes_ += pending_.size();
  pending_.clear();
}

}  // namespace lsma
