// The PowerMeter interface: a sensor that measures the laser power at the sample. Drivers
// (the Mini-Circuits PWR-SEN HID protocol over hidapi) and the simulated sensor implement it;
// open_power_meter(URI) picks one: hid://20ce:0011[?serial=S&profile=optical|rf] or
// sim:power-meter?coupling=F&offset_mw=X&noise_mw=S&laser=NM:MW|off&seed=N.
//
// Wavelength or frequency [D]: the PWR-SEN protocol carries one 16-bit calibration word with
// every read (an RF sensor's frequency in MHz). The bench thinks in wavelengths, so the
// interface takes set_wavelength_nm() and a profile maps it onto that word: the `optical`
// profile (default) sends the wavelength in whole nm (785 nm -> [3, 17]), the `rf` profile
// refuses wavelengths and takes set_frequency_mhz() (1-6000 MHz), as the RF sensor expects.
//
// Thread contract: not thread-safe. One thread owns a PowerMeter and makes every call on it
// (the bench's PowerMeterWorker or the batch runner; docs/architecture.md, "Device workers");
// read_power() waits out the meter's poll interval on that thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "ramanbench/instruments/clock.hpp"
#include "ramanbench/instruments/spectrometer.hpp"  // LaserIllumination, LaserIlluminationFn
#include "ramanbench/base/error.hpp"

namespace ramanbench::instruments {

enum class PowerMeterMode { low_noise, fast };
std::string_view to_string(PowerMeterMode mode);

// How set_wavelength_nm maps onto the device's calibration word.
enum class PowerMeterProfile { optical, rf };
std::string_view to_string(PowerMeterProfile profile);

struct PowerMeterIdentity {
  std::string vendor;    // "Mini-Circuits", "simulated Mini-Circuits"
  std::string model;     // as the device names itself ("PWR-SEN-6GHS+")
  std::string serial;    // as the device reports it (command 105)
  std::string firmware;  // USB bcdDevice: the protocol has no firmware query
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string uri;  // how it was opened, for messages and metadata
};

struct PowerReading {
  double power_mw = 0;        // 10^(dBm/10)
  double power_dbm = 0;       // as the device sent it
  Clock::TimePoint at{};      // when the reply arrived (the meter's clock)
  std::string timestamp_utc;  // the same moment, ISO 8601
};

class PowerMeter {
 public:
  virtual ~PowerMeter() = default;

  [[nodiscard]] virtual const PowerMeterIdentity& identity() const = 0;
  [[nodiscard]] virtual PowerMeterProfile profile() const = 0;

  virtual Result<void> set_wavelength_nm(double wavelength_nm) = 0;
  virtual Result<void> set_frequency_mhz(unsigned frequency_mhz) = 0;
  [[nodiscard]] virtual std::uint16_t calibration_word() const = 0;  // what each read sends
  virtual Result<void> set_mode(PowerMeterMode mode) = 0;
  [[nodiscard]] virtual PowerMeterMode mode() const = 0;

  // Reads are paced at the poll interval (default 200 ms, 5 Hz): a read asked for earlier
  // waits until the interval since the previous one has passed.
  virtual void set_poll_interval(Clock::Duration interval) = 0;
  [[nodiscard]] virtual Clock::Duration poll_interval() const = 0;

  // One reading; bounded by the reply timeout, never hangs. Garbage, a wrong echo, a short
  // reply or no reply are errors naming the device and the byte at fault.
  virtual Result<PowerReading> read_power() = 0;
  virtual Result<double> temperature_c() = 0;

  // Opens the device again after an unplug and re-applies mode and calibration word.
  virtual Result<void> reconnect() = 0;
  // Replies rejected since open (garbage, wrong echo, short).
  [[nodiscard]] virtual std::uint64_t bad_replies() const = 0;
};

// What the simulated sensor does (URI parameters of sim:power-meter).
struct SimPowerMeterOptions {
  double coupling = 1.0;   // fraction of the emitted power that reaches the sensor
  double offset_mw = 0.0;  // zero offset of the sensor
  double noise_mw = 0.0;   // standard deviation of one low-noise reading (fast mode: 3x)
  std::uint64_t seed = 20261214;
  // What follows a value in a reply: 0x00 (the programming notes), or the 0xFF or space
  // padding some firmware sends instead.
  std::uint8_t pad_byte = 0x00;
};

class TraceSink;

struct PowerMeterOpenOptions {
  LaserIlluminationFn laser;             // the laser a simulated sensor follows (overrides ?laser=)
  std::shared_ptr<Clock> clock;          // default: the steady clock; a ManualClock runs on virtual time
  std::shared_ptr<TraceSink> usb_trace;  // every HID report written here (usb_trace.hpp)
};

Result<std::unique_ptr<PowerMeter>> open_power_meter(std::string_view uri, const PowerMeterOpenOptions& options = {});

// The batch runner's hook (power at the sample, mW): one read of `meter` per call.
std::function<Result<double>()> power_at_sample_reader(std::shared_ptr<PowerMeter> meter);

}  // namespace ramanbench::instruments
