#include "deck_binding.hpp"

#include <pybind11/stl.h>
#include <toml++/toml.h>

#include <cctype>
#include <map>
#include <sstream>
#include <utility>
#include <variant>

#include "json_object.hpp"
#include "lsma/core/error.hpp"
#include "lsma/core/vocabulary.hpp"

namespace py = pybind11;

namespace lsma::python {

namespace {

// --- Python values as TOML nodes -----------------------------------------------------------

// A Python value as the TOML node a deck would hold: bool, int (and anything with
// __index__: numpy integers), float (and anything with __float__: numpy floats), str, a
// mapping (a table) and a list or tuple (an array; of tables when every element is a mapping,
// which the TOML text then writes as [[key]] tables). `path` names the value in a refusal.
// inline_tables: every table inline ({ ... }), as an override's value must be.
using Value = std::variant<bool, std::int64_t, double, std::string, toml::table, toml::array>;
Value to_value(const py::handle& v, const std::string& path, bool inline_tables);

toml::table to_table(const py::handle& mapping, const std::string& path, bool inline_tables) {
  toml::table t;
  for (auto item : py::reinterpret_borrow<py::object>(mapping).attr("items")()) {
    const auto pair = py::reinterpret_borrow<py::tuple>(item);
    if (!py::isinstance<py::str>(pair[0]))
      throw InputError(SourcePos{dict_label, 0, 0},
                       "key '" + path + "': the keys of a table are strings (got " +
                           std::string(py::str(py::repr(pair[0]))) + ")");
    const std::string key = pair[0].cast<std::string>();
    const std::string name = path.empty() ? key : path + "." + key;
    std::visit([&](auto&& node) { t.insert_or_assign(key, std::move(node)); },
               to_value(pair[1], name, inline_tables));
  }
  t.is_inline(inline_tables);
  return t;
}

bool is_mapping(const py::handle& v) {
  return py::isinstance(v, py::module_::import("collections.abc").attr("Mapping"));
}

Value to_value(const py::handle& v, const std::string& path, bool inline_tables) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::int_>(v) ||
      (py::hasattr(v, "__index__") && !py::isinstance<py::float_>(v)))
    return static_cast<std::int64_t>(
        py::int_(py::reinterpret_borrow<py::object>(v)).cast<long long>());
  if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__"))
    return py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>();
  if (is_mapping(v)) return to_table(v, path, inline_tables);
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array a;
    std::size_t k = 0;
    for (auto e : v) {
      ++k;
      std::visit([&](auto&& node) { a.push_back(std::move(node)); },
                 to_value(e, path + "[" + std::to_string(k) + "]", inline_tables));
    }
    return a;
  }
  throw InputError(SourcePos{dict_label, 0, 0},
                   "key '" + path + "': a " + std::string(py::str(v.get_type().attr("__name__"))) +
                       " is no deck value (bool, int, float, str, dict or list)");
}

// --- the reader's positions in a dict's TOML text as key paths ----------------------------

// Line -> the key path written there, in the reader's notation (material[1].E), from the
// TOML text itself: the deepest key (or table header) of each line. The text is ours: no
// inline tables, and the values of an array share its key's line.
void index_lines(const toml::table& t, const std::string& path,
                 std::map<long, std::string>& lines) {
  if (!path.empty()) lines[static_cast<long>(t.source().begin.line)] = path;
  for (auto&& [key, value] : t) {
    const std::string name =
        path.empty() ? std::string(key.str()) : path + "." + std::string(key.str());
    lines[static_cast<long>(key.source().begin.line)] = name;
    if (const toml::table* sub = value.as_table()) index_lines(*sub, name, lines);
    if (const toml::array* a = value.as_array(); a && a->is_array_of_tables())
      for (std::size_t k = 0; k < a->size(); ++k)
        index_lines(*(*a)[k].as_table(), name + "[" + std::to_string(k + 1) + "]", lines);
  }
}

// The reader's message with every "<dict>:LINE[:COL]" replaced by "<dict>", and, when the
// message names no key itself, the key path of the line added ("<dict>: key 'mesh': ...").
std::string dict_message(const std::string& message, const std::string& text) {
  std::map<long, std::string> lines;
  try {
    index_lines(toml::parse(text, std::string_view(dict_label)), "", lines);
  } catch (const toml::parse_error&) {
    return message;  // the text is ours: it parses (or the message already says why not)
  }
  const std::string label = std::string(dict_label) + ":";
  const bool names_key = message.find("key '") != std::string::npos;
  std::string out;
  std::size_t at = 0;
  for (std::size_t hit; (hit = message.find(label, at)) != std::string::npos;) {
    std::size_t end = hit + label.size();
    long line = 0;
    while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end])))
      line = line * 10 + (message[end++] - '0');
    if (end == hit + label.size()) {  // "<dict>:" without a line
      out += message.substr(at, end - at);
      at = end;
      continue;
    }
    if (end + 1 < message.size() && message[end] == ':' &&
        std::isdigit(static_cast<unsigned char>(message[end + 1]))) {
      ++end;
      while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end]))) ++end;
    }
    out += message.substr(at, hit - at) + dict_label;
    const auto key = lines.upper_bound(line);  // the last key at or before the line
    if (!names_key && key != lines.begin()) out += ": key '" + std::prev(key)->second + "'";
    at = end;
  }
  return out + message.substr(at);
}

