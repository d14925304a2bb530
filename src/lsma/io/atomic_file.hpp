// Outputs that never look whole when they are not: each file is written to a temporary
// name beside its target and renamed into place; a run stages all of its files in memory
// and writes them only after the computation succeeded.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace lsma {

/// Writes `content` to `path` via "<path>.tmp-<pid>" and rename(2). Throws InputError
/// naming the path on failure (and removes the temporary file).
void write_file_atomically(const std::string& path, const std::string& content);

/// Files of one output directory, written together by commit().
class OutputDir {
 public:
  explicit OutputDir(std::string dir) : dir_(std::move(dir)) {}
  void add(const std::string& name, std::string content);
  /// Creates the directory (and parents) and writes every staged file atomically.
  void commit() const;
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> files_;
};

}  // namespace lsma
