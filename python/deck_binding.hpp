// lsma.Deck: a deck read from a file (Deck.load) or made from a Python dict (Deck.from_dict),
// with the `lsma run --set` overrides applied to it (Deck.set). Every form goes through the
// deck reader (io/deck.hpp): the same keys, checks and messages. A dict is turned into TOML
// text first; its messages name the key path ("<dict>: key 'material[1].E': ...") where the
// reader's would name file:line:col. The source and the overrides are kept, so that set()
// reads the whole deck again and a refused override leaves the Deck as it was.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "lsma/io/deck.hpp"

namespace lsma::python {

class PyDeck {
 public:
  static PyDeck load(const std::string& path, const std::vector<std::string>& overrides);
  static PyDeck from_dict(const pybind11::dict& d, const std::vector<std::string>& overrides);

  /// Appends the override "key=<value as TOML>" and reads the deck again; on a refusal the
  /// override is dropped and the InputError (the text `lsma run --set` prints) is thrown.
  void set(const std::string& key, const pybind11::handle& value);
  /// Appends an override given as `lsma run --set` takes it, "section.key=value".
  void set_text(const std::string& option);

  const Deck& deck() const { return deck_; }
  /// The file, or "<dict>".
  const std::string& source() const { return source_; }
  const std::vector<std::string>& overrides() const { return overrides_; }
  /// The TOML text a dict deck was turned into (empty for a file's deck).
  const std::string& toml_text() const { return text_; }

 private:
  void read();  // deck_ from the source and overrides_

  std::string source_;  // the file, or "<dict>"
  bool from_dict_ = false;
  std::string text_;  // from_dict: the TOML text
  std::vector<std::string> overrides_;
  Deck deck_;
};

/// The label of a dict's deck in messages.
inline constexpr const char* dict_label = "<dict>";

void bind_deck(pybind11::module_& m);

}  // namespace lsma::python
