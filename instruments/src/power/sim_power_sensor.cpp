// The simulated PWR-SEN sensor: request parsing, the measurement model, reply formatting and
// fault injection; plus its in-process HidTransport and the clock adapter.
#include <algorithm>
#include <cmath>
#include <cstring>

#include <cstdio>

#include "ramanbench/instruments/power_meter_sim.hpp"

namespace ramanbench::instruments {
namespace {

// The sensor's own table, from Mini-Circuits' "Programming Instruction of using mini-circuits
// Power Sensor PWR-SEN-6GHS+" (64-byte interrupt reports; VID 0x20CE, PID 0x11): byte 0 of
// every reply echoes the command; 102 = read power (bytes 1-2 the frequency word, MSB first;
// the reply holds 6 ASCII characters of dBm in bytes 1-6, then 0), 103 = temperature,
// 104 = model name, 105 = serial (ASCII from byte 1, ending in 0), 15 = mode (byte 1: 0 low
// noise, 1 fast). hidraw hands the device's reports over with a leading report ID 0x00.
namespace pwrsen_sim {
constexpr std::uint16_t vendor_id = 0x20CE;
constexpr std::uint16_t product_id = 0x0011;
constexpr std::size_t report_bytes = 64;
constexpr std::size_t write_bytes = report_bytes + 1;
constexpr std::uint8_t cmd_mode = 15;
constexpr std::uint8_t cmd_read_power = 102;
constexpr std::uint8_t cmd_temperature = 103;
constexpr std::uint8_t cmd_model = 104;
constexpr std::uint8_t cmd_serial = 105;

// The device writes at most 6 characters: two decimals where they fit.
std::string dbm_text(double dbm) {
  char buf[32];
  for (int decimals = 2; decimals >= 0; --decimals) {
    std::snprintf(buf, sizeof buf, "%.*f", decimals, dbm);
    if (std::string(buf).size() <= 6) break;
  }
  return buf;
}
}  // namespace pwrsen_sim

constexpr std::size_t k_short_reply = 32;

class ClockAdapter final : public SimSpectroClock {
 public:
  explicit ClockAdapter(std::shared_ptr<Clock> clock) : clock_(std::move(clock)) {}
  [[nodiscard]] SimTime now() const override {
    return std::chrono::duration_cast<SimTime>(clock_->now().time_since_epoch());
  }
  void sleep_until(SimTime t) override {
    clock_->sleep_until(Clock::TimePoint(std::chrono::duration_cast<Clock::Duration>(t)));
  }

 private:
  std::shared_ptr<Clock> clock_;
};

class SimHidTransport final : public HidTransport {
 public:
  explicit SimHidTransport(std::shared_ptr<SimPowerSensor> sensor) : sensor_(std::move(sensor)) {}

  HidResult<std::size_t> write(std::span<const std::uint8_t> data) override {
    if (auto r = sensor_->write_report(data); !r) return tl::unexpected(r.error());
    return data.size();
  }

  HidResult<std::size_t> read(std::span<std::uint8_t> buffer, HidTimeout timeout) override {
    auto& clock = sensor_->clock();
    const SimTime deadline = clock.now() + std::chrono::duration_cast<SimTime>(timeout);
    for (;;) {
      auto r = sensor_->read_report();
      switch (r.status) {
        case SimHidRead::Status::data: {
          const auto n = std::min(buffer.size(), r.bytes.size());
          std::memcpy(buffer.data(), r.bytes.data(), n);
          return n;
        }
        case SimHidRead::Status::pending:
          if (r.ready_at > deadline) {
            clock.sleep_until(deadline);
            return hid_fail(HidErrc::timeout, "no input report within " + std::to_string(timeout.count()) + " ms");
          }
          clock.sleep_until(r.ready_at);
          continue;
        case SimHidRead::Status::empty:
          clock.sleep_until(deadline);
          return hid_fail(HidErrc::timeout, "no input report within " + std::to_string(timeout.count()) + " ms");
        case SimHidRead::Status::no_device: return hid_fail(HidErrc::no_device, "simulated sensor unplugged");
      }
    }
  }

  [[nodiscard]] const HidDeviceInfo& description() const override { return sensor_->description(); }

