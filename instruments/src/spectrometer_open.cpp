// open_spectrometer(URI): usb://VID:PID through libusb with the model table choosing the
// driver, or sim:MODEL with a simulated device behind the in-process transport.
#include "ramanbench/instruments/camera_spectrometer.hpp"
#include "ramanbench/instruments/discovery.hpp"
#include "ramanbench/instruments/ocean_spectrometer.hpp"
#include "ramanbench/instruments/sim_spectro_device.hpp"
#include "ramanbench/instruments/usb_uri.hpp"
#include "ramanbench/instruments/wasatch_spectrometer.hpp"

namespace ramanbench::instruments {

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
