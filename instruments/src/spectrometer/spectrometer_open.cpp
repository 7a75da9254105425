// open_spectrometer(URI): usb://VID:PID through libusb with the model table choosing the
// driver, or sim:MODEL with a simulated device behind the in-process transport.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>

#include "ramanbench/instruments/camera_spectrometer.hpp"
#include "ramanbench/instruments/discovery.hpp"
#include "spectrometer/ocean_spectrometer.hpp"
#include "ramanbench/instruments/sim_spectro_device.hpp"
#include "ramanbench/instruments/usb_trace.hpp"
#include "ramanbench/instruments/usb_uri.hpp"
#include "spectrometer/wasatch_spectrometer.hpp"
#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::instruments {
namespace {

// sim:MODEL?unplug_after=N: the simulated device is pulled out after N acquisitions, so
// the driver sees the same "no device" errors as a real unplug and a reconnect fails.
class UnplugAfter final : public Spectrometer {
 public:
  UnplugAfter(std::unique_ptr<Spectrometer> inner, std::shared_ptr<SimUsbDevice> device, long long after)
      : inner_(std::move(inner)), device_(std::move(device)), left_(after) {}
  const SpectrometerIdentity& identity() const override { return inner_->identity(); }
  std::size_t pixel_count() const override { return inner_->pixel_count(); }
  const std::vector<double>& wavelength_coeffs() const override { return inner_->wavelength_coeffs(); }
  IntegrationLimits integration_limits() const override { return inner_->integration_limits(); }
  Microseconds integration() const override { return inner_->integration(); }
  Result<void> set_integration(Microseconds t) override { return inner_->set_integration(t); }
  Result<void> set_averaging(int scans) override { return inner_->set_averaging(scans); }
  int averaging() const override { return inner_->averaging(); }
  Result<SpectrumFrame> acquire(const AcquireOptions& options, std::stop_token stop) override {
    if (left_-- <= 0) device_->set_unplugged(true);
    return inner_->acquire(options, std::move(stop));
  }
  std::optional<double> excitation_nm() const override { return inner_->excitation_nm(); }
  std::optional<double> saturation_counts() const override { return inner_->saturation_counts(); }
  Result<double> detector_temperature_c() override { return inner_->detector_temperature_c(); }
  Result<void> set_cooler(bool on, std::optional<double> setpoint_c) override {
    return inner_->set_cooler(on, setpoint_c);
  }
  std::optional<std::pair<double, double>> cooler_range_c() const override { return inner_->cooler_range_c(); }
  BuiltinLaser* builtin_laser() override { return inner_->builtin_laser(); }
  Result<std::vector<std::uint8_t>> eeprom_dump() override { return inner_->eeprom_dump(); }
  Result<void> reconnect() override { return inner_->reconnect(); }
  std::uint64_t bad_frames() const override { return inner_->bad_frames(); }

 private:
  std::unique_ptr<Spectrometer> inner_;
  std::shared_ptr<SimUsbDevice> device_;
  long long left_;
};

// The unit a sim: URI describes: ?eeprom=FILE (a dump of the user's own unit), ?serial=,
// ?speed=full (Ocean on a USB 1.1 link), ?board=fx2|arm (Wasatch). Units without a serial get
// one from the model and the number of simulated units of that model opened so far.
Result<SimUnitOptions> sim_unit_options(const SpectrometerUri& uri, std::string_view text) {
  static std::mutex mutex;
  static std::map<std::string, int> opened;
  SimUnitOptions o;
  {
    std::lock_guard lock(mutex);
    o.index = opened[uri.sim_model]++;
  }
  o.serial = uri.param("serial").value_or("");
  if (auto file = uri.param("eeprom")) {
    auto bytes = read_file(*file);
    if (!bytes) return fail(Errc::not_found, "uri '" + std::string(text) + "': eeprom: " + bytes.error().message);
    o.eeprom_dump.assign(bytes->begin(), bytes->end());
    o.eeprom_source = *file;
  }
  if (auto speed = uri.param("speed")) {
    if (*speed != "full" && *speed != "high")
      return fail(Errc::invalid_argument, "uri '" + std::string(text) + "': speed '" + *speed + "' (full, high)");
    if (uri.sim_model == "wasatch-785")
      return fail(Errc::unsupported, "uri '" + std::string(text) + "': speed applies to the Ocean simulators only");
    o.full_speed = *speed == "full";
  }
  if (auto board = uri.param("board")) {
    if (uri.sim_model != "wasatch-785")
      return fail(Errc::unsupported, "uri '" + std::string(text) + "': board applies to the Wasatch simulator only");
    if (*board == "fx2")
      o.wasatch_product_id = sim_wasatch::k_pid_fx2_silicon;
    else if (*board == "arm")
      o.wasatch_product_id = sim_wasatch::k_pid_arm;
    else
      return fail(Errc::invalid_argument, "uri '" + std::string(text) + "': board '" + *board + "' (fx2, arm)");
  }
  return o;
}

}  // namespace