// A value as the text of an override: the TOML of `key = value`, right of the '='.
std::string toml_value_text(const py::handle& value, const std::string& key) {
  toml::table t;
  std::visit([&](auto&& node) { t.insert_or_assign("v", std::move(node)); },
             to_value(value, key, true));
  std::ostringstream s;
  s << t;
  const std::string text = s.str();
  const std::string head = "v = ";
  return text.rfind(head, 0) == 0 ? text.substr(head.size()) : text;
}

}  // namespace

PyDeck PyDeck::load(const std::string& path, const std::vector<std::string>& overrides) {
  PyDeck d;
  d.source_ = path;
  d.overrides_ = overrides;
  d.read();
  return d;
}

PyDeck PyDeck::from_dict(const py::dict& dict, const std::vector<std::string>& overrides) {
  PyDeck d;
  d.source_ = dict_label;
  d.from_dict_ = true;
  std::ostringstream s;
  s << to_table(dict, "", false);
  d.text_ = s.str();
  d.overrides_ = overrides;
  d.read();
  return d;
}

void PyDeck::read() {
  if (!from_dict_) {
    deck_ = read_deck(source_, overrides_);
    return;
  }
  try {
    deck_ = parse_deck(text_, source_, overrides_);
  } catch (const InputError& e) {
    throw InputError(dict_message(e.what(), text_));
  }
}

void PyDeck::set_text(const std::string& option) {
  overrides_.push_back(option);
  try {
    read();
  } catch (...) {
    overrides_.pop_back();
    throw;
  }
}

void PyDeck::set(const std::string& key, const py::handle& value) {
  set_text(key + "=" + toml_value_text(value, key));
}

void bind_deck(py::module_& m) {
  py::class_<PyDeck>(m, "Deck",
                     R"(An input deck, read and checked as `lsma run` reads it (docs/deck.md).

Deck.load(path) reads a TOML file; Deck.from_dict(d) takes the same tables as a dict (lists
of dicts for [[material]], [[load]], ...). deck.set("analysis.dt", 1e-7) applies an override
as `lsma run --set analysis.dt=1e-07` does and checks the whole deck again. A refused deck
raises lsma.InputError with the reader's message.)")
      .def_static("load", &PyDeck::load, py::arg("path"),
                  py::arg("overrides") = std::vector<std::string>{},
                  "Reads a deck file; overrides are `--set` options, \"section.key=value\".")
      .def_static("from_dict", &PyDeck::from_dict, py::arg("d"),
                  py::arg("overrides") = std::vector<std::string>{},
                  "A deck from a dict of its tables (messages name the key path, \"<dict>: "
                  "key 'material[1].E': ...\"); a relative mesh file is read from the "
                  "working directory.")
      .def("set", &PyDeck::set, py::arg("key"), py::arg("value"),
           "Sets a key (\"section.key\", \"material.2.E\" for the second [[material]]) as "
           "`lsma run --set` does: the deck is read again with it, and unchanged if refused.")
      .def("set_text", &PyDeck::set_text, py::arg("option"),
           "Applies an override as `lsma run --set` takes it: \"section.key=value\" (TOML).")
      .def_property_readonly("source", &PyDeck::source, "The deck file, or \"<dict>\".")
      .def_property_readonly("overrides", &PyDeck::overrides,
                             "The overrides applied, as `--set` options.")
      .def_property_readonly("toml", &PyDeck::toml_text,
                             "The TOML text a dict's deck was turned into (\"\" for a file).")
      .def_property_readonly("title", [](const PyDeck& d) { return d.deck().title; })
      .def_property_readonly(
          "analysis", [](const PyDeck& d) { return to_string(d.deck().analysis.kind); },
          "The analysis type (\"static\", \"dynamic\", ...).")
      .def(
          "resolved", [](const PyDeck& d) { return to_python(d.deck().resolved()); },
          "The deck with every default filled in, as summary.json echoes it.")
      .def("__repr__", [](const PyDeck& d) {
        return "<lsma.Deck " + d.source() + " (" + to_string(d.deck().analysis.kind) + ", " +
               std::to_string(d.overrides().size()) + " overrides)>";
      });
}

}  // namespace lsma::python
