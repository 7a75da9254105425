// Parser for the spectrometer URIs (usb://VID:PID?serial=..., sim:MODEL?sample=...&laser=...).
#include <algorithm>
#include <array>
#include "ramanbench/instruments/usb_uri.hpp"

#include <charconv>

namespace ramanbench::instruments {
namespace {

Result<std::uint16_t> parse_hex16(std::string_view text, std::string_view what, std::string_view uri) {
  unsigned value = 0;
  const auto* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value, 16);
  if (text.empty() || text.size() > 4 || ec != std::errc{} || ptr != end)
    return fail(Errc::invalid_argument, "uri '" + std::string(uri) + "': " + std::string(what) + " '" +
                                            std::string(text) + "' is not 4 hex digits");
  return static_cast<std::uint16_t>(value);
}

Result<std::map<std::string, std::string>> parse_query(std::string_view q, std::string_view uri) {
  std::map<std::string, std::string> out;
  while (!q.empty()) {
    const auto amp = q.find('&');
    const auto item = q.substr(0, amp);
    q = amp == std::string_view::npos ? std::string_view{} : q.substr(amp + 1);
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0)
      return fail(Errc::invalid_argument,
                  "uri '" + std::string(uri) + "': query item '" + std::string(item) + "' is not KEY=VALUE");
    out[std::string(item.substr(0, eq))] = std::string(item.substr(eq + 1));
  }
  return out;
}

}  // namespace

std::optional<std::string> SpectrometerUri::param(const std::string& key) const {
  auto it = query.find(key);
  if (it == query.end()) return std::nullopt;
  return it->second;
}

Result<SpectrometerUri> parse_spectrometer_uri(std::string_view uri) {
  SpectrometerUri out;
  std::string_view rest;
  if (uri.starts_with("usb://")) {
    out.kind = SpectrometerUri::Kind::usb;
    rest = uri.substr(6);
  } else if (uri.starts_with("sim:")) {
    out.kind = SpectrometerUri::Kind::sim;
    rest = uri.substr(4);
  } else {
    return fail(Errc::invalid_argument, "uri '" + std::string(uri) + "': expected usb://VID:PID or sim:MODEL");
  }
  const auto qpos = rest.find('?');
  const auto path = rest.substr(0, qpos);
  if (qpos != std::string_view::npos) {
    auto q = parse_query(rest.substr(qpos + 1), uri);
    if (!q) return tl::unexpected(q.error());
    out.query = std::move(*q);
  }
  if (out.kind == SpectrometerUri::Kind::usb) {
    const auto colon = path.find(':');
    if (colon == std::string_view::npos)
      return fail(Errc::invalid_argument, "uri '" + std::string(uri) + "': expected usb://VID:PID");
    auto vid = parse_hex16(path.substr(0, colon), "vendor id", uri);
    if (!vid) return tl::unexpected(vid.error());
    auto pid = parse_hex16(path.substr(colon + 1), "product id", uri);
    if (!pid) return tl::unexpected(pid.error());
    out.vendor_id = *vid;
    out.product_id = *pid;
    for (const auto& [k, v] : out.query)
      if (k != "serial") return fail(Errc::invalid_argument, "uri '" + std::string(uri) + "': unknown key '" + k + "'");
  } else {
    if (path.empty()) return fail(Errc::invalid_argument, "uri '" + std::string(uri) + "': missing model after sim:");
    out.sim_model = std::string(path);
    static constexpr std::array<std::string_view, 10> k_keys{"sample",   "laser",  "seed",   "unplug_after", "range_nm",
                                                             "detector", "eeprom", "serial", "speed",        "board"};
    for (const auto& [k, v] : out.query)
      if (std::find(k_keys.begin(), k_keys.end(), k) == k_keys.end())
        return fail(Errc::invalid_argument,
                    "uri '" + std::string(uri) + "': unknown key '" + k +
                        "' (sample, laser, seed, unplug_after, range_nm, detector, eeprom, serial, "
                        "speed, board)");
  }
  return out;
}

Result<LaserSpec> parse_laser_spec(std::string_view text) {
  LaserSpec s;
  if (text == "off") return s;
  const auto colon = text.find(':');
  double nm = 0;
  double mw = 0;
  bool ok = colon != std::string_view::npos;
  if (ok) {
    const auto a = text.substr(0, colon);
    const auto b = text.substr(colon + 1);
    auto r1 = std::from_chars(a.data(), a.data() + a.size(), nm);
    auto r2 = std::from_chars(b.data(), b.data() + b.size(), mw);
    ok = r1.ec == std::errc{} && r1.ptr == a.data() + a.size() && r2.ec == std::errc{} &&
         r2.ptr == b.data() + b.size() && nm > 200 && nm < 2000 && mw >= 0 && mw < 10000;
  }
  if (!ok)
    return fail(Errc::invalid_argument, "laser '" + std::string(text) + "': expected NM:MW (e.g. 785:100) or off");
  s.emitting = mw > 0;
  s.wavelength_nm = nm;
  s.power_mw = mw;
  return s;
}

}  // namespace ramanbench::instruments
