// A deck section's keys as one table: each row names a key, the field of the section's spec
// struct it fills, its range, whether it is required, which values of the section's switch
// allow it ([analysis] type, [[load]] type, [mesh] kind, time kind) and one line of doc. The
// same rows read the key (read_keys), echo it into the resolved deck (echo_keys) and refuse
// what is not in them (finish_section: "did you mean", "only for type = ..."). Defaults are
// the spec struct's member initialisers, nowhere else. Keys whose reading needs more than
// one value (a set reference, an array, a rule between keys) have no field: their rows only
// document and admit the key, and deck.cpp reads them by hand.
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "lsma/core/vocabulary.hpp"
#include "lsma/io/deck_section.hpp"
#include "lsma/io/toml_reader.hpp"

namespace lsma {

/// A number's admissible interval; infinite ends are open and not mentioned.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;

  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  /// "> 0", ">= 1", "(0, 1)", "[1, 100000]"; "" when unbounded.
  std::string str() const;
  /// "must be > 0 (got -1)", "must lie in (0, 1) (got 2)", then "; " and the note if any.
  std::string refusal(const std::string& got, std::string_view note) const;
};
inline constexpr Range above(double lo) {
  return {lo, std::numeric_limits<double>::infinity(), true};
}
inline constexpr Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }

/// The field of spec struct S that a key fills; monostate: read by hand.
template <class S>
using FieldOf =
    std::variant<std::monostate, double S::*, long S::*, bool S::*, std::string S::*,
                 ElementModel S::*, PlaneState S::*, MeshKind S::*, DiagonalPattern S::*, Dof S::*,
                 LoadKind S::*, TimeFunctionKind S::*, MotionKind S::*, AnalysisType S::*,
                 NonlinearForces S::*, DistributedSolver S::*, StrainMeasure S::*, RateLaw S::*,
                 SofteningMeasure S::*, ProbeQuantity S::*, ProbeStat S::*, VtuFormat S::*,
                 VtuPrecision S::*>;

template <class S>
struct Key {
  std::string_view name;
  FieldOf<S> field;
  std::string_view doc;
  /// Values of the section's switch that allow the key, space separated ("" = every value).
  std::string_view only_for = {};
  bool required = false;
  Range range = {};
  std::string_view note = {};  // added to a range refusal: what the bound means
};

template <class S>
std::vector<KeyInfo> key_infos(const std::vector<Key<S>>& keys) {
  std::vector<KeyInfo> out;
  for (const auto& k : keys) out.push_back({k.name, k.only_for, k.doc});
  return out;
}

/// Whether `variant` is one of the space-separated words of `only_for`.
bool allows(std::string_view only_for, std::string_view variant);

/// A value as the user wrote it, near enough (std::to_string's six fixed decimals would print
/// nu = 0.5000001 as "0.500000").
std::string num(double x);

/// The closest of `candidates` to `word` by edit distance (adjacent swaps count one), when it
/// is close (at most 1 edit for names up to 4 letters, else 2) and no other is as close.
std::string closest_name(std::string_view word, const std::vector<std::string_view>& candidates);

/// Refuses every key of `t` that nothing read: a key of the section that another value of
/// the switch allows gets "key 'analysis.end_time' is only for type = \"dynamic\""; any other
/// "unknown key 'model.thicknes': did you mean 'model.thickness'?" (when one is close).
void finish_section(const TomlTable& t, const std::vector<KeyInfo>& keys,
                    std::string_view switch_key, std::string_view variant);

/// Reads the rows that have a field and apply: with variant "" the rows for every variant,
/// otherwise the rows whose only_for names it.
template <class S>
void read_keys(const TomlTable& t, const std::vector<Key<S>>& keys, std::string_view variant,
               S& s) {
  for (const Key<S>& k : keys) {
    if (variant.empty() ? !k.only_for.empty() : !allows(k.only_for, variant)) continue;
    const std::string key(k.name);
    std::visit(
        [&](auto field) {
          using F = decltype(field);
          if constexpr (!std::is_same_v<F, std::monostate>) {
            using T = std::remove_reference_t<decltype(s.*field)>;
            if (k.required && !t.has(key)) {
              if constexpr (std::is_same_v<T, double>)
                t.fail(key, "missing (a number is required)");
              else if constexpr (std::is_same_v<T, long>)
                t.fail(key, "missing (an integer is required)");
              else if constexpr (std::is_same_v<T, bool>)
                t.fail(key, "missing (true or false)");
              else if constexpr (std::is_same_v<T, std::string>)
                t.fail(key, "missing (a string is required)");
              else
                t.fail(key, "missing (one of " + name_list<T>() + ")");
            }
            if constexpr (std::is_same_v<T, double>) {
              if (auto x = t.number(key)) {
                if (!k.range.contains(*x)) t.fail(key, k.range.refusal(num(*x), k.note));
                s.*field = *x;
              }
            } else if constexpr (std::is_same_v<T, long>) {
              if (auto x = t.integer(key)) {
                // Checked as a double: an integer outside every range never reaches the cast.
                if (!k.range.contains(static_cast<double>(*x)))
                  t.fail(key, k.range.refusal(std::to_string(*x), k.note));
                s.*field = static_cast<long>(*x);
              }
            } else if constexpr (std::is_same_v<T, bool>) {
              if (auto x = t.boolean(key)) s.*field = *x;
            } else if constexpr (std::is_same_v<T, std::string>) {
              if (auto x = t.string(key)) s.*field = *x;
            } else {
              if (auto x = t.string(key)) {
                const auto v = parse_name<T>(*x);
                if (!v) t.fail(key, "\"" + *x + "\" is not one of " + name_list<T>());
                s.*field = *v;
              }
            }
          }
        },
        k.field);
  }
}

/// Writes the rows that have a field and apply (as read_keys picks them) into j.
template <class S>
void echo_keys(const std::vector<Key<S>>& keys, std::string_view variant, const S& s,
               nlohmann::json& j) {
  for (const Key<S>& k : keys) {
    if (variant.empty() ? !k.only_for.empty() : !allows(k.only_for, variant)) continue;
    std::visit(
        [&](auto field) {
          using F = decltype(field);
          if constexpr (!std::is_same_v<F, std::monostate>) {
            using T = std::remove_reference_t<decltype(s.*field)>;
            if constexpr (std::is_enum_v<T>)
              j[std::string(k.name)] = to_string(s.*field);
            else
              j[std::string(k.name)] = s.*field;
          }
        },
        k.field);
  }
}

}  // namespace lsma
