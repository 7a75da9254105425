// The in-process Modbus client over the simulated RBL-1 device.
#include <fmt/core.h>

#include "ramanbench/instruments/laser_fake_link.hpp"

namespace ramanbench::instruments {
namespace {

ModbusFailure exception_failure(std::uint8_t code) {
  switch (code) {
    case modbus_exception::illegal_function: return ModbusFailure::illegal_function;
    case modbus_exception::illegal_address: return ModbusFailure::illegal_address;
    default: return ModbusFailure::illegal_value;
  }
}

class FakeModbusClient final : public ModbusClient {
 public:
  explicit FakeModbusClient(std::shared_ptr<FakeLaserLink> link) : link_(std::move(link)) {}
  [[nodiscard]] ModbusTransport transport() const override { return link_->transport; }
  [[nodiscard]] std::chrono::milliseconds response_timeout() const override { return std::chrono::milliseconds(200); }

  ModbusResult<void> connect() override {
    std::lock_guard lock(link_->mutex);
    link_->connects++;
    link_->log.emplace_back("connect");
    if (link_->faults.link_down)
      return tl::unexpected(ModbusError{ModbusFailure::link_lost, 111, "Connection refused"});
    connected_ = true;
    return {};
  }
  void close() override { connected_ = false; }
  void flush() override {
    std::lock_guard lock(link_->mutex);
    link_->flushes++;
    link_->log.emplace_back("flush");
  }

  ModbusResult<std::vector<bool>> read_coils(int addr, int count) override {
    return transact<std::vector<bool>>(fmt::format("r coil {}", addr), false, [&](std::vector<bool>& out) {
      return link_->device.read_coils(addr, count, out);
    });
  }
  ModbusResult<std::vector<std::uint16_t>> read_holding(int addr, int count) override {
    return transact<std::vector<std::uint16_t>>(
        fmt::format("r HR {}", addr), false,
        [&](std::vector<std::uint16_t>& out) { return link_->device.read_holding(addr, count, out); });
  }
  ModbusResult<std::vector<std::uint16_t>> read_input(int addr, int count) override {
    return transact<std::vector<std::uint16_t>>(
        fmt::format("r IR {}", addr), false,
        [&](std::vector<std::uint16_t>& out) { return link_->device.read_input(addr, count, out); });
  }
  ModbusResult<void> write_coil(int addr, bool value) override {
    auto r = transact<int>(fmt::format("w coil {}={}", addr, value ? 1 : 0), true, [&](int&) -> std::uint8_t {
      if (addr == 0 && link_->faults.dropped_emission_writes > 0) {
        link_->faults.dropped_emission_writes--;
        return modbus_exception::none;
      }
      return link_->device.write_coil(addr, value, link_->clock.now());
    });
    if (!r) return tl::unexpected(r.error());
    return {};
  }
  ModbusResult<void> write_register(int addr, std::uint16_t value) override {
    auto r = transact<int>(fmt::format("w HR {}={}", addr, value), true, [&](int&) {
      return link_->device.write_registers(addr, std::span<const std::uint16_t>(&value, 1), true, link_->clock.now());
    });
    if (!r) return tl::unexpected(r.error());
    return {};
  }
  ModbusResult<void> write_registers(int addr, std::span<const std::uint16_t> values) override {
    auto r =
        transact<int>(fmt::format("w HR {}..{}", addr, addr + static_cast<int>(values.size()) - 1), true,
                      [&](int&) { return link_->device.write_registers(addr, values, false, link_->clock.now()); });
    if (!r) return tl::unexpected(r.error());
    return {};
  }

 private:
  template <class T, class F>
  ModbusResult<T> transact(std::string what, bool is_write, F&& apply) {
    std::lock_guard lock(link_->mutex);
    auto& f = link_->faults;
    link_->transactions++;
    link_->log.push_back(std::move(what));
    if (f.link_down || !connected_)
      return tl::unexpected(ModbusError{ModbusFailure::link_lost, 104, "Connection reset by peer"});
    link_->device.step(link_->clock.now());
    if (f.timeouts > 0) {
      f.timeouts--;
      link_->clock.sleep_for(response_timeout());
      return tl::unexpected(ModbusError{ModbusFailure::timeout, 110, "Connection timed out"});
    }
    if (f.bad_data > 0) {
      f.bad_data--;
      return tl::unexpected(ModbusError{ModbusFailure::bad_data, 0, "Invalid data"});
    }
    if (f.exceptions > 0 && f.exception) {
      f.exceptions--;
      return tl::unexpected(ModbusError{*f.exception, 0, std::string(to_string(*f.exception))});
    }
    T out{};
    const std::uint8_t code = apply(out);
    if (is_write && f.timeouts_after_write > 0) {
      f.timeouts_after_write--;
      link_->clock.sleep_for(response_timeout());
      return tl::unexpected(ModbusError{ModbusFailure::timeout, 110, "Connection timed out"});
    }
    if (code != modbus_exception::none) {
      const auto failure = exception_failure(code);
      return tl::unexpected(ModbusError{failure, 0, std::string(to_string(failure))});
    }
    return out;
  }

  std::shared_ptr<FakeLaserLink> link_;
  bool connected_ = false;
};

}  // namespace

std::unique_ptr<ModbusClient> make_fake_modbus_client(std::shared_ptr<FakeLaserLink> link) {
  return std::make_unique<FakeModbusClient>(std::move(link));
}

}  // namespace ramanbench::instruments