 private:
  std::shared_ptr<SimPowerSensor> sensor_;
};

}  // namespace

SimPowerSensor::SimPowerSensor(SimPowerMeterOptions options, LaserIlluminationFn laser,
                               std::shared_ptr<SimSpectroClock> clock, std::string serial, std::string model)
    : options_(options),
      laser_(std::move(laser)),
      clock_(clock ? std::move(clock) : make_steady_sim_clock()),
      model_(std::move(model)),
      rng_(options.seed) {
  description_.vendor_id = pwrsen_sim::vendor_id;
  description_.product_id = pwrsen_sim::product_id;
  description_.path = "sim:power-meter";
  description_.serial = std::move(serial);
  description_.manufacturer = "Mini-Circuits";
  description_.product = model_;
  description_.release_number = 0x0100;
  description_.interface_number = 0;
}

std::vector<std::uint8_t> SimPowerSensor::report_descriptor() {
  return {0x06, 0x00, 0xFF,  // usage page: vendor defined 0xFF00
          0x09, 0x01,        // usage 1
          0xA1, 0x01,        // collection (application)
          0x15, 0x00,        //   logical minimum 0
          0x26, 0xFF, 0x00,  //   logical maximum 255
          0x75, 0x08,        //   report size 8 bits
          0x95, 0x40,        //   report count 64
          0x09, 0x01,        //   usage 1
          0x81, 0x02,        //   input (data, variable, absolute)
          0x95, 0x40,        //   report count 64
          0x09, 0x01,        //   usage 1
          0x91, 0x02,        //   output (data, variable, absolute)
          0xC0};             // end collection
}

double SimPowerSensor::expected_locked() const {
  const LaserIllumination l = laser_ ? laser_() : LaserIllumination{};
  const double emitted = l.emitting ? l.power_mw : 0.0;
  return options_.coupling * emitted + options_.offset_mw;
}

std::vector<std::uint8_t> SimPowerSensor::text_reply(std::uint8_t command, const std::string& text) const {
  // The text from byte 1, then 0 to the end of the report (the notes); some firmware pads with
  // 0xFF or spaces instead, so no 0 follows the text at all (pad_byte).
  std::vector<std::uint8_t> r(pwrsen_sim::report_bytes, options_.pad_byte);
  r[0] = command;
  std::memcpy(r.data() + 1, text.data(), std::min(text.size(), pwrsen_sim::report_bytes - 2));
  return r;
}

std::vector<std::uint8_t> SimPowerSensor::power_reply_locked() {
  const double sigma = options_.noise_mw * (mode_ == PowerMeterMode::fast ? 3.0 : 1.0);
  double mw = expected_locked();
  if (sigma > 0) mw += std::normal_distribution<double>(0.0, sigma)(rng_);
  // Below the sensor's floor it reads the floor, as a dark sensor does.
  const double dbm = mw > std::pow(10.0, k_floor_dbm / 10.0) ? 10.0 * std::log10(mw) : k_floor_dbm;
  ++readings_;
  return text_reply(pwrsen_sim::cmd_read_power, pwrsen_sim::dbm_text(dbm));
}

void SimPowerSensor::queue_locked(std::vector<std::uint8_t> reply, SimTime ready_at) {
  if (faults_.drop_next > 0) {
    --faults_.drop_next;
    return;
  }
  if (faults_.garbage_next > 0) {
    --faults_.garbage_next;
    if (reply[0] == pwrsen_sim::cmd_read_power) {
      const char bad[] = "-1x.25";
      std::memcpy(reply.data() + 1, bad, 6);
    } else {
      std::fill(reply.begin() + 1, reply.end(), std::uint8_t{0x07});  // control bytes (0xFF is padding)
    }
  }
  if (faults_.wrong_echo_next > 0) {
    --faults_.wrong_echo_next;
    reply[0] = static_cast<std::uint8_t>(reply[0] + 1);
  }
  if (faults_.short_next > 0) {
    --faults_.short_next;
    reply.resize(k_short_reply);
  }
  replies_.push_back({std::move(reply), ready_at});
}

HidResult<void> SimPowerSensor::write_report(std::span<const std::uint8_t> data) {
  if (unplugged_) return hid_fail(HidErrc::no_device, "simulated sensor unplugged");
  std::lock_guard lock(mutex_);
  write_log_.emplace_back(data.begin(), data.end());
  // hidraw takes byte 0 as the report ID; this device has none, so anything else (or a
  // report that is not 64 bytes) never reaches it as a command.
  if (data.size() != pwrsen_sim::write_bytes || data[0] != 0) {
    ++malformed_writes_;
    return {};
  }
  const auto* report = data.data() + 1;
  const SimTime now = clock_->now();
  switch (report[0]) {
    case pwrsen_sim::cmd_read_power:
      word_ = static_cast<std::uint16_t>((report[1] << 8) | report[2]);
      queue_locked(power_reply_locked(),
                   now + (mode_ == PowerMeterMode::fast ? k_fast_conversion : k_low_noise_conversion));
      break;
    case pwrsen_sim::cmd_mode:
      if (report[1] > 1) {
        ++malformed_writes_;
        break;
      }
      mode_ = report[1] == 1 ? PowerMeterMode::fast : PowerMeterMode::low_noise;
      queue_locked(text_reply(pwrsen_sim::cmd_mode, ""), now + k_text_reply);
      break;
    case pwrsen_sim::cmd_model: queue_locked(text_reply(pwrsen_sim::cmd_model, model_), now + k_text_reply); break;
    case pwrsen_sim::cmd_serial:
      queue_locked(text_reply(pwrsen_sim::cmd_serial, description_.serial), now + k_text_reply);
      break;
    case pwrsen_sim::cmd_temperature:
      queue_locked(text_reply(pwrsen_sim::cmd_temperature, "+27.25"), now + k_text_reply);
      break;
    default: ++malformed_writes_; break;  // unknown commands go unanswered
  }
  return {};
}

SimHidRead SimPowerSensor::read_report() {
  SimHidRead out;
  if (unplugged_) {
    out.status = SimHidRead::Status::no_device;
    return out;
  }
  std::lock_guard lock(mutex_);
  if (replies_.empty()) return out;
  auto& front = replies_.front();
  if (front.ready_at > clock_->now()) {
    out.status = SimHidRead::Status::pending;
    out.ready_at = front.ready_at;
    return out;
  }
  out.status = SimHidRead::Status::data;
  out.bytes = std::move(front.bytes);
  replies_.pop_front();
  return out;
}

void SimPowerSensor::set_unplugged(bool unplugged) {
  std::lock_guard lock(mutex_);
  unplugged_ = unplugged;
  if (unplugged) replies_.clear();  // what was in flight is lost with the device
}

void SimPowerSensor::set_laser(LaserIlluminationFn laser) {
  std::lock_guard lock(mutex_);
  laser_ = std::move(laser);
}

std::vector<std::vector<std::uint8_t>> SimPowerSensor::take_write_log() {
  std::lock_guard lock(mutex_);
  return std::exchange(write_log_, {});
}

std::uint16_t SimPowerSensor::calibration_word() {
  std::lock_guard lock(mutex_);
  return word_;
}

PowerMeterMode SimPowerSensor::mode() {
  std::lock_guard lock(mutex_);
  return mode_;
}

double SimPowerSensor::expected_power_mw() {
  std::lock_guard lock(mutex_);
  return expected_locked();
}

std::unique_ptr<HidTransport> make_sim_hid_transport(std::shared_ptr<SimPowerSensor> sensor) {
  return std::make_unique<SimHidTransport>(std::move(sensor));
}

HidOpener sim_hid_opener(std::shared_ptr<SimPowerSensor> sensor) {
  return [sensor]() -> HidResult<std::unique_ptr<HidTransport>> {
    if (sensor->unplugged()) return hid_fail(HidErrc::not_found, "simulated sensor is unplugged");
    return make_sim_hid_transport(sensor);
  };
}

std::shared_ptr<SimSpectroClock> sim_clock_over(std::shared_ptr<Clock> clock) {
  return std::make_shared<ClockAdapter>(std::move(clock));
}

}  // namespace ramanbench::instruments
