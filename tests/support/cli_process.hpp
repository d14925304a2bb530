// What the tests that run the lsma executable share: whole files as text, sh quoting, and the
// exit code, stdout and stderr of one command.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace lsma::test {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

// Single-quoted for sh; temp paths hold no quote, but a path with spaces must still work.
inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The exit code of std::system's raw status, -1 when the command did not exit normally.
inline int exit_status(int raw) { return raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1; }

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

/// `exe args` run by sh with `env` (arguments of env(1): "-u NAME", "NAME=value") set for
/// it, stdout and stderr to files in `dir` (so neither is a terminal), read back.
inline CliResult run_program(const std::string& exe, const std::string& args,
                             const std::filesystem::path& dir, const std::string& env = "") {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + quoted(exe) + " " + args +
                          " >" + quoted(out.string()) + " 2>" + quoted(err.string());
  CliResult r;
  r.exit_code = exit_status(std::system(cmd.c_str()));
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

}  // namespace lsma::test
