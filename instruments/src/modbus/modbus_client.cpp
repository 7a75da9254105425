// ModbusClient over libmodbus (TCP and RTU). Error recovery stays MODBUS_ERROR_RECOVERY_NONE
// (docs/protocols.md, "Modbus failure policy"): recovery is the driver's job, with deadlines, never libmodbus's endless LINK mode.
#include <fmt/core.h>
#include <modbus.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

#include "ramanbench/instruments/modbus_client.hpp"
#include "ramanbench/instruments/tcp_address.hpp"

namespace ramanbench::instruments {
namespace {

ModbusError classify(int e) {
  ModbusError err;
  err.errno_value = e;
  err.detail = modbus_strerror(e);
  switch (e) {
    case ETIMEDOUT: err.failure = ModbusFailure::timeout; break;
    case EMBBADDATA:
    case EMBBADCRC:
    case EMBMDATA:
    case EMBBADEXC:
    case EMBUNKEXC:
    case EMBBADSLAVE: err.failure = ModbusFailure::bad_data; break;
    case ECONNRESET:
    case EPIPE:
    case ECONNREFUSED:
    case EIO:
    case EBADF:
    case ENOTCONN:
    case ENOENT:
    case EACCES:
    case EHOSTUNREACH:
    case ENETUNREACH: err.failure = ModbusFailure::link_lost; break;
    case EMBXILFUN: err.failure = ModbusFailure::illegal_function; break;
    case EMBXILADD: err.failure = ModbusFailure::illegal_address; break;
    case EMBXILVAL: err.failure = ModbusFailure::illegal_value; break;
    default: err.failure = (e > MODBUS_ENOBASE && e <= EMBXGTAR) ? ModbusFailure::device_failure : ModbusFailure::other;
  }
  return err;
}

tl::unexpected<ModbusError> last_error() { return tl::unexpected(classify(errno)); }

class LibmodbusClient final : public ModbusClient {
 public:
  LibmodbusClient(modbus_t* ctx, ModbusTransport transport, int unit_id, std::chrono::milliseconds timeout)
      : ctx_(ctx), transport_(transport), unit_id_(unit_id), timeout_(timeout) {}
  // TCP: the socket is connected here, over every address getaddrinfo gives for the host
  // (libmodbus's own connect takes IPv4 literals only, or hides a resolver failure as
  // ECONNREFUSED), then handed to libmodbus.
  LibmodbusClient(modbus_t* ctx, std::string host, unsigned port, int unit_id, std::chrono::milliseconds timeout)
      : ctx_(ctx),
        transport_(ModbusTransport::tcp),
        unit_id_(unit_id),
        timeout_(timeout),
        host_(std::move(host)),
        port_(port) {}
  ~LibmodbusClient() override {
    if (ctx_) {
      close();
      modbus_free(ctx_);
    }
  }
  LibmodbusClient(const LibmodbusClient&) = delete;
  LibmodbusClient& operator=(const LibmodbusClient&) = delete;

  [[nodiscard]] ModbusTransport transport() const override { return transport_; }
  [[nodiscard]] std::chrono::milliseconds response_timeout() const override { return timeout_; }

  ModbusResult<void> connect() override {
    if (!ctx_) return tl::unexpected(ModbusError{ModbusFailure::other, EINVAL, "no libmodbus context (bad options)"});
    close();
    modbus_set_error_recovery(ctx_, MODBUS_ERROR_RECOVERY_NONE);
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(timeout_).count();
    modbus_set_response_timeout(ctx_, static_cast<uint32_t>(us / 1000000), static_cast<uint32_t>(us % 1000000));
    modbus_set_slave(ctx_, unit_id_);
    if (transport_ == ModbusTransport::tcp) {
      auto fd = connect_tcp_socket(host_, port_, std::max(timeout_, std::chrono::milliseconds(1000)));
      if (!fd) {
        const auto failure = fd.error().code == Errc::not_found ? ModbusFailure::other : ModbusFailure::link_lost;
        return tl::unexpected(ModbusError{failure, ECONNREFUSED, fd.error().message});
      }
      modbus_set_socket(ctx_, *fd);
    } else if (modbus_connect(ctx_) == -1) {
      return last_error();
    }
    connected_ = true;
    return {};
  }
  void close() override {
    if (connected_) modbus_close(ctx_);
    connected_ = false;
  }
  void flush() override {
    if (connected_) modbus_flush(ctx_);
  }

