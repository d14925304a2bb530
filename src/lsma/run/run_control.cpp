#include "lsma/run/run_control.hpp"

#include <omp.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include "lsma/core/error.hpp"

namespace lsma {

namespace {

constexpr const char* mark = "LSMA_WAIT_POLICY";

bool is_set(const char* name) { return std::getenv(name) != nullptr; }

}  // namespace

void passive_wait_by_default(char** argv) {
  if (is_set("OMP_WAIT_POLICY") || is_set("GOMP_SPINCOUNT") || is_set(mark)) return;
  if (::setenv("OMP_WAIT_POLICY", "passive", 1) != 0 || ::setenv(mark, "passive", 1) != 0) {
    ::unsetenv("OMP_WAIT_POLICY");
    ::unsetenv(mark);
    return;
  }
  ::execv("/proc/self/exe", argv);
  // Only on failure (no /proc, say): carry on with the runtime's default, and do not claim
  // a policy it did not start with.
  ::unsetenv("OMP_WAIT_POLICY");
  ::unsetenv(mark);
}

std::string wait_policy() {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const char* ours = std::getenv(mark);
  if (policy && ours && std::string(policy) == ours) return std::string(ours) + " (lsma's default)";
  std::string s;
  if (policy) s = std::string("OMP_WAIT_POLICY=") + policy;
  if (const char* spin = std::getenv("GOMP_SPINCOUNT"))
    s += (s.empty() ? "" : ", ") + std::string("GOMP_SPINCOUNT=") + spin;
  return s.empty() ? "runtime default" : s;
}

int parse_threads(const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const long n = std::strtol(text.c_str(), &end, 10);
  const long limit = omp_get_thread_limit();
  if (text.empty() || *end != '\0' || errno != 0 || n < 1 || n > limit)
    throw InputError("--threads: `" + text + "` is not an integer >= 1" +
                     (n > limit && errno == 0 && *end == '\0'
                          ? " and <= the OpenMP thread limit " + std::to_string(limit)
                          : std::string()));
  return static_cast<int>(n);
}

}  // namespace lsma
