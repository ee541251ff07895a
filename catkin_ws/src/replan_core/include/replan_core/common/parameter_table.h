/// @file
/// One table per parameter struct: each entry names a member, its range (open or closed bounds), its unit and
/// what it means. The struct's validate() checks the ranges from it, a node's reader reads ~name with the struct's
/// default and the same range, and docs/PARAMETERS.md is generated from it, so the three cannot disagree.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace replan {

/// [min, max], (min, max], [min, max) or (min, max); a value must also be finite.
struct ParameterRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  static ParameterRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  static ParameterRange openClosed(double lo, double hi) { return {lo, hi, true, false}; }
  static ParameterRange atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, true}; }

  bool contains(double v) const {
    return std::isfinite(v) && (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
  /// "(0, 60]", ">= 0" when unbounded above.
  std::string toString() const {
    std::ostringstream os;
    if (std::isinf(max)) {
      os << (min_open ? "> " : ">= ") << min;
    } else {
      os << (min_open ? "(" : "[") << min << ", " << max << (max_open ? ")" : "]");
    }
    return os.str();
  }
};

/// One parameter of struct S: a member of one of the supported types.
template <typename S>
struct ParameterEntry {
  using Member = std::variant<double S::*, int S::*, int64_t S::*, uint32_t S::*, bool S::*>;
  const char* name;  ///< the member's name, and the node's ~name
  Member member;
  ParameterRange range;     ///< ignored for flags
  const char* unit;         ///< "" when none
  const char* description;  ///< what it means, in one line

  bool isFlag() const { return std::holds_alternative<bool S::*>(member); }
  bool isInteger() const { return !isFlag() && !std::holds_alternative<double S::*>(member); }
  double value(const S& s) const {
    return std::visit([&s](auto m) { return static_cast<double>(s.*m); }, member);
  }
  /// Integers are rounded; the caller checks the range first.
  void set(S* s, double v) const {
    std::visit(
        [s, v](auto m) {
          using T = std::remove_reference_t<decltype(s->*m)>;
          if constexpr (std::is_same_v<T, double>) {
            s->*m = v;
          } else if constexpr (std::is_same_v<T, bool>) {
            s->*m = v != 0.0;
          } else {
            s->*m = static_cast<T>(std::llround(v));
          }
        },
        member);
  }
  /// "s", or "" with a flag; the range with its unit: "(0, 60] s".
  std::string rangeText() const {
    if (isFlag()) return "true or false";
    return range.toString() + (unit[0] ? std::string(" ") + unit : std::string());
  }
};

template <typename S>
using ParameterTable = std::vector<ParameterEntry<S>>;

/// The range check of validate(): on the first value out of its range, "<what> parameter '<name>' = <value> out of
/// range <range> <unit>" in `error` and false.
template <typename S>
bool validateTable(const ParameterTable<S>& table, const S& s, const char* what, std::string* error) {
  for (const ParameterEntry<S>& e : table) {
    if (e.isFlag() || e.range.contains(e.value(s))) continue;
    if (error) {
      std::ostringstream os;
      os << what << " parameter '" << e.name << "' = " << e.value(s) << " out of range " << e.rangeText();
      *error = os.str();
    }
    return false;
  }
  return true;
}

/// A Markdown table of the entries with the defaults of `defaults`, for docs/PARAMETERS.md: `prefix` is put before
/// each name (a node reading a struct under ~prefix...).
template <typename S>
std::string parameterMarkdown(const ParameterTable<S>& table, const S& defaults, const std::string& prefix = "") {
  std::ostringstream os;
  os << "| parameter | default | range | meaning |\n| --- | --- | --- | --- |\n";
  for (const ParameterEntry<S>& e : table) {
    os << "| `" << prefix << e.name << "` | ";
    if (e.isFlag()) {
      os << (e.value(defaults) != 0.0 ? "true" : "false");
    } else {
      os << e.value(defaults);
    }
    os << " | " << e.rangeText() << " | " << e.description << " |\n";
  }
  return os.str();
}

}  // namespace replan
