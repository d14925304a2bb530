#include "lsma/io/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "lsma/core/error.hpp"

namespace lsma {

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot write output file");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw InputError(path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename output into place: " + ec.message());
  }
}

void OutputDir::add(const std::string& name, std::string content) {
  files_.emplace_back(name, std::move(content));
}

void OutputDir::commit() const {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw InputError(dir_ + ": cannot create output directory" + (ec ? ": " + ec.message() : ""));
  for (const auto& [name, content] : files_)
    write_file_atomically((std::filesystem::path(dir_) / name).string(), content);
}

}  // namespace lsma
