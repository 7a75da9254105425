// DeviceBench: construction (openers, coupling), command routing, the control thread
// (discovery, calibration, batch) and the reference bands.
#include "ramanbench/core/bench/device_bench.hpp"

#include <fmt/core.h>
#include <fstream>

#include "ramanbench/instruments/device_catalog.hpp"
#include "ramanbench/instruments/discovery.hpp"
#include "ramanbench/instruments/laser_factory.hpp"
#include "ramanbench/instruments/power_meter_hid.hpp"  // discover_power_meters
#include "ramanbench/spectra/reference_standards.hpp"

namespace ramanbench::core::bench {
namespace {

using namespace std::chrono_literals;

bool is_laser_command(const UiCommand& c) {
  return holds<cmd::Arm>(c) || holds<cmd::Disarm>(c) || holds<cmd::SetPower>(c) || holds<cmd::SetWavelength>(c) ||
         holds<cmd::SetEmission>(c) || holds<cmd::ApplyLambdaOpt>(c);
}

bool is_spectrometer_command(const UiCommand& c) {
  return holds<cmd::SetIntegration>(c) || holds<cmd::SetAccumulations>(c) || holds<cmd::SetDarkSubtraction>(c) ||
         holds<cmd::TakeDark>(c) || holds<cmd::AcquireSingle>(c) || holds<cmd::SetLive>(c) || holds<cmd::Save>(c) ||
         holds<cmd::SetProcessing>(c);
}

void add_entries(std::vector<InstrumentEntry>& out, const std::vector<instruments::DiscoveredDevice>& found) {
  for (const auto& d : found) out.push_back({d.kind, d.uri, d.name, d.detail});
}

// The simulators anyone can connect to (instruments' catalogue).
std::vector<InstrumentEntry> simulators() {
  std::vector<InstrumentEntry> out;
  add_entries(out, instruments::simulator_catalog());
  return out;
}

std::vector<InstrumentEntry> discover(const std::filesystem::path& profile_dir) {
  auto out = simulators();
  auto add = [&](const std::vector<instruments::DiscoveredDevice>& found) { add_entries(out, found); };
  add(instruments::discover_usb_spectrometers());
  add(instruments::discover_power_meters());
  add(instruments::discover_serial_ports());
  if (!profile_dir.empty()) add(instruments::discover_configured(profile_dir));
  return out;
}

// What "Open results" reports: the folder and how many spectra its summary lists.
std::string results_line(const std::filesystem::path& dir) {
  std::ifstream summary(dir / "summary.csv");
  if (!summary) return fmt::format("results: {} has no summary.csv yet", dir.string());
  std::size_t rows = 0;
  for (std::string line; std::getline(summary, line);) rows += line.empty() ? 0 : 1;
  return fmt::format("results: {} ({} spectra in summary.csv)", dir.string(), rows > 0 ? rows - 1 : 0);
}

}  // namespace

std::vector<BandMarker> polystyrene_bands(const std::filesystem::path& json) {
  std::vector<BandMarker> out;
  auto standards = spectra::load_reference_standards(json);
  if (!standards) return out;
  auto ps = spectra::find_standard(*standards, "polystyrene");
  if (!ps) return out;
  for (const auto& b : ps->bands)
    if (b.relative_intensity >= 3 || b.primary) out.push_back({b.shift_cm1, fmt::format("PS {:.0f}", b.shift_cm1)});
  return out;
}

namespace {

Result<std::unique_ptr<instruments::Spectrometer>> open_coupled(std::string_view uri,
                                                                instruments::LaserIlluminationFn light) {
  instruments::SpectrometerOpenOptions so;
  so.laser = std::move(light);
  return instruments::open_spectrometer(uri, so);
}

LaserControlOptions laser_options(const DeviceBenchOptions& o) {
  LaserControlOptions l;
  l.worker = o.laser_worker;
  l.open = o.open_laser;
  if (!l.open) {
    l.open = [dir = o.profile_dir](std::string_view uri) -> Result<std::unique_ptr<instruments::LaserSource>> {
      instruments::LaserOpenOptions lo;
      lo.profile_dir = dir;
      auto laser = instruments::open_laser(uri, lo);
      if (!laser) return tl::unexpected(laser.error());
      return std::unique_ptr<instruments::LaserSource>(std::move(*laser));
    };
  }
  return l;
}

}  // namespace

DeviceBench::DeviceBench(DeviceBenchOptions options)
    : options_(std::move(options)),
      board_(options_.notify),
      laser_(board_, laser_options(options_)),
      meter_(board_, PowerMeterWorkerOptions{options_.open_power_meter ? options_.open_power_meter
                                                                       : PowerMeterOpener(open_bench_power_meter),
                                             // The simulated sensor measures what the connected laser emits.
                                             [this] { return illumination(); }, 16}),
      spectrometer_(board_,
                    SpectrometerWorkerOptions{
                        options_.open_spectrometer ? options_.open_spectrometer : SpectrometerOpener(open_coupled),
                        // The simulated sample sees exactly what the connected laser emits.
                        [this] { return illumination(); }, options_.notify,
                        [this] { return meter_.power_at_sample_mw(options_.power_reading_max_age); },
                        options_.integration_ms, options_.accumulations, options_.processing, 64}),
      calibration_(board_),
      batch_(make_batch_service(
          board_, BatchContext{options_.profile_dir, options_.reference_standards_json, options_.batch_results_root,
                               [this](std::stop_token stop) { return release_instruments(std::move(stop)); }})),
      control_(64),
      control_thread_([this](std::stop_token st) { run_control(std::move(st)); }) {
  board_.update([&](StatusSnapshot& st) {
    st.reference_bands = options_.reference_bands;
    st.processing = options_.processing;
    st.instruments = simulators();
    board_.append_log(st, LogLevel::info, "bench started (real device workers)");
  });
  if (!options_.laser_uri.empty()) submit(cmd::Connect{options_.laser_uri});
  if (!options_.spectrometer_uri.empty()) submit(cmd::Connect{options_.spectrometer_uri});
  if (!options_.power_meter_uri.empty()) submit(cmd::Connect{options_.power_meter_uri});
}

instruments::LaserIllumination DeviceBench::illumination() const {
  const auto l = laser_.light();
  return instruments::LaserIllumination{l.emitting, l.power_mw, l.wavelength_nm};
}

DeviceBench::~DeviceBench() {
  // The laser goes off before anything else is torn down.
  laser_.shutdown();
  spectrometer_.cancel_acquisition();
  control_thread_.request_stop();
  calibration_.cancel();
}

PushResult DeviceBench::submit(UiCommand command) {
  if (is_safety_command(command)) {
    // The laser first; a Stop also ends live mode and cuts a running acquisition short.
    const bool stop = holds<cmd::Stop>(command);
    const PushResult r = laser_.submit(stop ? UiCommand(cmd::Stop{}) : command);
    if (stop) {
      spectrometer_.cancel_acquisition();
      (void)spectrometer_.submit(cmd::Stop{});
    }
    return r;
  }
  if (const auto* c = std::get_if<cmd::Connect>(&command)) {
    switch (instruments::classify_uri(c->uri)) {
      case instruments::DeviceKind::laser: return laser_.submit(std::move(command));
      case instruments::DeviceKind::power_meter: return meter_.submit(std::move(command));
      case instruments::DeviceKind::spectrometer: break;
    }
    return spectrometer_.submit(std::move(command));
  }
  if (holds<cmd::Disconnect>(command)) {
    const PushResult r = laser_.submit(command);
    spectrometer_.cancel_acquisition();
    (void)meter_.submit(command);
    (void)spectrometer_.submit(std::move(command));
    return r;
  }
  if (is_laser_command(command)) return laser_.submit(std::move(command));
  if (is_spectrometer_command(command)) return spectrometer_.submit(std::move(command));
  return control_.try_push(std::move(command));
}

std::string DeviceBench::release_instruments(std::stop_token stop) {
  (void)submit(cmd::Disconnect{});
  const auto released = [&] {
    const auto st = board_.latest();
    return st->device.laser.connection != Connection::connected &&
           st->device.laser.connection != Connection::connecting &&
           st->device.spectrometer.connection != Connection::connected &&
           st->device.spectrometer.connection != Connection::connecting &&
           st->device.power_meter.connection != Connection::connected &&
           st->device.power_meter.connection != Connection::connecting;
  };
  // The batch thread waits here, never the frame loop; a disconnect takes one acquisition.
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (!released()) {
    if (stop.stop_requested()) return "cancelled before the run started";
    if (std::chrono::steady_clock::now() > end) return "the bench's instruments did not disconnect within 30 s";
    std::this_thread::sleep_for(10ms);
  }
  board_.log(LogLevel::info, "batch: the bench's instruments are released to the plan runner (laser off)");
  return "";
}

std::shared_ptr<const SpectrumSnapshot> DeviceBench::latest_spectrum() const { return spectrometer_.latest(); }

std::shared_ptr<const StatusSnapshot> DeviceBench::latest_status() const { return board_.latest(); }

void DeviceBench::run_control(std::stop_token stop) {
  while (!stop.stop_requested()) {
    if (!control_.wait_for(stop, 200ms)) continue;
    auto c = control_.try_pop();
    if (!c) continue;
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, cmd::RefreshInstruments>) {
            auto found = discover(options_.profile_dir);
            board_.update([&](StatusSnapshot& st) {
              st.instruments = std::move(found);
              board_.append_log(st, LogLevel::info, fmt::format("discovery: {} instruments", st.instruments.size()));
            });
          } else if constexpr (std::is_same_v<T, cmd::StartCalibration>) {
            calibration_.start(v.trajectory_path, v.scenario_path);
          } else if constexpr (std::is_same_v<T, cmd::CancelCalibration>) {
            calibration_.cancel();
          } else if constexpr (std::is_same_v<T, cmd::LoadPlan>) {
            batch_->load(v.path);
          } else if constexpr (std::is_same_v<T, cmd::ValidatePlan>) {
            batch_->validate();
          } else if constexpr (std::is_same_v<T, cmd::RunPlan>) {
            batch_->run();
          } else if constexpr (std::is_same_v<T, cmd::CancelPlan>) {
            batch_->cancel();
          } else if constexpr (std::is_same_v<T, cmd::OpenResults>) {
            board_.log(LogLevel::info, results_line(v.dir));
          }
        },
        *c);
  }
}

}  // namespace ramanbench::core::bench
