// Private: the OOI driver class (ocean_spectrometer.cpp).
#pragma once

#include <array>

#include "spectrometer/ocean_spectrometer.hpp"
#include "spectrometer/spectrometer_detail.hpp"

namespace ramanbench::instruments {

class OceanSpectrometer final : public Spectrometer {
 public:
  OceanSpectrometer(const OceanModel& model, UsbOpener opener, OceanOpenOptions options);
  Result<void> connect();

  [[nodiscard]] const SpectrometerIdentity& identity() const override { return identity_; }
  [[nodiscard]] std::size_t pixel_count() const override { return model_.pixels; }
  [[nodiscard]] const std::vector<double>& wavelength_coeffs() const override { return wavelength_coeffs_; }
  [[nodiscard]] IntegrationLimits integration_limits() const override {
    return {model_.min_integration, model_.max_integration};
  }
  [[nodiscard]] Microseconds integration() const override { return integration_; }
  Result<void> set_integration(Microseconds t) override;
  Result<void> set_averaging(int scans) override;
  [[nodiscard]] int averaging() const override { return averaging_; }
  Result<SpectrumFrame> acquire(const AcquireOptions& options, std::stop_token stop) override;
  [[nodiscard]] std::optional<double> saturation_counts() const override { return saturation_; }
  Result<void> reconnect() override;
  [[nodiscard]] std::uint64_t bad_frames() const override { return bad_frames_; }
  Result<std::vector<std::uint8_t>> eeprom_dump() override;

 private:
  Result<void> send(std::initializer_list<std::uint8_t> bytes);
  Result<void> send(std::span<const std::uint8_t> bytes);
  Result<std::vector<std::uint8_t>> read_reply(std::size_t expected);
  Result<std::string> slot_text(int slot);
  Result<void> read_eeprom();
  Result<void> apply_settings();
  Result<std::vector<std::uint16_t>> read_frame();
  Result<std::vector<std::uint16_t>> good_frame();
  void drain();

  const OceanModel& model_;
  UsbOpener opener_;
  OceanOpenOptions options_;
  std::unique_ptr<UsbTransport> usb_;
  SpectrometerIdentity identity_;
  std::vector<double> wavelength_coeffs_;
  std::vector<double> nonlinearity_;
  double saturation_ = 65535;
  std::uint8_t spectrum_ep_ = 0x82;
  Microseconds integration_{100000};
  int averaging_ = 1;
  std::uint64_t generation_ = 0;
  std::uint64_t exposed_generation_ = 0;
  std::uint64_t bad_frames_ = 0;
  detail::LogOnce log_;
};

}  // namespace ramanbench::instruments
