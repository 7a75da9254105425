// Names for error codes, used in messages and JSON.
#include "ramanbench/base/error.hpp"

namespace ramanbench {

std::string_view to_string(Errc code) {
  switch (code) {
    case Errc::invalid_argument: return "invalid_argument";
    case Errc::parse_error: return "parse_error";
    case Errc::io_error: return "io_error";
    case Errc::not_found: return "not_found";
    case Errc::numerical: return "numerical";
    case Errc::device: return "device";
    case Errc::timeout: return "timeout";
    case Errc::unsupported: return "unsupported";
    case Errc::cancelled: return "cancelled";
    case Errc::safety: return "safety";
  }
  return "unknown";
}

std::string Error::what() const { return std::string(to_string(code)) + ": " + message; }

}  // namespace ramanbench
