#include "lsma/run/output_dir.hpp"

#include <filesystem>

#include "lsma/core/error.hpp"

namespace lsma {

namespace fs = std::filesystem;

namespace {

bool is_empty_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_empty(p, ec) && !ec;
}

// Whether `dir` is the working directory or one of its parents (clearing it would remove
// the user's own files, the deck among them).
bool holds_working_directory(const fs::path& dir) {
  std::error_code ec;
  const fs::path d = fs::weakly_canonical(dir, ec);
  const fs::path cwd = fs::current_path(ec);
  if (ec || d.empty()) return true;
  auto a = d.begin(), b = cwd.begin();
  for (; a != d.end() && b != cwd.end(); ++a, ++b)
    if (*a != *b) return false;
  return a == d.end() || (a->empty() && ++a == d.end());
}

}  // namespace

void check_output_dir(const std::string& dir, OutputMode mode) {
  const fs::path p(dir);
  std::error_code ec;
  const auto st = fs::status(p, ec);
  if (mode == OutputMode::resume) {
    if (!fs::is_directory(st)) throw InputError(dir + ": --resume names no output folder of a run");
    return;
  }
  if (fs::exists(st) && !fs::is_directory(st))
    throw InputError(dir + ": --out exists and is not a directory");
  if (!fs::exists(st) || is_empty_dir(p)) return;
  if (mode == OutputMode::fresh)
    throw InputError(dir +
                     ": --out is not empty (its files could be taken for this run's): give "
                     "--overwrite to clear it, --resume " +
                     dir + " to continue its run, or another --out");
  if (holds_working_directory(p))
    throw InputError(dir +
                     ": --overwrite would clear the working directory or one of its "
                     "parents; give a folder of its own");
}

void prepare_output_dir(const std::string& dir, OutputMode mode) {
  check_output_dir(dir, mode);
  std::error_code ec;
  if (mode == OutputMode::overwrite && fs::is_directory(dir, ec))
    for (const auto& entry : fs::directory_iterator(dir)) {
      fs::remove_all(entry.path(), ec);
      if (ec) throw InputError(entry.path().string() + ": cannot remove: " + ec.message());
    }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create output directory: " + ec.message());
}

void remove_stale_temporaries(const std::string& dir) {
  std::error_code ec;
  for (const fs::path& d : {fs::path(dir), fs::path(dir) / "frames"}) {
    if (!fs::is_directory(d, ec)) continue;
    for (const auto& entry : fs::directory_iterator(d, ec))
      if (entry.path().filename().string().find(".tmp-") != std::string::npos)
        fs::remove(entry.path(), ec);
  }
}

}  // namespace lsma
