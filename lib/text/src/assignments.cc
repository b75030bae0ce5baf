#include "hybridgait/text/assignments.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace {

std::string Quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

// The bytes of the character that starts at `p` (a UTF-8 sequence, whole; 1 for anything else), so
// that a message never quotes a lone byte of a multibyte character.
size_t CharacterLength(const char* p, const char* end) {
  const auto lead = static_cast<unsigned char>(*p);
  const size_t n = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
  if (static_cast<size_t>(end - p) < n) return 1;
  for (size_t i = 1; i < n; ++i) {
    if ((static_cast<unsigned char>(p[i]) & 0xC0) != 0x80) return 1;
  }
  return n;
}

// Keeps a message on one line even if the user's text contains a line break, and valid UTF-8:
// a byte that is not part of a whole UTF-8 character is shown as \xNN.
std::string Printable(std::string_view text) {
  std::string out;
  const char* const end = text.data() + text.size();
  for (const char* p = text.data(); p < end; ++p) {
    const char c = *p;
    const size_t n = CharacterLength(p, end);
    if (n > 1) {
      out.append(p, n);
      p += n - 1;
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      static const char kHex[] = "0123456789ABCDEF";
      out += "\\x";
      out += kHex[static_cast<unsigned char>(c) >> 4];
      out += kHex[static_cast<unsigned char>(c) & 0xF];
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += c;
    }
  }
  return out;
}

[[noreturn]] void ThrowBadValue(std::string_view text, std::string_view what,
                                std::string_view problem, std::string_view fix) {
  throw InvalidArgument("invalid value " + Quoted(Printable(text)) + " for " + std::string(what) +
                        ": " + std::string(problem) + "; " + std::string(fix));
}

// from_chars takes no '+' sign: accept exactly one in front of a digit or a point. "+-1" and "++1"
// keep their sign characters and fail to parse.
std::string_view WithoutPlus(std::string_view text) {
  if (text.size() >= 2 && text[0] == '+' && text[1] != '+' && text[1] != '-') {
    return text.substr(1);
  }
  return text;
}

}  // namespace

double ParseFiniteNumber(std::string_view text, std::string_view what, std::string_view example) {
  const std::string fix = "give a finite decimal number such as " + std::string(example);
  if (text.empty()) ThrowBadValue(text, what, "empty", fix);
  const std::string_view digits = WithoutPlus(text);
  double value = 0;
  const char* begin = digits.data();
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    ThrowBadValue(text, what, "out of the range of double", fix);
  }
  if (ec != std::errc() || begin == end) ThrowBadValue(text, what, "not a number", fix);
  if (ptr != end) {
    ThrowBadValue(text, what,
                  "not a number (unexpected " +
                      Quoted(Printable(std::string_view(ptr, CharacterLength(ptr, end)))) +
                      " after " +
                      Quoted(std::string_view(begin, static_cast<size_t>(ptr - begin))) + ")",
                  fix);
  }
  if (!std::isfinite(value)) ThrowBadValue(text, what, "not finite", fix);
  return value;
}

namespace {

std::string IntegerRangeText(long min, long max) {
  return min == max ? "must be " + std::to_string(min)
         : max == std::numeric_limits<long>::max()
             ? "must be an integer of at least " + std::to_string(min)
             : "must be an integer from " + std::to_string(min) + " to " + std::to_string(max);
}

// The integer in `text`, any long; `range` is the fix a message names.
long ParseLong(std::string_view text, std::string_view what, const std::string& range) {
  const std::string_view digits = WithoutPlus(text);
  long value = 0;
  const char* begin = digits.data();
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) ThrowBadValue(text, what, "too large", range);
  if (text.empty() || ec != std::errc() || ptr != end || begin == end) {
    ThrowBadValue(text, what, "not an integer", range);
  }
  return value;
}

// The spec's integer range as longs (an unbounded end: the long's own).
std::pair<long, long> IntegerBounds(const OptionSpec& spec) {
  const auto bound = [](double x) {
    if (x >= static_cast<double>(std::numeric_limits<long>::max())) {
      return std::numeric_limits<long>::max();
    }
    if (x <= static_cast<double>(std::numeric_limits<long>::min())) {
      return std::numeric_limits<long>::min();
    }
    return static_cast<long>(x);
  };
  return {bound(spec.min), bound(spec.max)};
}

}  // namespace

long ParseInteger(std::string_view text, std::string_view what, long min, long max) {
  const std::string range = IntegerRangeText(min, max);
  const long value = ParseLong(text, what, range);
  if (value < min || value > max) ThrowBadValue(text, what, "out of range", range);
  return value;
}

