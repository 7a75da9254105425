// The Spectrometer interface every driver and simulator implements: identity, pixel axis
// from the device's own calibration, integration time, averaging, cancellable acquisition,
// detector temperature/cooler and a built-in laser where the hardware has them.
//
// Thread contract: not thread-safe. One thread owns a Spectrometer and makes every call on it
// (the bench's SpectrometerWorker, the batch runner or the series recorder's producer;
// docs/architecture.md, "Device workers"). The one thing another thread may do is request a
// stop on the stop_token passed to acquire(), which ends the acquisition within one exposure.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ramanbench/base/error.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::instruments {

using Microseconds = std::chrono::microseconds;

struct SpectrometerIdentity {
  std::string vendor;  // "Ocean Optics", "Wasatch Photonics", "simulated ..."
  std::string model;   // "USB2000+", "WP-785"
  std::string serial;
  std::string firmware;
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
};

struct IntegrationLimits {
  Microseconds min{0};
  Microseconds max{0};  // exclusive, as the vendors check min <= t < max
};

// What the sample sees of a laser: the spectrometer simulators take it through this, so any
// LaserSource (simulated or driven) can be coupled without this library depending on it.
struct LaserIllumination {
  bool emitting = false;
  double power_mw = 0;
  double wavelength_nm = 0;
};
using LaserIlluminationFn = std::function<LaserIllumination()>;

// One exposure (or the average of several), raw counts always kept.
struct SpectrumFrame {
  std::vector<std::uint16_t> raw;  // the last raw frame as the device sent it
  std::vector<double> counts;      // averaged, then the corrections that were asked for
  Microseconds integration{0};
  int averaged = 1;
  std::uint64_t settings_generation = 0;  // frames from an older generation are never returned
  std::size_t saturated_pixels = 0;       // pixels at or above the saturation level
  std::vector<std::string> processing;    // corrections applied, in order
  std::string timestamp_utc;
};

struct AcquireOptions {
  bool electric_dark = false;  // subtract the mean of the optically masked pixels
  bool nonlinearity =
      false;  // divide by the EEPROM polynomial (after the dark; docs/protocols.md, "Ocean frames and corrections")
};

enum class InterlockState { closed_may_fire, open, not_readable };

// A laser inside the spectrometer (Wasatch). Power must be set before enable is accepted.
class BuiltinLaser {
 public:
  virtual ~BuiltinLaser() = default;
  virtual Result<void> set_power_mw(double power_mw) = 0;
  virtual Result<void> set_enabled(bool on) = 0;  // read back and retried
  virtual Result<bool> enabled() = 0;
  virtual Result<InterlockState> interlock() = 0;
  virtual Result<void> set_watchdog(std::chrono::seconds period) = 0;  // > 0, laser off only
  [[nodiscard]] virtual double max_power_mw() const = 0;
};

class Spectrometer {
 public:
  virtual ~Spectrometer() = default;

  [[nodiscard]] virtual const SpectrometerIdentity& identity() const = 0;
  [[nodiscard]] virtual std::size_t pixel_count() const = 0;
  [[nodiscard]] virtual const std::vector<double>& wavelength_coeffs() const = 0;  // px -> nm
  [[nodiscard]] virtual IntegrationLimits integration_limits() const = 0;
  [[nodiscard]] virtual Microseconds integration() const = 0;
  virtual Result<void> set_integration(Microseconds integration) = 0;
  virtual Result<void> set_averaging(int scans) = 0;
  [[nodiscard]] virtual int averaging() const = 0;

  // Blocks for at most averaging x (integration + the transfer timeout); `stop` is checked
  // before every exposure, so a cancel takes effect within one exposure.
  virtual Result<SpectrumFrame> acquire(const AcquireOptions& options = {}, std::stop_token stop = {}) = 0;

  [[nodiscard]] virtual std::optional<double> excitation_nm() const { return std::nullopt; }
  [[nodiscard]] virtual std::optional<double> saturation_counts() const { return std::nullopt; }
  virtual Result<double> detector_temperature_c() { return fail(Errc::unsupported, "no detector thermometer"); }
  virtual Result<void> set_cooler(bool /*on*/, std::optional<double> /*setpoint_c*/) {
    return fail(Errc::unsupported, "no detector cooler");
  }
  // The detector cooler's set-point range (degC, min and max) where the unit has one.
  [[nodiscard]] virtual std::optional<std::pair<double, double>> cooler_range_c() const { return std::nullopt; }
  virtual BuiltinLaser* builtin_laser() { return nullptr; }
  // The unit's EEPROM as the vendor's read command returns it (docs/protocols.md, "EEPROM
  // dumps"): Wasatch pages 0-7 (512 bytes), Ocean the 17-byte replies for slots 0-19 (340).
  virtual Result<std::vector<std::uint8_t>> eeprom_dump() { return fail(Errc::unsupported, "no EEPROM to dump"); }

  // Reopens the device after an unplug or repeated errors and re-applies the settings.
  virtual Result<void> reconnect() = 0;

  // Counters of bad frames dropped (short, bad sync, wrong length) since open.
  [[nodiscard]] virtual std::uint64_t bad_frames() const = 0;

  // Driver-specific settings for the spectrum metadata (key, value), e.g. a camera's achieved
  // exposure and gain; to_spectrum copies them into meta.extra.
  [[nodiscard]] virtual std::vector<std::pair<std::string, std::string>> settings_metadata() const { return {}; }

  [[nodiscard]] std::vector<double> wavelengths_nm() const;
};

// The frame as a Spectrum with the x axis in nm and the metadata filled in.
spectra::Spectrum to_spectrum(const Spectrometer& device, const SpectrumFrame& frame, std::string_view sample = {});

class TraceSink;

struct SpectrometerOpenOptions {
  LaserIlluminationFn laser;             // couples a simulator to an external laser (overrides ?laser=)
  bool virtual_time = false;             // simulators only: exposures take no wall-clock time
  std::shared_ptr<TraceSink> usb_trace;  // every USB transfer written here (usb_trace.hpp)
};

// usb://VID:PID[?serial=S] (Ocean or Wasatch by the model table), sim:usb2000plus,
// sim:usb4000, sim:wasatch-785 with ?sample=NAME and &laser=NM:MW | off.
// Camera spectrometers: camera://0, camera:///dev/video0, camera-file://PATTERN (each with
// ?calibration=FILE) and sim:camera (camera_spectrometer.hpp).
Result<std::unique_ptr<Spectrometer>> open_spectrometer(std::string_view uri,
                                                        const SpectrometerOpenOptions& options = {});

}  // namespace ramanbench::instruments
