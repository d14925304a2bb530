// Strict, position-aware access to a toml++ table. Every accessor names the key in its
// error ("model.thickness") and positions the message at the value (or at the table when
// the key is missing); finish() refuses keys that nothing read. This is how the deck
// reader enforces "unknown key, wrong type, out of range: file:line:col and the key".
#pragma once

#include <toml++/toml.h>

#include <array>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "lsma/core/error.hpp"

namespace lsma {

SourcePos source_pos(const std::string& file, const toml::source_region& r);

class TomlTable {
 public:
  /// `path` is the dotted name used in messages ("model", "material[2]").
  TomlTable(const toml::table& table, std::string file, std::string path);

  bool has(const std::string& key) const;
  /// Position of the key's value, or of the table when the key is absent.
  SourcePos pos(const std::string& key) const;
  SourcePos table_pos() const;
  /// "path.key", for messages.
  std::string name(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  std::optional<double> number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  double required_number(const std::string& key) const;
  std::optional<long long> integer(const std::string& key) const;
  std::optional<bool> boolean(const std::string& key) const;
  std::optional<std::string> string(const std::string& key) const;
  std::string required_string(const std::string& key) const;
  /// One of `choices`; the message lists them.
  std::optional<std::string> choice(const std::string& key,
                                    const std::vector<std::string>& choices) const;
  template <std::size_t N>
  std::optional<std::array<double, N>> numbers(const std::string& key) const;
  template <std::size_t N>
  std::optional<std::array<long long, N>> integers(const std::string& key) const;
  std::optional<std::vector<std::string>> strings(const std::string& key) const;
  /// An array of finite numbers of any length.
  std::optional<std::vector<double>> number_list(const std::string& key) const;
  /// A sub-table (or nullopt when absent); a non-table value is an error.
  std::optional<TomlTable> table(const std::string& key) const;
  /// An array of tables ([[key]]); absent gives an empty list.
  std::vector<TomlTable> table_array(const std::string& key) const;
  /// Keys of the table, in file order.
  std::vector<std::string> keys() const;

  /// Refuses any key that no accessor asked for.
  void finish() const;
  /// The keys that no accessor asked for, in file order, each with its position.
  std::vector<std::pair<std::string, SourcePos>> unread() const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  const toml::node* get(const std::string& key) const;
  const toml::table* table_;
  std::string file_, path_;
  mutable std::set<std::string> used_;
};

}  // namespace lsma
