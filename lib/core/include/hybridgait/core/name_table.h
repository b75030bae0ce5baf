// One name table per enum: the names users write for an enum's values (on the command line, in a
// study file, as a Python keyword, in a JSON document), declared once beside the enum and used for
// all three things a name is needed for: ToString, parsing (with the known names in the error) and
// the list of known names (help texts, messages).
//
//   enum class IntegratorMethod { kAdams, kBdf, kDopri5 };
//   inline constexpr NamedValue<IntegratorMethod> kIntegratorMethodNames[] = {
//       {IntegratorMethod::kAdams, "adams"}, {IntegratorMethod::kBdf, "bdf"}, ...};
//   inline constexpr NameTable<IntegratorMethod> kIntegratorMethods{"integrator",
//                                                                   kIntegratorMethodNames};
//   kIntegratorMethods.Name(IntegratorMethod::kBdf)     // "bdf"
//   kIntegratorMethods.Parse("rk4", "--method")         // throws UnknownName
//       // "unknown integrator 'rk4' for --method; known: adams, bdf, dopri5"
//   kIntegratorMethods.Known()                          // "adams, bdf, dopri5"
//
// The table's order is the order of the known-names list. Lookups are linear over a handful of
// entries and never allocate except to build an error message.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hybridgait/core/errors.h"

namespace hybridgait {

template <typename E>
struct NamedValue {
  E value;
  const char* name;
};

template <typename E>
class NameTable {
 public:
  // `what` names the kind of value in messages ("integrator", "Floquet method").
  template <std::size_t N>
  constexpr NameTable(const char* what, const NamedValue<E> (&entries)[N])
      : what_(what), entries_(entries), size_(N) {}

  const char* what() const { return what_; }
  std::size_t size() const { return size_; }
  const NamedValue<E>* begin() const { return entries_; }
  const NamedValue<E>* end() const { return entries_ + size_; }

  // The value's name; "unknown" for a value outside the table (a cast integer).
  const char* Name(E value) const {
    for (const NamedValue<E>& e : *this) {
      if (e.value == value) return e.name;
    }
    return "unknown";
  }
  // The value named `name`, or nullopt.
  std::optional<E> Find(std::string_view name) const {
    for (const NamedValue<E>& e : *this) {
      if (name == e.name) return e.value;
    }
    return std::nullopt;
  }
  // The value named `name`; otherwise throws UnknownName "unknown WHAT 'NAME'[ for WHERE]; known:
  // a, b, c" (`where`: the flag or key it was given for, e.g. "--method"; empty: left out).
  E Parse(std::string_view name, std::string_view where = {}) const {
    if (std::optional<E> v = Find(name)) return *v;
    throw UnknownName(UnknownText(name, where));
  }
  // The message Parse throws, for callers that report it at their own place (a study file's line).
  std::string UnknownText(std::string_view name, std::string_view where = {}) const {
    std::string m = "unknown " + std::string(what_) + " '" + std::string(name) + "'";
    if (!where.empty()) m += " for " + std::string(where);
    return m + "; known: " + Known();
  }
  // The names in table order.
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    names.reserve(size_);
    for (const NamedValue<E>& e : *this) names.emplace_back(e.name);
    return names;
  }
  // "a, b, c"
  std::string Known() const { return JoinNames(Names()); }

 private:
  const char* what_;
  const NamedValue<E>* entries_;
  std::size_t size_;
};

}  // namespace hybridgait
