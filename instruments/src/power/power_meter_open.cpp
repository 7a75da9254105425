// open_power_meter(URI): hid://20ce:0011[?serial=S&profile=optical|rf] through hidapi, or
// sim:power-meter?... with the simulated sensor behind the in-process transport, driven by
// the same PWR-SEN driver so the simulated path runs the real protocol code.
#include <charconv>
#include <cmath>

#include "ramanbench/instruments/device_uri.hpp"
#include "power/power_meter_codec.hpp"
#include "ramanbench/instruments/power_meter_hid.hpp"
#include "ramanbench/instruments/power_meter_sim.hpp"
#include "ramanbench/instruments/usb_trace.hpp"
#include "ramanbench/instruments/usb_uri.hpp"  // parse_laser_spec

namespace ramanbench::instruments {
namespace {

Result<double> double_param(const DeviceUri& u, std::string_view key, double fallback, double min, double max) {
  auto v = u.param(key);
  if (!v) return fallback;
  double x = 0;
  auto [p, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc{} || p != v->data() + v->size() || !std::isfinite(x) || x < min || x > max)
    return fail(Errc::invalid_argument, "uri '" + u.text + "': " + std::string(key) + " '" + *v +
                                            "' is not a number in [" + std::to_string(min) + ", " +
                                            std::to_string(max) + "]");
  return x;
}

Result<std::uint16_t> hex16(const std::string& text, std::string_view what, const DeviceUri& u) {
  unsigned v = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 16);
  if (text.empty() || text.size() > 4 || ec != std::errc{} || p != text.data() + text.size())
    return fail(Errc::invalid_argument,
                "uri '" + u.text + "': " + std::string(what) + " '" + text + "' is not 4 hex digits");
  return static_cast<std::uint16_t>(v);
}

Result<PowerMeterProfile> profile_param(const DeviceUri& u) {
  const auto p = u.param("profile").value_or("optical");
  if (p == "optical") return PowerMeterProfile::optical;
  if (p == "rf") return PowerMeterProfile::rf;
  return fail(Errc::invalid_argument, "uri '" + u.text + "': profile '" + p + "' is not optical or rf");
}

}  // namespace

Result<std::unique_ptr<PowerMeter>> open_power_meter(std::string_view text, const PowerMeterOpenOptions& options) {
  auto u = parse_device_uri(text);
  if (!u) return tl::unexpected(u.error());
  PwrSenOptions o;
  o.uri = std::string(text);
  o.clock = options.clock;
  if (u->scheme == "hid") {
    if (auto r = u->allow_only_params({"serial", "profile"}); !r) return tl::unexpected(r.error());
    const auto colon = u->authority.find(':');
    if (colon == std::string::npos)
      return fail(Errc::invalid_argument, "uri '" + u->text + "': expected hid://VID:PID (hid://20ce:0011)");
    auto vid = hex16(u->authority.substr(0, colon), "vendor id", *u);
    if (!vid) return tl::unexpected(vid.error());
    auto pid = hex16(u->authority.substr(colon + 1), "product id", *u);
    if (!pid) return tl::unexpected(pid.error());
    if (*vid != pwrsen::k_vendor_id || *pid != pwrsen::k_product_id)
      return fail(Errc::unsupported,
                  "uri '" + u->text + "': not a known HID power meter (hid://20ce:0011, Mini-Circuits PWR-SEN)");
    auto profile = profile_param(*u);
    if (!profile) return tl::unexpected(profile.error());
    o.profile = *profile;
    HidOpener opener = hidapi_opener({*vid, *pid, u->param("serial")});
    if (options.usb_trace) opener = tracing_hid_opener(std::move(opener), options.usb_trace);
    return open_pwrsen_power_meter(std::move(opener), std::move(o));
  }
  if (u->scheme == "sim" && u->path == "power-meter") {
    if (auto r = u->allow_only_params(
            {"coupling", "offset_mw", "noise_mw", "laser", "seed", "serial", "profile", "padding"});
        !r)
      return tl::unexpected(r.error());
    SimPowerMeterOptions sim;
    auto coupling = double_param(*u, "coupling", 1.0, 0.0, 1.0);
    if (!coupling) return tl::unexpected(coupling.error());
    auto offset = double_param(*u, "offset_mw", 0.0, -1000.0, 1000.0);
    if (!offset) return tl::unexpected(offset.error());
    auto noise = double_param(*u, "noise_mw", 0.0, 0.0, 1000.0);
    if (!noise) return tl::unexpected(noise.error());
    auto seed = u->int_param("seed", 20261214, 0, 1LL << 62);
    if (!seed) return tl::unexpected(seed.error());
    auto profile = profile_param(*u);
    if (!profile) return tl::unexpected(profile.error());
    sim.coupling = *coupling;
    sim.offset_mw = *offset;
    sim.noise_mw = *noise;
    sim.seed = static_cast<std::uint64_t>(*seed);
    if (auto pad = u->param("padding")) {
      if (*pad == "zero")
        sim.pad_byte = 0x00;
      else if (*pad == "ff")
        sim.pad_byte = 0xFF;
      else if (*pad == "space")
        sim.pad_byte = ' ';
      else
        return fail(Errc::invalid_argument, "uri '" + u->text + "': padding '" + *pad + "' (zero, ff, space)");
    }
    o.profile = *profile;
    LaserIlluminationFn laser = options.laser;
    if (!laser) {
      LaserIllumination ill{true, 100, 785};  // the simulated bench's default laser
      if (auto l = u->param("laser")) {
        auto spec = parse_laser_spec(*l);
        if (!spec) return fail(Errc::invalid_argument, "uri '" + u->text + "': " + spec.error().message);
        ill = {spec->emitting, spec->power_mw, spec->wavelength_nm};
      }
      laser = [ill] { return ill; };
    }
    std::shared_ptr<Clock> clock = options.clock;
    if (!clock) clock = std::shared_ptr<Clock>(&SteadyClock::instance(), [](Clock*) {});
    auto sensor = std::make_shared<SimPowerSensor>(sim, std::move(laser), sim_clock_over(clock),
                                                   u->param("serial").value_or("11911290029"));
    o.clock = clock;
    HidOpener opener = sim_hid_opener(sensor);
    if (options.usb_trace) opener = tracing_hid_opener(std::move(opener), options.usb_trace);
    return open_pwrsen_power_meter(std::move(opener), std::move(o));
  }
  return fail(Errc::invalid_argument, "uri '" + std::string(text) +
                                          "': expected hid://20ce:0011[?serial=S&profile=optical|rf] or "
                                          "sim:power-meter[?coupling=F&offset_mw=X&noise_mw=S&laser=NM:MW|off]");
}

std::function<Result<double>()> power_at_sample_reader(std::shared_ptr<PowerMeter> meter) {
  return [meter]() -> Result<double> {
    auto r = meter->read_power();
    if (!r) return tl::unexpected(r.error());
    return r->power_mw;
  };
}

}  // namespace ramanbench::instruments
