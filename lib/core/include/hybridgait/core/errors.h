// Error types of hybridgait.
//
// Misuse at an API boundary (wrong sizes, unknown names, invalid options) throws one of these, with a
// message that names the thing, the bad value, the valid range and the fix. A numerical outcome that
// is not a success (no event before t_max, the walker fell, no convergence) is never an exception:
// it is a status enum in the result of the call.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace hybridgait {

// Base class of every exception hybridgait throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A value that is out of range, malformed, of the wrong size, or an invalid option.
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

// A name that does not exist: a model, a state, a parameter, an event, an option.
class UnknownName : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

// "a, b, c": for the "known: ..." part of messages.
std::string JoinNames(const std::vector<std::string>& names, std::string_view separator = ", ");

// A number for messages, with `significant_digits` significant digits in the shortest of fixed
// and exponent notation (printf's %g): NumberForMessage(1.2345e-12, 3) == "1.23e-12".
std::string NumberForMessage(double value, int significant_digits = 6);

// Throws InvalidArgument(message) when !condition. For argument checks at API boundaries.
inline void Require(bool condition, const std::string& message) {
  if (!condition) throw InvalidArgument(message);
}
// The same with the message built only on failure, by `message()`: for checks on paths that run
// for every stride or step and must not allocate.
template <typename Message,
          typename = std::enable_if_t<std::is_invocable_r_v<std::string, Message&>>>
void Require(bool condition, Message&& message) {
  if (!condition) throw InvalidArgument(message());
}

}  // namespace hybridgait