double ParseOption(const OptionSpec& spec, std::string_view text, const std::string& what) {
  const std::string name = what.empty() ? spec.Flag() : what;
  if (spec.type == OptionType::kInteger) {
    const auto [min, max] = IntegerBounds(spec);
    const long v = ParseInteger(text, name, min, max);
    return CheckOption(spec, static_cast<double>(v), Printable(text), name);
  }
  const double x = ParseFiniteNumber(text, name, spec.example);
  return CheckOption(spec, x, Printable(text), name);
}

double ParseOptionType(const OptionSpec& spec, std::string_view text, const std::string& what) {
  const std::string name = what.empty() ? spec.Flag() : what;
  if (spec.type == OptionType::kInteger) {
    const auto [min, max] = IntegerBounds(spec);
    return static_cast<double>(ParseLong(text, name, IntegerRangeText(min, max)));
  }
  return ParseFiniteNumber(text, name, spec.example);
}

Assignment ParseAssignment(std::string_view text, std::string_view flag) {
  const size_t eq = text.find('=');
  if (eq == std::string_view::npos) {
    // The example names what was given (a state for --init, a parameter for --set).
    const std::string name = text.empty() ? std::string("NAME") : Printable(text);
    throw InvalidArgument("invalid " + std::string(flag) + " " + Quoted(Printable(text)) +
                          ": expected NAME=VALUE, for example " + std::string(flag) + " " +
                          name + "=0.1");
  }
  Assignment a;
  a.name = std::string(text.substr(0, eq));
  if (a.name.empty()) {
    throw InvalidArgument("invalid " + std::string(flag) + " " + Quoted(Printable(text)) +
                          ": the name before '=' is empty; write NAME=VALUE, for example " +
                          std::string(flag) + " slope=0.02");
  }
  a.value = ParseFiniteNumber(text.substr(eq + 1), std::string(flag) + " " + Printable(a.name));
  a.text = std::string(text);
  return a;
}

std::vector<std::string> ApplyAssignments(const std::vector<std::string>& texts,
                                          std::string_view flag, std::string_view owner,
                                          const std::vector<AssignmentTarget>& targets) {
  std::vector<Assignment> parsed;
  for (const std::string& text : texts) parsed.push_back(ParseAssignment(text, flag));
  return ApplyParsedAssignments(parsed, flag, owner, targets);
}

std::vector<std::string> ApplyParsedAssignments(const std::vector<Assignment>& assignments,
                                                std::string_view flag, std::string_view owner,
                                                const std::vector<AssignmentTarget>& targets) {
  for (const AssignmentTarget& target : targets) {
    Require(target.layout != nullptr && target.values != nullptr,
            "ApplyAssignments: null layout or values");
    Require(target.values->size() == target.layout->size(),
            "ApplyAssignments: " + std::to_string(target.values->size()) + " values for the " +
                std::to_string(target.layout->size()) + " entries of the " + target.layout->kind() +
                " layout");
  }
  struct Pending {
    size_t target;
    int index;
    double value;
  };
  std::vector<Pending> pending;
  std::vector<std::string> names;
  // Parse and resolve everything first, so that a bad assignment changes nothing.
  for (const Assignment& a : assignments) {
    // A typed value (no text) was not through ParseFiniteNumber: judged by the same rule here.
    if (a.text.empty() && !std::isfinite(a.value)) {
      ThrowBadValue(NumberForMessage(a.value), std::string(flag) + " " + Printable(a.name),
                    "not finite", "give a finite decimal number such as 0.02");
    }
    const std::string text = a.text.empty() ? a.name + "=" + NumberForMessage(a.value) : a.text;
    bool found = false;
    for (size_t t = 0; t < targets.size() && !found; ++t) {
      if (const auto index = targets[t].layout->Find(a.name)) {
        pending.push_back({t, *index, a.value});
        found = true;
      }
    }
    if (!found) {
      std::string kinds;
      std::vector<std::string> known;
      for (size_t t = 0; t < targets.size(); ++t) {
        kinds += (t == 0 ? "" : " or ") + targets[t].layout->kind();
        for (const std::string& n : targets[t].layout->Names()) known.push_back(n);
      }
      std::string message = "unknown " + (kinds.empty() ? std::string("name") : kinds) + " " +
                            Quoted(Printable(a.name)) + " in " + std::string(flag) + " " +
                            Printable(text);
      if (!owner.empty()) message += " for " + std::string(owner);
      message += known.empty() ? std::string("; it has none, so drop ") + std::string(flag)
                               : "; known: " + JoinNames(known);
      throw UnknownName(message);
    }
    for (const std::string& previous : names) {
      Require(previous != a.name,
              std::string(flag) + " names '" + a.name + "' twice; give each name once");
    }
    names.push_back(a.name);
  }
  for (const Pending& p : pending) (*targets[p.target].values)[p.index] = p.value;
  return names;
}

}  // namespace hybridgait
