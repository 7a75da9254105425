// Simulated USB spectrometers behind the transport seam. A SimUsbDevice is a device model
// that answers transfers with the same opcodes and byte layouts as the hardware; it never
// blocks: a bulk IN either has bytes ready, has them pending until a time, or has none.
// The in-process transport (sim_spectro_transport) and the umockdev usbdevfs handler
// (tests/usb) both drive the same model, so one simulator serves every test level.
// The simulators include no driver header: each follows its own table of the vendor
// protocol (sim_ocean_unit.hpp, sim_wasatch_unit.hpp), so a mistake in a driver's table is
// not made twice (tests/instruments check the includes).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "ramanbench/instruments/sample_library.hpp"
#include "ramanbench/instruments/sim_ocean_unit.hpp"
#include "ramanbench/instruments/sim_wasatch_unit.hpp"
#include "ramanbench/instruments/usb_transport.hpp"

namespace ramanbench::instruments {

using SimTime = std::chrono::nanoseconds;  // since the clock's epoch

// Time for simulators: the real steady clock, or a manual one whose sleep_until jumps.
class SimSpectroClock {
 public:
  virtual ~SimSpectroClock() = default;
  [[nodiscard]] virtual SimTime now() const = 0;
  virtual void sleep_until(SimTime t) = 0;
};
std::shared_ptr<SimSpectroClock> make_steady_sim_clock();

class ManualSimClock final : public SimSpectroClock {
 public:
  [[nodiscard]] SimTime now() const override { return SimTime(now_ns_.load()); }
  void sleep_until(SimTime t) override;
  void advance(SimTime d) { now_ns_ += d.count(); }

 private:
  std::atomic<std::int64_t> now_ns_{0};
};

// Faults injected on demand; each counter is consumed as it fires.
struct SimFaults {
  int stall_next_controls = 0;
  int stall_next_bulk_ins = 0;
  int drop_next_frames = 0;                         // never delivered: the host times out
  int short_next_frames = 0;                        // half a frame
  int bad_sync_next_frames = 0;                     // last byte not 0x69
  bool eeprom_text_garbage = false;                 // wavelength slot 1 reads "12x.5"
  std::optional<std::size_t> pixel_count_override;  // frames / EEPROM disagree with the model
};

struct SimBulkIn {
  enum class Status { data, pending, empty, stall, overflow, no_device } status = Status::empty;
  SimTime ready_at{0};
  std::vector<std::uint8_t> bytes;
};

class SimUsbDevice {
 public:
  virtual ~SimUsbDevice() = default;
  SimUsbDevice(const SimUsbDevice&) = delete;
  SimUsbDevice& operator=(const SimUsbDevice&) = delete;

  [[nodiscard]] const UsbDeviceDescription& description() const { return description_; }
  // Device + configuration descriptors, as sysfs `descriptors` holds them.
  [[nodiscard]] std::vector<std::uint8_t> descriptors() const;
  SimSpectroClock& clock() { return *clock_; }

  // Thread-safe: the umockdev handler runs on its own thread.
  UsbResult<std::vector<std::uint8_t>> control(const ControlSetup& setup, std::span<const std::uint8_t> out,
                                               std::size_t in_length);
  UsbResult<void> bulk_out(std::uint8_t endpoint, std::span<const std::uint8_t> data);
  SimBulkIn bulk_in(std::uint8_t endpoint, std::size_t max_length);
  // True when a bulk IN on this endpoint has (or will have) data.
  bool has_pending_in(std::uint8_t endpoint);

  void set_unplugged(bool unplugged);
  [[nodiscard]] bool unplugged() const { return unplugged_.load(); }
  template <class F>
  void with_faults(F&& f) {
    std::lock_guard lock(mutex_);
    f(faults_);
  }
  // Bytes the host wrote to bulk OUT and control OUT, for protocol assertions.
  std::vector<std::vector<std::uint8_t>> take_command_log();
  std::uint64_t frames_sent() const { return frames_sent_.load(); }

