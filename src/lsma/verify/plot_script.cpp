#include "lsma/verify/plot_script.hpp"

#include <cstdlib>

#include "lsma/verify/data_dir.hpp"

namespace lsma {

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

}  // namespace

std::string run_plot_script(const std::string& script, const std::string& dir,
                            const std::string& png) {
  const std::string path = data_dir() + "/scripts/" + script;
  const std::string cmd =
      "/usr/bin/python3 " + shell_quote(path) + " " + shell_quote(dir) + " >/dev/null 2>&1";
  if (std::system(cmd.c_str()) == 0) return "";
  return png + " was not made: `/usr/bin/python3 scripts/" + script + " " + dir +
         "` failed (it needs python3 with numpy and matplotlib: scripts/install-deps.sh).";
}

}  // namespace lsma
