// The ModbusClient seam (docs/protocols.md, "Simulation levels"): register and coil transactions with
// the libmodbus error classes of docs/protocols.md, "Modbus failure policy", so the driver's failure policy is tested against an
// in-process fake (level 1) and against real libmodbus (level 2) with the same code.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

// What went wrong in one transaction, classified for the failure policy.
enum class ModbusFailure : std::uint8_t {
  timeout,           // ETIMEDOUT: effect unknown
  bad_data,          // EMBBADDATA / EMBBADCRC / EMBMDATA...: stream out of step
  link_lost,         // ECONNRESET, EPIPE, ECONNREFUSED, EIO, not connected
  illegal_function,  // exception 01
  illegal_address,   // exception 02
  illegal_value,     // exception 03
  device_failure,    // exceptions 04..11
  other,
};
std::string_view to_string(ModbusFailure f);
[[nodiscard]] constexpr bool is_exception(ModbusFailure f) {
  return f == ModbusFailure::illegal_function || f == ModbusFailure::illegal_address ||
         f == ModbusFailure::illegal_value || f == ModbusFailure::device_failure;
}

struct ModbusError {
  ModbusFailure failure = ModbusFailure::other;
  int errno_value = 0;  // the libmodbus errno, 0 in fakes
  std::string detail;   // modbus_strerror text
};

template <class T>
using ModbusResult = tl::expected<T, ModbusError>;

enum class ModbusTransport : std::uint8_t { tcp, rtu };

class ModbusClient {
 public:
  virtual ~ModbusClient() = default;
  [[nodiscard]] virtual ModbusTransport transport() const = 0;
  virtual ModbusResult<void> connect() = 0;
  virtual void close() = 0;
  // Discards whatever is buffered on the link (RTU recovery after a timeout).
  virtual void flush() = 0;
  [[nodiscard]] virtual std::chrono::milliseconds response_timeout() const = 0;

  virtual ModbusResult<std::vector<bool>> read_coils(int addr, int count) = 0;
  virtual ModbusResult<std::vector<std::uint16_t>> read_holding(int addr, int count) = 0;
  virtual ModbusResult<std::vector<std::uint16_t>> read_input(int addr, int count) = 0;
  virtual ModbusResult<void> write_coil(int addr, bool value) = 0;
  virtual ModbusResult<void> write_register(int addr, std::uint16_t value) = 0;                     // FC06
  virtual ModbusResult<void> write_registers(int addr, std::span<const std::uint16_t> values) = 0;  // FC16
};

struct ModbusTcpOptions {
  std::string host = "127.0.0.1";
  unsigned port = 502;
  int unit_id = 1;
  std::chrono::milliseconds response_timeout{200};  // docs/protocols.md, "Modbus failure policy"
};

struct ModbusRtuOptions {
  std::string path;
  int baud = 115200;
  char parity = 'N';
  int data_bits = 8;
  int stop_bits = 1;
  int unit_id = 1;
  // 0: derived, one request + reply frame time at the line rate + 100 ms
  // (docs/protocols.md, "Modbus failure policy").
  std::chrono::milliseconds response_timeout{0};
};

// Real clients over libmodbus; the context is created here, the link opens at connect().
std::unique_ptr<ModbusClient> make_modbus_tcp_client(const ModbusTcpOptions& options);
std::unique_ptr<ModbusClient> make_modbus_rtu_client(const ModbusRtuOptions& options);

// Longest RTU frame (256 B x 11 bit) on the wire at `baud`: the sleep before a flush
// (docs/protocols.md, "Modbus failure policy").
std::chrono::milliseconds rtu_max_frame_time(int baud);

}  // namespace ramanbench::instruments
