#include "lsma/io/toml_reader.hpp"

#include <cmath>

namespace lsma {

SourcePos source_pos(const std::string& file, const toml::source_region& r) {
  // A value of another source than the file is a --set option's (io/deck.hpp): the option
  // names itself, a line and column of its text would only mislead.
  if (r.path && !r.path->empty() && *r.path != file) return SourcePos{*r.path, 0, 0};
  return SourcePos{file, static_cast<std::size_t>(r.begin.line),
                   static_cast<std::size_t>(r.begin.column)};
}

namespace {

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

// The node's value as a double. toml++'s value<double>() refuses integers that a double
// cannot hold exactly (e.g. 2^53 + 1), which would escape as bad_optional_access; a deck
// number is a measurement, so the nearest double is what is meant.
double as_double(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return n.as_floating_point()->get();
}

}  // namespace

TomlTable::TomlTable(const toml::table& table, std::string file, std::string path)
    : table_(&table), file_(std::move(file)), path_(std::move(path)) {}

const toml::node* TomlTable::get(const std::string& key) const {
  used_.insert(key);
  return table_->get(key);
}

bool TomlTable::has(const std::string& key) const { return table_->contains(key); }

SourcePos TomlTable::table_pos() const { return source_pos(file_, table_->source()); }

SourcePos TomlTable::pos(const std::string& key) const {
  const toml::node* n = table_->get(key);
  return n ? source_pos(file_, n->source()) : table_pos();
}

std::string TomlTable::name(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void TomlTable::fail(const std::string& key, const std::string& what) const {
  throw InputError(pos(key), "key '" + name(key) + "': " + what);
}

std::optional<double> TomlTable::number(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (!n->is_number()) fail(key, std::string("expected a number, got ") + type_name(*n));
  const double v = as_double(*n);
  if (!std::isfinite(v)) fail(key, "must be finite");
  return v;
}

double TomlTable::number(const std::string& key, double fallback) const {
  return number(key).value_or(fallback);
}

double TomlTable::required_number(const std::string& key) const {
  if (!has(key)) fail(key, "missing (a number is required)");
  return *number(key);
}

std::optional<long long> TomlTable::integer(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (!n->is_integer()) fail(key, std::string("expected an integer, got ") + type_name(*n));
  return n->value<long long>().value();
}

std::optional<bool> TomlTable::boolean(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (!n->is_boolean()) fail(key, std::string("expected true or false, got ") + type_name(*n));
  return n->value<bool>().value();
}

std::optional<std::string> TomlTable::string(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (!n->is_string()) fail(key, std::string("expected a string, got ") + type_name(*n));
  return n->value<std::string>().value();
}

std::string TomlTable::required_string(const std::string& key) const {
  if (!has(key)) fail(key, "missing (a string is required)");
  return *string(key);
}

std::optional<std::string> TomlTable::choice(const std::string& key,
                                             const std::vector<std::string>& choices) const {
  auto s = string(key);
  if (!s) return s;
  for (const auto& c : choices)
    if (*s == c) return s;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  fail(key, "\"" + *s + "\" is not one of " + list);
}

template <std::size_t N>
std::optional<std::array<double, N>> TomlTable::numbers(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a || a->size() != N) fail(key, "expected an array of " + std::to_string(N) + " numbers");
  std::array<double, N> out{};
  for (std::size_t k = 0; k < N; ++k) {
    if (!(*a)[k].is_number()) fail(key, "expected an array of " + std::to_string(N) + " numbers");
    out[k] = as_double((*a)[k]);
    if (!std::isfinite(out[k])) fail(key, "entries must be finite");
  }
  return out;
}

template <std::size_t N>
std::optional<std::array<long long, N>> TomlTable::integers(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a || a->size() != N) fail(key, "expected an array of " + std::to_string(N) + " integers");
  std::array<long long, N> out{};
  for (std::size_t k = 0; k < N; ++k) {
    if (!(*a)[k].is_integer()) fail(key, "expected an array of " + std::to_string(N) + " integers");
    out[k] = (*a)[k].value<long long>().value();
  }
  return out;
}

template std::optional<std::array<double, 2>> TomlTable::numbers<2>(const std::string&) const;
template std::optional<std::array<double, 4>> TomlTable::numbers<4>(const std::string&) const;
template std::optional<std::array<long long, 2>> TomlTable::integers<2>(const std::string&) const;

std::optional<std::vector<std::string>> TomlTable::strings(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a) fail(key, std::string("expected an array of strings, got ") + type_name(*n));
  std::vector<std::string> out;
  for (const auto& e : *a) {
    if (!e.is_string()) fail(key, "expected an array of strings");
    out.push_back(e.value<std::string>().value());
  }
  return out;
}

std::optional<std::vector<double>> TomlTable::number_list(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a) fail(key, std::string("expected an array of numbers, got ") + type_name(*n));
  std::vector<double> out;
  for (const auto& e : *a) {
    if (!e.is_number()) fail(key, "expected an array of numbers");
    const double v = as_double(e);
    if (!std::isfinite(v)) fail(key, "entries must be finite");
    out.push_back(v);
  }
  return out;
}

std::optional<TomlTable> TomlTable::table(const std::string& key) const {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (!n->is_table()) fail(key, std::string("expected a table, got ") + type_name(*n));
  return TomlTable(*n->as_table(), file_, name(key));
}

std::vector<TomlTable> TomlTable::table_array(const std::string& key) const {
  const toml::node* n = get(key);
  std::vector<TomlTable> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables())
    fail(key, "expected an array of tables ([[" + name(key) + "]])");
  for (std::size_t k = 0; k < a->size(); ++k)
    out.emplace_back(*(*a)[k].as_table(), file_, name(key) + "[" + std::to_string(k + 1) + "]");
  return out;
}

std::vector<std::string> TomlTable::keys() const {
  std::vector<std::string> out;
  for (auto&& [k, v] : *table_) out.emplace_back(k.str());
  return out;
}

std::vector<std::pair<std::string, SourcePos>> TomlTable::unread() const {
  std::vector<std::pair<std::string, SourcePos>> out;
  for (auto&& [k, v] : *table_)
    if (!used_.count(std::string(k.str())))
      out.emplace_back(std::string(k.str()), source_pos(file_, k.source()));
  return out;
}

void TomlTable::finish() const {
  for (const auto& [key, pos] : unread()) throw InputError(pos, "unknown key '" + name(key) + "'");
}

}  // namespace lsma
