// open_spectrometer(URI): usb://VID:PID through libusb with the model table choosing the
// driver, or sim:MODEL with a simulated device behind the in-process transport.
#include <charconv>

#include "ramanbench/instruments/discovery.hpp"
#include "ramanbench/instruments/ocean_spectrometer.hpp"
#include "ramanbench/instruments/sim_spectro_device.hpp"
#include "ramanbench/instruments/usb_uri.hpp"
#include "ramanbench/instruments/wasatch_spectrometer.hpp"

namespace ramanbench::instruments {
namespace {

// "LO:HI" in nm, 150 <= LO < HI <= 2500.
Result<std::pair<double, double>> parse_range_nm(std::string_view text) {
  const auto colon = text.find(':');
  double lo = 0, hi = 0;
  bool ok = colon != std::string_view::npos;
  if (ok) {
    const auto a = text.substr(0, colon), b = text.substr(colon + 1);
    const auto r1 = std::from_chars(a.data(), a.data() + a.size(), lo);
    const auto r2 = std::from_chars(b.data(), b.data() + b.size(), hi);
    ok = r1.ec == std::errc{} && r1.ptr == a.data() + a.size() && r2.ec == std::errc{} && r2.ptr == b.data() + b.size() &&
         lo >= 150 && hi <= 2500 && lo < hi;
  }
  if (!ok) return fail(Errc::invalid_argument, "range_nm '" + std::string(text) + "': expected LO:HI in nm, 150 <= LO < HI <= 2500");
  return std::pair{lo, hi};
}

}  // namespace

Result<std::unique_ptr<Spectrometer>> open_spectrometer(std::string_view text, const SpectrometerOpenOptions& options) {
  auto uri = parse_spectrometer_uri(text);
  if (!uri) return tl::unexpected(uri.error());
  if (uri->kind == SpectrometerUri::Kind::usb) {
    const auto* known = find_known_usb_spectrometer(uri->vendor_id, uri->product_id);
    if (!known) return fail(Errc::unsupported, "uri '" + std::string(text) + "': not a known USB spectrometer");
    auto opener = libusb_opener({uri->vendor_id, uri->product_id, uri->param("serial")});
    if (known->driver == KnownUsbDriver::ocean) return open_ocean_spectrometer(opener);
    return open_wasatch_spectrometer(opener);
  }
  SimScene scene;
  const auto sample_name = uri->param("sample").value_or("polystyrene");
  auto sample = find_sample(sample_name);
  if (!sample) return fail(Errc::not_found, "uri '" + std::string(text) + "': unknown sample '" + sample_name +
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
    if (*det == "ingaas") scene.detector = ingaas_detector();
    else if (*det != "silicon")
      return fail(Errc::invalid_argument, "uri '" + std::string(text) + "': detector '" + *det + "' (silicon, ingaas)");
  }
  if (auto range = uri->param("range_nm")) {
    if (uri->sim_model == "wasatch-785")
      return fail(Errc::invalid_argument, "uri '" + std::string(text) + "': range_nm is for the Ocean simulators");
    auto r = parse_range_nm(*range);
    if (!r) return fail(Errc::invalid_argument, "uri '" + std::string(text) + "': " + r.error().message);
    scene.range_nm = *r;
  }
  std::shared_ptr<SimSpectroClock> clock;
  if (options.virtual_time) clock = std::make_shared<ManualSimClock>();
  auto dev = make_sim_spectrometer_device(uri->sim_model, std::move(scene), clock);
  if (!dev) return tl::unexpected(dev.error());
  if (uri->sim_model == "wasatch-785") return open_wasatch_spectrometer(sim_opener(*dev));
  OceanOpenOptions o;
  o.init_wait = std::chrono::milliseconds(0);
  o.drain_timeout = std::chrono::milliseconds(0);
  return open_ocean_spectrometer(sim_opener(*dev), o);
}

}  // namespace ramanbench::instruments
