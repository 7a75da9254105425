// Fixtures for the DeviceBench tests (app/core/test and tests/gui): a spectrometer whose
// acquisitions hang until released (ignoring its stop token, like a device that stopped
// answering), a sim:laser whose register model the test can reach (interlock, emission), and
// a condition wait with a generous timeout for a loaded 2-core machine.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "ramanbench/core/bench/device_bench.hpp"
#include "ramanbench/instruments/laser_fake_link.hpp"
#include "ramanbench/instruments/modbus_laser.hpp"
#include "ramanbench/instruments/profile_device.hpp"

namespace ramanbench::bench_test {

using namespace std::chrono_literals;

template <class Pred>
bool wait_until(Pred p, std::chrono::milliseconds timeout = 10000ms) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (p()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return p();
}

// Opened by the test; acquisitions block until release() or `hang` passes.
struct HangGate {
  std::chrono::milliseconds hang{0};
  std::mutex mutex;
  std::condition_variable cv;
  bool released = false;
  std::atomic<int> hung{0};  // acquisitions currently blocked
  void release() {
    {
      std::lock_guard lock(mutex);
      released = true;
    }
    cv.notify_all();
  }
};

class HangingSpectrometer final : public instruments::Spectrometer {
 public:
  HangingSpectrometer(std::unique_ptr<instruments::Spectrometer> inner, std::shared_ptr<HangGate> gate)
      : inner_(std::move(inner)), gate_(std::move(gate)) {}
  const instruments::SpectrometerIdentity& identity() const override { return inner_->identity(); }
  std::size_t pixel_count() const override { return inner_->pixel_count(); }
  const std::vector<double>& wavelength_coeffs() const override { return inner_->wavelength_coeffs(); }
  instruments::IntegrationLimits integration_limits() const override { return inner_->integration_limits(); }
  instruments::Microseconds integration() const override { return inner_->integration(); }
  Result<void> set_integration(instruments::Microseconds t) override { return inner_->set_integration(t); }
  Result<void> set_averaging(int scans) override { return inner_->set_averaging(scans); }
  int averaging() const override { return inner_->averaging(); }
  Result<instruments::SpectrumFrame> acquire(const instruments::AcquireOptions& o, std::stop_token stop) override {
    if (gate_->hang.count() > 0) {
      ++gate_->hung;
      std::unique_lock lock(gate_->mutex);
      gate_->cv.wait_for(lock, gate_->hang, [&] { return gate_->released; });  // the stop token is ignored
      --gate_->hung;
    }
    return inner_->acquire(o, stop);
  }
  std::optional<double> excitation_nm() const override { return inner_->excitation_nm(); }
  Result<double> detector_temperature_c() override { return inner_->detector_temperature_c(); }
  Result<void> reconnect() override { return inner_->reconnect(); }
  std::uint64_t bad_frames() const override { return inner_->bad_frames(); }

 private:
  std::unique_ptr<instruments::Spectrometer> inner_;
  std::shared_ptr<HangGate> gate_;
};

// sim:wasatch-785 (polystyrene) coupled to whatever `light` reports, behind a HangGate.
inline core::bench::SpectrometerOpener hanging_opener(std::shared_ptr<HangGate> gate) {
  return [gate](std::string_view uri,
                instruments::LaserIlluminationFn light) -> Result<std::unique_ptr<instruments::Spectrometer>> {
    instruments::SpectrometerOpenOptions so;
    so.laser = light;
    auto inner = instruments::open_spectrometer(uri, so);
    if (!inner) return tl::unexpected(inner.error());
    return std::unique_ptr<instruments::Spectrometer>(std::make_unique<HangingSpectrometer>(std::move(*inner), gate));
  };
}

// The sim:laser register model behind a fake Modbus link the test keeps.
inline core::bench::LaserOpener fake_link_opener(std::shared_ptr<instruments::FakeLaserLink> link) {
  return [link](std::string_view uri) -> Result<std::unique_ptr<instruments::LaserSource>> {
    instruments::ModbusLaserOptions o;
    o.name = std::string(uri);
    auto profile = instruments::find_profile("ramanbench-laser", "");
    if (!profile) return tl::unexpected(profile.error());
    return std::unique_ptr<instruments::LaserSource>(std::make_unique<instruments::ModbusLaser>(
        instruments::make_fake_modbus_client(link), *profile, instruments::SteadyClock::instance(), o));
  };
}

inline std::shared_ptr<instruments::FakeLaserLink> make_link(std::chrono::milliseconds warmup = 200ms) {
  instruments::LaserSimConfig c;
  c.warmup = warmup;
  return std::make_shared<instruments::FakeLaserLink>(instruments::SteadyClock::instance(), c);
}

inline bool device_emitting(instruments::FakeLaserLink& link) {
  std::lock_guard lock(link.mutex);
  return link.device.emission_enable();
}

}  // namespace ramanbench::bench_test
