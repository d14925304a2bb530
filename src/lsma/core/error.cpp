#include "lsma/core/error.hpp"

#include <algorithm>
#include <sstream>
#include <string_view>

namespace lsma {

std::string SourcePos::str() const {
  std::ostringstream s;
  s << (file.empty() ? "<input>" : file);
  if (line > 0) {
    s << ':' << line;
    if (column > 0) s << ':' << column;
  }
  return s.str();
}

InputError::InputError(const SourcePos& pos, const std::string& what)
    : std::runtime_error(pos.str() + ": " + what) {}

ErrorReport report_error(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    return {2, e.what()};
  } catch (const SolveError& e) {
    return {3, std::string("error: ") + e.what()};
  } catch (const RunFailure& e) {
    return {3, std::string("error: run failed: ") + e.what()};
  } catch (const InternalError& e) {
    return {
        4, std::string("lsma: internal error: ") + e.what() + " (a bug in lsma, not in the input)"};
  } catch (const std::exception& e) {
    // Anything else that escapes the library (std::bad_alloc, a failed study, ...) is not
    // the input's fault either.
    return {4, std::string("lsma: internal error: ") + e.what()};
  } catch (...) {
    return {4, "lsma: internal error: an exception that is no std::exception"};
  }
}

bool assertions_enabled() {
#ifdef NDEBUG
  return false;
#else
  return true;
#endif
}

namespace detail {

void fail_check(const char* file, int line, const char* condition, const std::string& message) {
  // Paths relative to the repository, as a reader finds them: __FILE__ is absolute, or
  // relative to the build folder when ccache's base_dir rewrites it ("../src/..."); what
  // follows the repository's top folder (src/, tests/, apps/, bench/) is the same in both,
  // and no source path needs to be compiled in.
  std::string_view path = file;
  std::size_t top = std::string_view::npos;
  for (std::string_view folder : {"/src/", "/tests/", "/apps/", "/bench/"})
    if (const auto at = path.rfind(folder); at != std::string_view::npos)
      top = top == std::string_view::npos ? at : std::max(top, at);
  if (top != std::string_view::npos) path.remove_prefix(top + 1);
  while (path.starts_with("../") || path.starts_with("./")) path.remove_prefix(path.find('/') + 1);
  std::string what =
      std::string(path) + ":" + std::to_string(line) + ": check `" + condition + "` failed";
  if (!message.empty()) what += ": " + message;
  throw InternalError(what);
}

}  // namespace detail

}  // namespace lsma
