#include "hybridgait/core/option_schema.h"

#include <cmath>

#include "hybridgait/core/errors.h"

namespace hybridgait {
namespace {

std::string Integer(double x) { return std::to_string(static_cast<long long>(x)); }

}  // namespace

std::string OptionSpec::Flag() const {
  std::string flag = std::string("--") + key;
  for (char& ch : flag) {
    if (ch == '_') ch = '-';
  }
  return flag;
}

bool OptionSpec::Accepts(double x) const {
  if (!std::isfinite(x)) return false;
  if (type == OptionType::kInteger && x != std::floor(x)) return false;
  if (above_min ? !(x > min) : !(x >= min)) return false;
  return x <= max;
}

std::string OptionSpec::RangeText() const {
  const bool has_max = std::isfinite(max);
  if (type == OptionType::kInteger) {
    // Integer ranges are closed: [min, max].
    if (!has_max || max >= static_cast<double>(std::numeric_limits<int>::max())) {
      return "must be an integer of at least " + Integer(min);
    }
    return "must be an integer from " + Integer(min) + " to " + Integer(max);
  }
  if (!std::isfinite(min)) {
    return has_max ? "must be at most " + NumberForMessage(max) : "must be a finite number";
  }
  if (above_min && min == 0) {
    return has_max ? "must be positive and at most " + NumberForMessage(max)
                   : "must be positive";
  }
  if (!has_max) {
    return (above_min ? "must exceed " : "must be at least ") + NumberForMessage(min);
  }
  return std::string("must lie in ") + (above_min ? "(" : "[") + NumberForMessage(min) + ", " +
         NumberForMessage(max) + "]";
}

std::string OptionSpec::Fix() const { return std::string("give ") + what + " such as " + example; }

std::string OptionSpec::HelpText() const {
  std::string range;
  const bool has_max = std::isfinite(max);
  const auto number = [&](double x) {
    return type == OptionType::kInteger ? Integer(x) : NumberForMessage(x);
  };
  if (std::isfinite(min) && has_max && max < static_cast<double>(std::numeric_limits<int>::max())) {
    range = above_min && min == 0 ? "positive, at most " + number(max)
                                  : number(min) + " to " + number(max);
  } else if (std::isfinite(min)) {
    range = above_min && min == 0 ? "positive" : "at least " + number(min);
  }
  return range.empty() ? std::string(help) : std::string(help) + ", " + range;
}

double CheckOption(const OptionSpec& spec, double x, const std::string& text,
                   const std::string& where) {
  if (!spec.Accepts(x)) {
    throw InvalidArgument("invalid value '" + text + "' for " + where + ": " + spec.RangeText() +
                          "; " + spec.Fix());
  }
  return x;
}

bool ValidOption(const OptionSpec& spec, double x, std::string* why) {
  if (spec.Accepts(x)) return true;
  if (why != nullptr) {
    *why = std::string(spec.key) + " = " + NumberForMessage(x) + " is invalid: " +
           spec.RangeText() + "; " + spec.Fix();
  }
  return false;
}

}  // namespace hybridgait