 protected:
  SimUsbDevice(UsbDeviceDescription description, std::shared_ptr<SimSpectroClock> clock, std::string manufacturer,
               std::string product);
  // Called with mutex_ held.
  virtual UsbResult<std::vector<std::uint8_t>> on_vendor_control(const ControlSetup& setup,
                                                                 std::span<const std::uint8_t> out,
                                                                 std::size_t in_length) = 0;
  virtual UsbResult<void> on_bulk_out(std::uint8_t endpoint, std::span<const std::uint8_t> data) = 0;

  void queue_in(std::uint8_t endpoint, std::vector<std::uint8_t> bytes, SimTime ready_at);
  void clear_in_queues() { in_queues_.clear(); }
  // Applies short/bad-sync/drop faults to a finished frame; false when it is dropped.
  bool apply_frame_faults(std::vector<std::uint8_t>& frame, bool has_sync);

  std::mutex mutex_;
  SimFaults faults_;
  std::shared_ptr<SimSpectroClock> clock_;
  std::mt19937_64 rng_{20261214};
  std::vector<std::vector<std::uint8_t>> command_log_;
  std::atomic<std::uint64_t> frames_sent_{0};

 private:
  struct PendingIn {
    std::vector<std::uint8_t> bytes;
    SimTime ready_at;
  };
  UsbDeviceDescription description_;
  std::string manufacturer_;
  std::string product_;
  std::map<std::uint8_t, std::deque<PendingIn>> in_queues_;
  std::atomic<bool> unplugged_{false};
};

// What a simulated spectrometer looks at and how its detector behaves.
struct SimScene {
  SampleModel sample;
  LaserIlluminationFn laser;  // external laser; empty = the built-in one (Wasatch) or dark
  DetectorModel detector;
  double temperature_c = 25;
  // Ocean simulators: the grating's span instead of the model's Raman configuration (a unit
  // set up for another excitation, e.g. 320:420 nm for 325 nm), linear over the pixels.
  std::optional<std::pair<double, double>> range_nm;
};

// Ocean legacy protocol (USB2000+, USB4000): bulk commands on 0x01, replies on 0x81, frames
// on 0x82 (USB4000 at high speed: the first 2048 bytes on 0x86; a full-speed link: all on
// 0x81), the EEPROM slots of its unit.
class SimOceanDevice final : public SimUsbDevice {
 public:
  SimOceanDevice(sim_ocean::Unit unit, SimScene scene, std::shared_ptr<SimSpectroClock> clock);
  [[nodiscard]] const sim_ocean::Variant& variant() const { return *unit_.variant; }
  [[nodiscard]] std::vector<double> wavelength_coeffs() const;
  [[nodiscard]] std::chrono::microseconds integration() const;
  void set_slot(int slot, std::string text);  // EEPROM contents (ASCII slots)
  [[nodiscard]] std::vector<std::uint8_t> eeprom_dump();

 protected:
  UsbResult<std::vector<std::uint8_t>> on_vendor_control(const ControlSetup& setup, std::span<const std::uint8_t> out,
                                                         std::size_t in_length) override;
  UsbResult<void> on_bulk_out(std::uint8_t endpoint, std::span<const std::uint8_t> data) override;

