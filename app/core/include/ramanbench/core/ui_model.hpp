// The seam between the operator GUI and the device side (docs/gui.md, "The UI as a function";
// docs/architecture.md, "Device workers"): the snapshots a
// device worker publishes, the per-frame UiInputs the GUI draws from, and the UiCommand
// intents the GUI returns. Nothing here touches a device, a clock or ImGui, so the core's
// device workers (core/bench) publish and take exactly these types.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ramanbench/core/command_queue.hpp"
#include "ramanbench/spectra/spectrum.hpp"

namespace ramanbench::core {

// ---- device status -------------------------------------------------------------------------

enum class Connection { disconnected, connecting, connected, failed };
enum class LaserState { off, armed, warmup, emitting, fault, unknown };  // unknown: not read yet or unreadable
enum class InterlockState { closed, open, not_readable };                // never assumed closed

struct LaserStatus {
  Connection connection = Connection::disconnected;
  std::string uri;
  std::string model;
  LaserState state = LaserState::unknown;
  InterlockState interlock = InterlockState::not_readable;
  bool operator_armed = false;  // the operator's arm request as the worker holds it
  bool enable_pending = false;  // emission requested, not yet confirmed by the laser
  std::uint32_t fault_bits = 0;
  std::string fault_text;  // names the set bits, empty without a fault
  // The rest is what the connected laser reports (its identity and readings); 0 until one is
  // connected, never a model's values assumed.
  double power_setpoint_mw = 0;
  double actual_power_mw = 0;
  double max_power_mw = 0;
  double wavelength_setpoint_nm = 0;
  double actual_wavelength_nm = 0;
  double min_wavelength_nm = 0;
  double max_wavelength_nm = 0;
  double diode_temperature_c = 0;
  double tec_temperature_c = 0;
  bool has_watchdog = false;  // false: only the host-side lease protects against a hung host
};

struct SpectrometerStatus {
  Connection connection = Connection::disconnected;
  std::string uri;
  std::string model;
  std::string serial;
  double integration_ms = 100;
  int accumulations = 1;
  bool dark_subtraction = false;
  bool has_dark = false;
  bool live = false;
  double detector_temperature_c = 0;
  double achieved_rate_hz = 0;  // spectra per second actually acquired
};

// The power meter at the sample (sim:power-meter, hid://20ce:0011): its latest reading.
struct PowerMeterStatus {
  Connection connection = Connection::disconnected;
  std::string uri;
  std::string model;  // "Mini-Circuits PWR-SEN-6GHS+"
  std::string serial;
  std::optional<double> power_at_sample_mw;  // the latest good reading; empty before the first
  std::string reading_timestamp_utc;         // when that reading arrived (ISO 8601)
  double reading_s = 0;                      // the same moment on the bench clock
  std::uint64_t readings = 0;                // good readings since connect
  std::uint64_t bad_replies = 0;             // replies the driver rejected since open
  std::string error;                         // the last read error as one line; cleared by a good reading
};

struct DeviceStatus {
  Connection connection = Connection::disconnected;  // connected while either instrument is
  std::string uri;                                   // the instruments' URIs, for the status line
  std::string error;                                 // last error as one line, empty when none
  LaserStatus laser;
  SpectrometerStatus spectrometer;
  PowerMeterStatus power_meter;
  double last_contact_s = 0;  // worker clock of the last good exchange with the devices
};

// ---- spectrum and its processing ----------------------------------------------------------

struct PeakMarker {
  double x = 0;  // in the spectrum's x unit
  double y = 0;
  std::string name;  // optional assignment ("PS 1001"); the GUI labels the position itself
};

struct BandMarker {
  double shift_cm1 = 0;
  std::string label;
};

struct ProcessingSettings {
  bool baseline = true;
  double baseline_lambda_log10 = 5;  // arPLS smoothness lambda = 10^this
  int baseline_max_iterations = 60;
  double baseline_tolerance = 1e-3;  // arPLS weight change that counts as converged
  bool peaks = true;
  double peak_threshold_sigma = 8;  // peak height over the noise of the corrected signal (SNR)
  int peak_min_separation_px = 6;
  bool operator==(const ProcessingSettings&) const = default;
};

// One published spectrum with the processing done on it; immutable once published.
struct SpectrumSnapshot {
  std::uint64_t sequence = 0;
  spectra::XUnit unit = spectra::XUnit::pixel;
  std::vector<double> x, y, dark, baseline, corrected;  // dark/baseline/corrected empty or x-sized
  std::vector<double> wavelength_coeffs;                // pixel -> nm, lowest order first
  std::optional<double> excitation_nm;
  double integration_ms = 0;
  int accumulations = 1;
  bool dark_subtracted = false;
  std::string instrument;
  std::string timestamp_utc;
  double acquired_s = 0;
  std::vector<PeakMarker> peaks;
  int baseline_iterations = 0;
  bool baseline_converged = false;
  std::vector<double> baseline_convergence;  // relative change per iteration
  std::string processing_source;             // who computed baseline and peaks
  std::optional<double> power_at_sample_mw;  // the meter's latest reading before the exposure began
};

// ---- calibration run, batch, log ----------------------------------------------------------

struct ParameterTrace {
  std::string name;
  std::string unit;
  std::vector<double> t_s, estimate, sigma;
  std::optional<double> truth;
};

struct CalibrationStatus {
  bool running = false;
  double progress = 0;  // 0..1
  std::string stage;
  std::vector<ParameterTrace> parameters;
  std::optional<double> lambda_opt_nm;
  double lambda_sigma_nm = 0;
  bool plausible = false;
  std::string verdict;
  std::string error;
};

struct BatchStatus {
  std::string plan_path;
  bool validated = false;
  bool valid = false;
  std::string validation_message;
  bool running = false;
  int done_steps = 0;
  int total_steps = 0;
  std::string current_step;
  std::string results_dir;
  std::string error;
};

// One line of the Instruments panel's list: a device found by discovery or a simulator.
struct InstrumentEntry {
  std::string kind;  // "usb-spectrometer", "serial", "configured", "simulator"
  std::string uri;   // what Connect takes
  std::string name;
  std::string detail;
};

enum class LogLevel { info, warning, error };

struct LogLine {
  double time_s = 0;
  LogLevel level = LogLevel::info;
  std::string text;
};

// Everything but the spectrum, published whenever it changes.
struct StatusSnapshot {
  DeviceStatus device;
  ProcessingSettings processing;
  CalibrationStatus calibration;
  BatchStatus batch;
  std::vector<LogLine> log;  // the most recent lines, oldest first
  std::vector<BandMarker> reference_bands;
  std::vector<InstrumentEntry> instruments;  // from the last discovery
  std::uint64_t spectra_published = 0;
};

// ---- the frame's inputs ---------------------------------------------------------------------

struct SpectrumView {
  std::uint64_t sequence = 0;  // 0: no spectrum yet
  std::span<const double> x, y, dark, baseline, corrected;
  spectra::XUnit unit = spectra::XUnit::pixel;
  std::span<const double> wavelength_coeffs;
  std::optional<double> excitation_nm;
  double integration_ms = 0;
  int accumulations = 1;
  bool dark_subtracted = false;
  std::string_view instrument;
  std::string_view timestamp_utc;
};

struct ProcessingView {
  std::span<const PeakMarker> peaks;
  int iterations = 0;
  bool converged = false;
  std::span<const double> convergence;
  std::string_view source;
  ProcessingSettings settings;
};

// One frame's snapshot. Spans and pointers point into snapshots the frame loop keeps alive
// for the whole frame; a null pointer means "nothing reported yet".
struct UiInputs {
  SpectrumView spectrum;
  ProcessingView processing;
  DeviceStatus device;
  const CalibrationStatus* calibration = nullptr;
  const BatchStatus* batch = nullptr;
  std::span<const LogLine> log;
  std::span<const BandMarker> reference_bands;
  std::span<const InstrumentEntry> instruments;
  double now_s = 0;            // the frame loop's clock; the UI reads no clock itself
  double display_rate_hz = 0;  // frames per second the frame loop achieved
};

// Fills UiInputs from the latest snapshots (either may be null).
inline UiInputs make_ui_inputs(const SpectrumSnapshot* s, const StatusSnapshot* st, double now_s) {
  UiInputs in;
  in.now_s = now_s;
  if (s != nullptr) {
    in.spectrum = {s->sequence,
                   s->x,
                   s->y,
                   s->dark,
                   s->baseline,
                   s->corrected,
                   s->unit,
                   s->wavelength_coeffs,
                   s->excitation_nm,
                   s->integration_ms,
                   s->accumulations,
                   s->dark_subtracted,
                   s->instrument,
                   s->timestamp_utc};
    in.processing.peaks = s->peaks;
    in.processing.iterations = s->baseline_iterations;
    in.processing.converged = s->baseline_converged;
    in.processing.convergence = s->baseline_convergence;
    in.processing.source = s->processing_source;
  }
  if (st != nullptr) {
    in.device = st->device;
    in.processing.settings = st->processing;
    in.calibration = &st->calibration;
    in.batch = &st->batch;
    in.log = st->log;
    in.reference_bands = st->reference_bands;
    in.instruments = st->instruments;
  }
  return in;
}

// ---- commands (intents) ---------------------------------------------------------------------

namespace cmd {
struct Connect {
  std::string uri;
  bool operator==(const Connect&) const = default;
};
struct Disconnect {
  bool operator==(const Disconnect&) const = default;
};
struct Arm {
  bool operator==(const Arm&) const = default;
};
struct Disarm {
  bool operator==(const Disarm&) const = default;
};
struct SetPower {
  double power_mw = 0;
  bool operator==(const SetPower&) const = default;
};
struct SetWavelength {
  double wavelength_nm = 0;
  bool operator==(const SetWavelength&) const = default;
};
struct SetEmission {
  bool on = false;
  bool operator==(const SetEmission&) const = default;
};
struct Stop {
  bool operator==(const Stop&) const = default;
};
struct SetIntegration {
  double integration_ms = 0;
  bool operator==(const SetIntegration&) const = default;
};
struct SetAccumulations {
  int count = 1;
  bool operator==(const SetAccumulations&) const = default;
};
struct SetDarkSubtraction {
  bool on = false;
  bool operator==(const SetDarkSubtraction&) const = default;
};
struct TakeDark {
  bool operator==(const TakeDark&) const = default;
};
struct AcquireSingle {
  bool operator==(const AcquireSingle&) const = default;
};
struct SetLive {
  bool on = false;
  bool operator==(const SetLive&) const = default;
};
struct Save {
  std::string path;
  bool operator==(const Save&) const = default;
};  // format from the extension
struct SetProcessing {
  ProcessingSettings settings;
  bool operator==(const SetProcessing&) const = default;
};
struct StartCalibration {
  std::string trajectory_path, scenario_path;
  bool operator==(const StartCalibration&) const = default;
};
struct CancelCalibration {
  bool operator==(const CancelCalibration&) const = default;
};
struct ApplyLambdaOpt {
  double wavelength_nm = 0;
  bool operator==(const ApplyLambdaOpt&) const = default;
};
struct LoadPlan {
  std::string path;
  bool operator==(const LoadPlan&) const = default;
};
struct ValidatePlan {
  bool operator==(const ValidatePlan&) const = default;
};
struct RunPlan {
  bool operator==(const RunPlan&) const = default;
};
struct CancelPlan {
  bool operator==(const CancelPlan&) const = default;
};
struct OpenResults {
  std::string dir;
  bool operator==(const OpenResults&) const = default;
};
struct RefreshInstruments {
  bool operator==(const RefreshInstruments&) const = default;
};
}  // namespace cmd

using UiCommand =
    std::variant<cmd::Connect, cmd::Disconnect, cmd::Arm, cmd::Disarm, cmd::SetPower, cmd::SetWavelength,
                 cmd::SetEmission, cmd::Stop, cmd::SetIntegration, cmd::SetAccumulations, cmd::SetDarkSubtraction,
                 cmd::TakeDark, cmd::AcquireSingle, cmd::SetLive, cmd::Save, cmd::SetProcessing, cmd::StartCalibration,
                 cmd::CancelCalibration, cmd::ApplyLambdaOpt, cmd::LoadPlan, cmd::ValidatePlan, cmd::RunPlan,
                 cmd::CancelPlan, cmd::OpenResults, cmd::RefreshInstruments>;

template <class C>
bool holds(const UiCommand& c) {
  return std::holds_alternative<C>(c);
}

// Stop, emission off and disarm are the safety commands: never dropped, and they cancel a
// pending emission-on or arm so an older intent cannot re-enable the laser after them.
inline bool is_safety_command(const UiCommand& c) {
  if (holds<cmd::Stop>(c) || holds<cmd::Disarm>(c)) return true;
  if (const auto* e = std::get_if<cmd::SetEmission>(&c)) return !e->on;
  return false;
}

template <>
struct CommandTraits<UiCommand> {
  static QueueClass queue_class(const UiCommand& c) {
    if (is_safety_command(c)) return QueueClass::safety;
    if (holds<cmd::SetPower>(c) || holds<cmd::SetWavelength>(c) || holds<cmd::SetIntegration>(c) ||
        holds<cmd::SetAccumulations>(c) || holds<cmd::SetDarkSubtraction>(c) || holds<cmd::SetLive>(c) ||
        holds<cmd::SetProcessing>(c))
      return QueueClass::setting;
    return QueueClass::action;
  }
  static std::size_t coalesce_key(const UiCommand& c) { return c.index(); }
  static bool cancels(const UiCommand& safety, const UiCommand& pending) {
    const bool emission_on = holds<cmd::SetEmission>(pending) && std::get<cmd::SetEmission>(pending).on;
    if (holds<cmd::SetEmission>(safety)) return emission_on;
    return emission_on || holds<cmd::Arm>(pending) || holds<cmd::ApplyLambdaOpt>(pending);  // Stop, Disarm
  }
};

using UiCommandQueue = CommandQueue<UiCommand>;

// "SetPower" etc., for logs and test messages.
inline std::string_view command_name(const UiCommand& c) {
  static constexpr std::string_view names[] = {"Connect",
                                               "Disconnect",
                                               "Arm",
                                               "Disarm",
                                               "SetPower",
                                               "SetWavelength",
                                               "SetEmission",
                                               "Stop",
                                               "SetIntegration",
                                               "SetAccumulations",
                                               "SetDarkSubtraction",
                                               "TakeDark",
                                               "AcquireSingle",
                                               "SetLive",
                                               "Save",
                                               "SetProcessing",
                                               "StartCalibration",
                                               "CancelCalibration",
                                               "ApplyLambdaOpt",
                                               "LoadPlan",
                                               "ValidatePlan",
                                               "RunPlan",
                                               "CancelPlan",
                                               "OpenResults",
                                               "RefreshInstruments"};
  static_assert(std::size(names) == std::variant_size_v<UiCommand>);
  return names[c.index()];
}

// What a device side offers the frame loop: commands in (try-push, never waits), snapshots
// out, and the lease the frame loop renews every frame (DeviceBench: the laser goes off when
// the frame loop stops renewing it).
class BenchPort {
 public:
  virtual ~BenchPort() = default;
  virtual PushResult submit(UiCommand command) = 0;
  [[nodiscard]] virtual std::shared_ptr<const SpectrumSnapshot> latest_spectrum() const = 0;
  [[nodiscard]] virtual std::shared_ptr<const StatusSnapshot> latest_status() const = 0;
  virtual void renew_lease() = 0;  // cheap (an atomic store); call once per frame
};

}  // namespace ramanbench::core
