// URI -> ModbusLaser over the right client and profile.
#include "ramanbench/instruments/laser_factory.hpp"

#include <fmt/core.h>

#include "ramanbench/instruments/laser_fake_link.hpp"

namespace ramanbench::instruments {

Result<std::unique_ptr<ModbusLaser>> open_laser(std::string_view text, const LaserOpenOptions& options) {
  auto uri = parse_device_uri(text);
  if (!uri) return tl::unexpected(uri.error());
  Clock& clock = options.clock ? *options.clock : static_cast<Clock&>(SteadyClock::instance());
  const bool sim = uri->scheme == "sim";
  const bool tcp = uri->scheme == "modbus-tcp";
  const bool rtu = uri->scheme == "modbus-rtu";
  if (!sim && !tcp && !rtu)
    return fail(Errc::invalid_argument,
                fmt::format("device URI '{}': not a laser (sim:laser, modbus-tcp://..., modbus-rtu://...)", text));
  if (sim && uri->path != "laser")
    return fail(Errc::not_found, fmt::format("device URI '{}': no simulated laser '{}' (sim:laser)", text, uri->path));
  if (auto ok = uri->allow_only_params({"unit", "profile", "watchdog_ms", "warmup_ms", "baud", "parity", "timeout_ms"});
      !ok)
    return tl::unexpected(ok.error());
  auto profile = find_profile(uri->param("profile").value_or("ramanbench-laser"), options.profile_dir);
  if (!profile) return tl::unexpected(profile.error());
  if ((tcp && profile->transport == "rtu") || (rtu && profile->transport == "tcp"))
    return fail(Errc::invalid_argument,
                fmt::format("device URI '{}': profile '{}' is for {}", text, profile->id, profile->transport));
  auto unit = uri->int_param("unit", profile->unit_id, 0, 247);
  auto watchdog = uri->int_param("watchdog_ms", 0, 200, 10000);
  auto warmup = uri->int_param("warmup_ms", -1, 0, 60000);
  auto baud = uri->int_param("baud", 115200, 1200, 4000000);
  auto timeout = uri->int_param("timeout_ms", 0, 10, 10000);
  for (const auto* r : {&unit, &watchdog, &warmup, &baud, &timeout})
    if (!*r) return tl::unexpected(r->error());
  if (uri->param("watchdog_ms") && *watchdog == 0)
    return fail(Errc::invalid_argument, "watchdog_ms: 0 is never written");

  ModbusLaserOptions mo;
  mo.name = std::string(text);
  mo.observe_only = options.observe_only;
  if (uri->param("watchdog_ms")) mo.watchdog_timeout = std::chrono::milliseconds(*watchdog);
  if (uri->param("warmup_ms")) mo.warmup = std::chrono::milliseconds(*warmup);
  std::unique_ptr<ModbusClient> client;
  if (sim) {
    auto link = std::make_shared<FakeLaserLink>(clock, LaserSimConfig{});
    client = make_fake_modbus_client(std::move(link));
  } else if (tcp) {
    ModbusTcpOptions o;
    o.host = uri->host.empty() ? "127.0.0.1" : uri->host;
    o.port = uri->port.value_or(502);
    o.unit_id = static_cast<int>(*unit);
    if (*timeout > 0) o.response_timeout = std::chrono::milliseconds(*timeout);
    client = make_modbus_tcp_client(o);
  } else {
    ModbusRtuOptions o;
    o.path = uri->path;
    o.baud = static_cast<int>(*baud);
    const std::string parity = uri->param("parity").value_or("N");
    if (parity != "N" && parity != "E" && parity != "O")
      return fail(Errc::invalid_argument, fmt::format("device URI '{}': parity must be N, E or O", text));
    o.parity = parity[0];
    o.unit_id = static_cast<int>(*unit);
    if (*timeout > 0) o.response_timeout = std::chrono::milliseconds(*timeout);
    if (o.path.empty())
      return fail(Errc::invalid_argument, fmt::format("device URI '{}': no serial device path", text));
    mo.rtu_flush_wait = std::max(std::chrono::milliseconds(20), rtu_max_frame_time(o.baud));
    client = make_modbus_rtu_client(o);
  }
  return std::make_unique<ModbusLaser>(std::move(client), std::move(*profile), clock, std::move(mo));
}

}  // namespace ramanbench::instruments