 private:
  std::vector<std::uint8_t> render_frame(double integration_ms);
  sim_ocean::Unit unit_;
  SimScene scene_;
  std::uint32_t integration_us_ = 100000;
  std::vector<double> wavelengths_nm_;
  std::vector<double> signal_cache_;
  LaserIllumination cached_for_{};
  bool cache_valid_ = false;
};

// Wasatch (FX2 / ARM): vendor control transfers, EEPROM pages, acquire 0xAD + bulk read,
// built-in laser with modulation, interlock, watchdog, a TEC, detector gain and offset, the
// trigger source. An FX2 unit sent a laser-modulation command without its 8-byte data stage
// locks up until it is power-cycled, as Wasatch.PY warns real units do.
class SimWasatchDevice final : public SimUsbDevice {
 public:
  SimWasatchDevice(sim_wasatch::Unit unit, SimScene scene, std::shared_ptr<SimSpectroClock> clock);
  void set_interlock_closed(bool closed);
  [[nodiscard]] bool laser_firing();
  [[nodiscard]] std::uint32_t integration_ms();
  [[nodiscard]] double emitted_power_mw();
  void set_drop_laser_commands(int n);       // the unit misses the next N laser-enable commands
  void set_external_trigger(bool external);  // as a unit left so by another program
  [[nodiscard]] bool locked_up();
  [[nodiscard]] float detector_gain();
  [[nodiscard]] std::int16_t detector_offset();
  [[nodiscard]] std::uint64_t modulation_period_us();
  [[nodiscard]] std::vector<std::uint8_t> eeprom_dump();

 protected:
  UsbResult<std::vector<std::uint8_t>> on_vendor_control(const ControlSetup& setup, std::span<const std::uint8_t> out,
                                                         std::size_t in_length) override;
  UsbResult<void> on_bulk_out(std::uint8_t endpoint, std::span<const std::uint8_t> data) override;

 private:
  void check_watchdog_locked();
  [[nodiscard]] double power_locked() const;
  [[nodiscard]] double temperature_locked() const;
  std::vector<std::uint8_t> render_frame();
  UsbResult<std::vector<std::uint8_t>> on_out(const ControlSetup& s, std::span<const std::uint8_t> out);
  UsbResult<std::vector<std::uint8_t>> on_in(const ControlSetup& s);
  sim_wasatch::Unit unit_;
  sim_wasatch::Fields fields_;
  bool xs_ = false;
  SimScene scene_;
  std::uint32_t integration_ms_ = 100;
  bool integration_changed_ = true;
  bool laser_enabled_ = false;
  bool modulation_ = false;
  std::uint64_t period_us_ = 100;
  std::uint64_t width_us_ = 100;
  bool interlock_closed_ = true;
  bool tec_on_ = false;
  std::uint16_t tec_dac_ = 0;
  std::uint16_t watchdog_s_ = 10;
  bool external_trigger_ = false;
  bool locked_up_ = false;
  std::uint16_t gain_wire_ = 0x0100;  // power-on: gain 1.0, offset 0, until the host sets them
  std::int16_t offset_ = 0;
  SimTime last_command_{0};
  int drop_laser_commands_ = 0;
  std::vector<double> wavelengths_nm_;
};

// The in-process transport over a simulated device (protocol tests, in-process benchmarks).
std::unique_ptr<UsbTransport> make_sim_transport(std::shared_ptr<SimUsbDevice> device);
UsbOpener sim_opener(std::shared_ptr<SimUsbDevice> device);

// What a sim: URI says about the unit itself (the scene is the rest).
struct SimUnitOptions {
  std::string serial;                     // empty: derived from the model and the index
  int index = 0;                          // the n-th simulated unit of its model in this process
  std::vector<std::uint8_t> eeprom_dump;  // empty: the model's default unit
  std::string eeprom_source;              // the dump's file name, for errors
  bool full_speed = false;                // Ocean: a USB 1.1 link
  std::uint16_t wasatch_product_id = sim_wasatch::k_pid_fx2_silicon;
};

// The simulated devices of the URIs: "usb2000plus", "usb4000", "wasatch-785".
Result<std::shared_ptr<SimUsbDevice>> make_sim_spectrometer_device(std::string_view model, SimScene scene,
                                                                   std::shared_ptr<SimSpectroClock> clock,
                                                                   const SimUnitOptions& unit = {});
// The serial a simulated unit reports when the URI names none: model prefix and index.
std::string default_sim_serial(std::string_view model, int index);
// Default laser each simulated model's bench uses when no laser is coupled.
LaserIllumination default_sim_laser(std::string_view model);

}  // namespace ramanbench::instruments