  ModbusResult<std::vector<bool>> read_coils(int addr, int count) override {
    if (auto c = check(); !c) return tl::unexpected(c.error());
    std::vector<std::uint8_t> bits(static_cast<std::size_t>(count));
    if (modbus_read_bits(ctx_, addr, count, bits.data()) == -1) return last_error();
    return std::vector<bool>(bits.begin(), bits.end());
  }
  ModbusResult<std::vector<std::uint16_t>> read_holding(int addr, int count) override {
    if (auto c = check(); !c) return tl::unexpected(c.error());
    std::vector<std::uint16_t> regs(static_cast<std::size_t>(count));
    if (modbus_read_registers(ctx_, addr, count, regs.data()) == -1) return last_error();
    return regs;
  }
  ModbusResult<std::vector<std::uint16_t>> read_input(int addr, int count) override {
    if (auto c = check(); !c) return tl::unexpected(c.error());
    std::vector<std::uint16_t> regs(static_cast<std::size_t>(count));
    if (modbus_read_input_registers(ctx_, addr, count, regs.data()) == -1) return last_error();
    return regs;
  }
  ModbusResult<void> write_coil(int addr, bool value) override {
    if (auto c = check(); !c) return tl::unexpected(c.error());
    if (modbus_write_bit(ctx_, addr, value ? 1 : 0) == -1) return last_error();
    return {};
  }
  ModbusResult<void> write_register(int addr, std::uint16_t value) override {
    if (auto c = check(); !c) return tl::unexpected(c.error());
    if (modbus_write_register(ctx_, addr, value) == -1) return last_error();
    return {};
  }
  ModbusResult<void> write_registers(int addr, std::span<const std::uint16_t> values) override {
    if (auto c = check(); !c) return tl::unexpected(c.error());
    if (modbus_write_registers(ctx_, addr, static_cast<int>(values.size()), values.data()) == -1) return last_error();
    return {};
  }

 private:
  ModbusResult<void> check() const {
    if (!connected_) return tl::unexpected(ModbusError{ModbusFailure::link_lost, ENOTCONN, "not connected"});
    return {};
  }

  modbus_t* ctx_;
  ModbusTransport transport_;
  int unit_id_;
  std::chrono::milliseconds timeout_;
  std::string host_;
  unsigned port_ = 0;
  bool connected_ = false;
};

}  // namespace

std::string_view to_string(ModbusFailure f) {
  switch (f) {
    case ModbusFailure::timeout: return "timeout";
    case ModbusFailure::bad_data: return "bad data";
    case ModbusFailure::link_lost: return "link lost";
    case ModbusFailure::illegal_function: return "exception 01 illegal function";
    case ModbusFailure::illegal_address: return "exception 02 illegal data address";
    case ModbusFailure::illegal_value: return "exception 03 illegal data value";
    case ModbusFailure::device_failure: return "device exception";
    case ModbusFailure::other: return "error";
  }
  return "error";
}

std::chrono::milliseconds rtu_max_frame_time(int baud) {
  const double ms = 256.0 * 11.0 * 1000.0 / std::max(baud, 1);
  return std::chrono::milliseconds(static_cast<long>(std::ceil(ms)));
}

std::unique_ptr<ModbusClient> make_modbus_tcp_client(const ModbusTcpOptions& o) {
  const std::string node = unbracket_host(o.host);
  modbus_t* ctx = modbus_new_tcp_pi(node.c_str(), std::to_string(o.port).c_str());
  return std::make_unique<LibmodbusClient>(ctx, o.host, o.port, o.unit_id, o.response_timeout);
}

std::unique_ptr<ModbusClient> make_modbus_rtu_client(const ModbusRtuOptions& o) {
  modbus_t* ctx = modbus_new_rtu(o.path.c_str(), o.baud, o.parity, o.data_bits, o.stop_bits);
  auto timeout = o.response_timeout;
  if (timeout.count() == 0) {
    // One 8-register request and reply (8 + 21 bytes at 11 bits) at the line rate, + 100 ms.
    const double frame_ms = 29.0 * 11.0 * 1000.0 / std::max(o.baud, 1);
    timeout = std::chrono::milliseconds(100 + static_cast<long>(std::ceil(frame_ms)));
  }
  return std::make_unique<LibmodbusClient>(ctx, ModbusTransport::rtu, o.unit_id, timeout);
}

}  // namespace ramanbench::instruments
