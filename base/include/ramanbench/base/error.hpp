// Errors as values: every expected failure at a module boundary (parse, I/O, numerics,
// devices) is returned as an Error inside a Result, never thrown across it.
#pragma once

#include <string>
#include <string_view>
#include <tl/expected.hpp>

namespace ramanbench {

enum class Errc {
  invalid_argument,  // a caller-supplied value is out of range or malformed
  parse_error,       // a file or message does not follow its format
  io_error,          // the operating system refused a read or write
  not_found,         // a file, column, device or key does not exist
  numerical,         // a computation did not converge or became ill-conditioned
  device,            // an instrument answered wrongly or not at all
  timeout,           // an operation did not finish within its deadline
  unsupported,       // a valid request this build or device cannot serve
  cancelled,         // stopped on request
  safety,            // refused by the laser-safety policy
};

std::string_view to_string(Errc code);

struct Error {
  Errc code = Errc::invalid_argument;
  std::string message;  // one line, names the file/line, key, parameter or register at fault

  // "parse_error: spectrum.jdx:12: checkpoint mismatch ..."
  [[nodiscard]] std::string what() const;
};

template <class T>
using Result = tl::expected<T, Error>;

// Shorthand for `return fail(Errc::parse_error, "...")` inside functions returning Result<T>.
inline tl::unexpected<Error> fail(Errc code, std::string message) {
  return tl::unexpected<Error>(Error{code, std::move(message)});
}

}  // namespace ramanbench
