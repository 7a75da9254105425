// The error a device transport (USB, HID) reports below the drivers: the transport's own code
// and a message. Drivers turn it into the project's Error with the transport's to_error().
#pragma once

#include <string>
#include <utility>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

template <class Code>
struct TransportError {
  Code code = Code::io;
  std::string message;
};

template <class Code, class T>
using TransportResult = tl::expected<T, TransportError<Code>>;

template <class Code>
tl::unexpected<TransportError<Code>> transport_fail(Code code, std::string message) {
  return tl::unexpected<TransportError<Code>>(TransportError<Code>{code, std::move(message)});
}

}  // namespace ramanbench::instruments