Result<std::unique_ptr<Spectrometer>> open_spectrometer(std::string_view text, const SpectrometerOpenOptions& options) {
  if (is_camera_uri(text)) {  // camera://, camera-file://, sim:camera (camera_open.cpp)
    auto cam = open_camera_spectrometer(text, options);
    if (!cam) return tl::unexpected(cam.error());
    return std::unique_ptr<Spectrometer>(std::move(*cam));
  }
  auto uri = parse_spectrometer_uri(text);
  if (!uri) return tl::unexpected(uri.error());
  if (uri->kind == SpectrometerUri::Kind::usb) {
    const auto* known = find_known_usb_spectrometer(uri->vendor_id, uri->product_id);
    if (!known) return fail(Errc::unsupported, "uri '" + std::string(text) + "': not a known USB spectrometer");
    auto opener = libusb_opener({uri->vendor_id, uri->product_id, uri->param("serial")});
    if (options.usb_trace) opener = tracing_opener(std::move(opener), options.usb_trace);
    if (known->driver == KnownUsbDriver::ocean) return open_ocean_spectrometer(opener);
    return open_wasatch_spectrometer(opener);
  }
  SimScene scene;
  const auto sample_name = uri->param("sample").value_or("polystyrene");
  auto sample = find_sample(sample_name);
  if (!sample)
    return fail(Errc::not_found, "uri '" + std::string(text) + "': unknown sample '" + sample_name +
                                     "' (polystyrene, cyclohexane, silicon, rb-film, none)");
  scene.sample = *sample;
  if (options.laser) {
    scene.laser = options.laser;
  } else if (auto l = uri->param("laser")) {
    auto spec = parse_laser_spec(*l);
    if (!spec) return tl::unexpected(spec.error());
    const LaserIllumination ill{spec->emitting, spec->power_mw, spec->wavelength_nm};
    scene.laser = [ill] { return ill; };
  }
  if (auto det = uri->param("detector")) {
    if (*det == "ingaas")
      scene.detector = ingaas_detector();
    else if (*det != "silicon")
      return fail(Errc::invalid_argument, "uri '" + std::string(text) + "': detector '" + *det + "' (silicon, ingaas)");
  }
  if (auto r = uri->param("range_nm")) {
    double lo = 0, hi = 0;
    char tail = 0;
    if (std::sscanf(r->c_str(), "%lf:%lf%c", &lo, &hi, &tail) != 2 || !(lo >= 150) || !(hi > lo) || hi > 3000)
      return fail(Errc::invalid_argument,
                  "uri '" + std::string(text) + "': range_nm must be LO:HI in nm, 150 <= LO < HI <= 3000");
    if (uri->sim_model == "wasatch-785")
      return fail(Errc::unsupported, "uri '" + std::string(text) + "': range_nm applies to the Ocean simulators only");
    scene.range_nm = std::make_pair(lo, hi);
  }
  auto unit = sim_unit_options(*uri, text);
  if (!unit) return tl::unexpected(unit.error());
  std::shared_ptr<SimSpectroClock> clock;
  if (options.virtual_time) clock = std::make_shared<ManualSimClock>();
  auto dev = make_sim_spectrometer_device(uri->sim_model, std::move(scene), clock, *unit);
  if (!dev) return tl::unexpected(dev.error());
  Result<std::unique_ptr<Spectrometer>> opened;
  UsbOpener sim = sim_opener(*dev);
  if (options.usb_trace) sim = tracing_opener(std::move(sim), options.usb_trace);
  if (uri->sim_model == "wasatch-785") {
    opened = open_wasatch_spectrometer(sim);
  } else {
    OceanOpenOptions o;
    o.init_wait = std::chrono::milliseconds(0);
    o.drain_timeout = std::chrono::milliseconds(0);
    opened = open_ocean_spectrometer(sim, o);
  }
  if (!opened) return opened;
  if (auto u = uri->param("unplug_after")) {
    char* end = nullptr;
    const long long n = std::strtoll(u->c_str(), &end, 10);
    if (u->empty() || *end != '\0' || n < 0)
      return fail(Errc::invalid_argument,
                  "uri '" + std::string(text) + "': unplug_after must be a count of acquisitions >= 0");
    return std::unique_ptr<Spectrometer>(std::make_unique<UnplugAfter>(std::move(*opened), *dev, n));
  }
  return opened;
}

}  // namespace ramanbench::instruments
