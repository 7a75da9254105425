// Private: the Wasatch driver class and its built-in laser (wasatch_spectrometer.cpp,
// wasatch_laser.cpp).
#pragma once

#include "spectrometer/wasatch_spectrometer.hpp"
#include "spectrometer/spectrometer_detail.hpp"

namespace ramanbench::instruments {

class WasatchSpectrometer;

class WasatchLaser final : public BuiltinLaser {
 public:
  explicit WasatchLaser(WasatchSpectrometer& owner) : owner_(owner) {}
  Result<void> set_power_mw(double power_mw) override;
  Result<void> set_enabled(bool on) override;
  Result<bool> enabled() override;
  Result<InterlockState> interlock() override;
  Result<void> set_watchdog(std::chrono::seconds period) override;
  [[nodiscard]] double max_power_mw() const override;
  void forget_power() { power_set_ = false; }

 private:
  WasatchSpectrometer& owner_;
  bool power_set_ = false;
  bool commanded_ = false;  // Series-XS: the last enable command sent
};

class WasatchSpectrometer final : public Spectrometer {
 public:
  WasatchSpectrometer(const WasatchModel& model, UsbOpener opener);
  Result<void> connect();

  [[nodiscard]] const SpectrometerIdentity& identity() const override { return identity_; }
  [[nodiscard]] std::size_t pixel_count() const override { return eeprom_.active_pixels; }
  [[nodiscard]] const std::vector<double>& wavelength_coeffs() const override { return wavelength_coeffs_; }
  [[nodiscard]] IntegrationLimits integration_limits() const override;
  [[nodiscard]] Microseconds integration() const override { return integration_; }
  Result<void> set_integration(Microseconds t) override;
  Result<void> set_averaging(int scans) override;
  [[nodiscard]] int averaging() const override { return averaging_; }
  Result<SpectrumFrame> acquire(const AcquireOptions& options, std::stop_token stop) override;
  [[nodiscard]] std::optional<double> excitation_nm() const override;
  [[nodiscard]] std::optional<double> saturation_counts() const override { return 0xFFFE; }
  Result<double> detector_temperature_c() override;
  Result<void> set_cooler(bool on, std::optional<double> setpoint_c) override;
  [[nodiscard]] std::optional<std::pair<double, double>> cooler_range_c() const override {
    if (!eeprom_.has_cooling) return std::nullopt;
    return std::make_pair(static_cast<double>(eeprom_.tec_min_c), static_cast<double>(eeprom_.tec_max_c));
  }
  BuiltinLaser* builtin_laser() override { return eeprom_.has_laser ? &laser_ : nullptr; }
  Result<std::vector<std::uint8_t>> eeprom_dump() override;
  Result<void> reconnect() override;
  [[nodiscard]] std::uint64_t bad_frames() const override { return bad_frames_; }

  // Vendor transfers (the laser uses them too): out() with the model's default data stage,
  // out_with_buffer() with the 8-byte buffer some commands always take.
  Result<void> out(std::uint8_t request, std::uint16_t value = 0, std::uint16_t index = 0);
  Result<void> out_with_buffer(std::uint8_t request, std::uint16_t value, std::uint16_t index = 0,
                               std::uint8_t byte0 = 0);
  Result<std::vector<std::uint8_t>> in(std::uint8_t request, std::uint16_t value, std::uint16_t index,
                                       std::size_t length);
  [[nodiscard]] const WasatchEeprom& eeprom() const { return eeprom_; }
  [[nodiscard]] const WasatchModel& model() const { return model_; }
  [[nodiscard]] bool series_xs() const { return series_xs_; }
  [[nodiscard]] const WasatchPages& eeprom_pages() const { return eeprom_pages_; }

 private:
  Result<void> send(std::uint8_t request, std::uint16_t value, std::uint16_t index,
                    std::span<const std::uint8_t> payload);
  Result<void> restore_known_state();
  Result<std::vector<std::uint16_t>> read_frame();
  Result<void> apply_integration();

  const WasatchModel& model_;
  UsbOpener opener_;
  std::unique_ptr<UsbTransport> usb_;
  WasatchEeprom eeprom_;
  WasatchPages eeprom_pages_{};
  bool series_xs_ = false;
  bool first_connect_ = true;
  SpectrometerIdentity identity_;
  std::vector<double> wavelength_coeffs_;
  Microseconds integration_{100000};
  Microseconds previous_integration_{100000};
  int averaging_ = 1;
  std::uint64_t generation_ = 0;
  std::uint64_t exposed_generation_ = 0;
  std::uint64_t bad_frames_ = 0;
  WasatchLaser laser_{*this};
  detail::LogOnce log_;
};

}  // namespace ramanbench::instruments
