// A deck section's keys as the refusals and the docs check see them, whatever the spec
// struct behind them (io/key_table.hpp has the typed rows).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace lsma {

/// A key as the refusals and the docs check see it, whatever its struct.
struct KeyInfo {
  std::string_view name;
  std::string_view only_for;
  std::string_view doc;
};

/// One section of the deck: the heading it has in docs/deck.md, the key that switches its
/// variants ("" when none) and its keys.
struct DeckSection {
  std::string heading;
  std::string switch_key;
  std::vector<KeyInfo> keys;
};

}  // namespace lsma
