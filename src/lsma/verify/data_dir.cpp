#include "lsma/verify/data_dir.hpp"

#include <dlfcn.h>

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
  std::vector<fs::path> candidates;
  if (!ec) {
    const fs::path bin = exe.parent_path();
    candidates = {bin / "share" / "lsma", bin / ".." / "share" / "lsma"};
  }
  // Inside the Python module the running binary is python3: the places beside the module
  // (the shared object holding this function, in the package folder lsma/),
  // build/python/lsma/ -> build/share/lsma and
  // <prefix>/lib/python3/dist-packages/lsma/ -> <prefix>/share/lsma.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&data_dir), &info) != 0 && info.dli_fname) {
    const fs::path lib = fs::absolute(info.dli_fname, ec);
    if (!ec && fs::weakly_canonical(lib, ec) != fs::weakly_canonical(exe, ec)) {
      const fs::path dir = lib.parent_path();
      candidates.push_back(dir / ".." / ".." / "share" / "lsma");
      candidates.push_back(dir / ".." / ".." / ".." / ".." / "share" / "lsma");
    }
  }
  std::vector<fs::path> tried;
  for (const fs::path& candidate : candidates) {
    if (holds_data(candidate)) return fs::weakly_canonical(candidate).string();
    tried.push_back(candidate);
  }
  std::string places;
  for (const auto& p : tried) places += (places.empty() ? "" : ", ") + p.string();
  throw InputError("the studies' data (examples/, scripts/) were not found" +
                   (places.empty() ? std::string() : " in " + places) +
                   ": build with CMake (it copies them next to the binary), install with "
                   "`cmake --install`, or set LSMA_DATA_DIR to the repository's folder");
}

}  // namespace lsma
