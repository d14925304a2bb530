#include "lsma/io/key_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lsma {

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string Range::str() const {
  const bool has_lo = !std::isinf(lo), has_hi = !std::isinf(hi);
  if (has_lo && has_hi)
    return std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + num(lo);
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + num(hi);
  return "";
}

std::string Range::refusal(const std::string& got, std::string_view note) const {
  const bool interval = !std::isinf(lo) && !std::isinf(hi);
  std::string s = (interval ? "must lie in " : "must be ") + str() + " (got " + got + ")";
  if (!note.empty()) s.append("; ").append(note);
  return s;
}

bool allows(std::string_view only_for, std::string_view variant) {
  if (only_for.empty()) return true;
  std::size_t start = 0;
  while (start < only_for.size()) {
    std::size_t end = only_for.find(' ', start);
    if (end == std::string_view::npos) end = only_for.size();
    if (only_for.substr(start, end - start) == variant) return true;
    start = end + 1;
  }
  return false;
}

namespace {

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of two
// neighbouring letters each cost one ("titel" is one from "title").
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// "type = \"relaxation\" or \"nonlinear\"" from "relaxation nonlinear".
std::string variants_text(std::string_view switch_key, std::string_view only_for) {
  std::vector<std::string_view> words;
  std::size_t start = 0;
  while (start < only_for.size()) {
    std::size_t end = only_for.find(' ', start);
    if (end == std::string_view::npos) end = only_for.size();
    words.push_back(only_for.substr(start, end - start));
    start = end + 1;
  }
  std::string s = std::string(switch_key) + " = ";
  for (std::size_t k = 0; k < words.size(); ++k)
    s.append(k == 0                  ? ""
             : k + 1 == words.size() ? " or "
                                     : ", ")
        .append("\"")
        .append(words[k])
        .append("\"");
  return s;
}

}  // namespace

std::string closest_name(std::string_view word, const std::vector<std::string_view>& candidates) {
  std::string_view best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  bool tie = false;
  for (std::string_view c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best = c;
      best_d = d;
      tie = false;
    } else if (d == best_d && c != best) {
      tie = true;
    }
  }
  const std::size_t close = std::min(word.size(), best.size()) <= 4 ? 1 : 2;
  if (best.empty() || tie || best_d > close) return "";
  return std::string(best);
}

void finish_section(const TomlTable& t, const std::vector<KeyInfo>& keys,
                    std::string_view switch_key, std::string_view variant) {
  for (const auto& [key, pos] : t.unread()) {
    std::vector<std::string_view> here;  // the keys this variant allows
    std::string elsewhere;               // the variants that allow this key (its rows' union)
    bool allowed_here = false;
    for (const KeyInfo& k : keys) {
      if (allows(k.only_for, variant)) here.push_back(k.name);
      if (k.name != key) continue;
      if (allows(k.only_for, variant)) allowed_here = true;
      elsewhere.append(elsewhere.empty() ? "" : " ").append(k.only_for);
    }
    if (!elsewhere.empty() && !allowed_here)
      throw InputError(
          pos, "key '" + t.name(key) + "' is only for " + variants_text(switch_key, elsewhere));
    const std::string guess = closest_name(key, here);
    throw InputError(pos, "unknown key '" + t.name(key) + "'" +
                              (guess.empty() ? "" : ": did you mean '" + t.name(guess) + "'?"));
  }
}

}  // namespace lsma
