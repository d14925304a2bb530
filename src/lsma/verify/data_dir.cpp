#include "lsma/verify/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

#include "lsma/core/error.hpp"

namespace lsma {

namespace fs = std::filesystem;

namespace {

bool holds_data(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "examples", ec) && fs::is_directory(dir / "scripts", ec);
}

}  // namespace

std::string data_dir() {
  if (const char* env = std::getenv("LSMA_DATA_DIR"); env && *env) {
    if (holds_data(env)) return env;
    throw InputError(std::string("LSMA_DATA_DIR=") + env +
                     ": no examples/ and scripts/ folders there (the studies' meshes and figure "
                     "scripts)");
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);  // Linux: the running binary
  std::vector<fs::path> tried;
  if (!ec) {
    const fs::path bin = exe.parent_path();
    for (const fs::path& candidate : {bin / "share" / "lsma", bin / ".." / "share" / "lsma"}) {
      if (holds_data(candidate)) return fs::weakly_canonical(candidate).string();
      tried.push_back(candidate);
    }
  }
  std::string places;
  for (const auto& p : tried) places += (places.empty() ? "" : ", ") + p.string();
  throw InputError("the studies' data (examples/, scripts/) were not found" +
                   (places.empty() ? std::string() : " in " + places) +
                   ": build with CMake (it copies them next to the binary), install with "
                   "`cmake --install`, or set LSMA_DATA_DIR to the repository's folder");
}

}  // namespace lsma
