// The Modbus laser driver's commands: connect, identity, set-points, emission with
// read-back verification, status decoding through the profile.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "ramanbench/instruments/modbus_laser.hpp"

namespace ramanbench::instruments {
namespace {

bool is_status_signal(const SignalMap& s) {
  if (s.kind != RegisterKind::input && s.kind != RegisterKind::discrete_input) return false;
  static const char* const identity[] = {"fw_version", "map_version", "max_power", "tune_min", "tune_max"};
  return std::none_of(std::begin(identity), std::end(identity), [&](const char* n) { return s.name == n; });
}

}  // namespace

ModbusLaser::ModbusLaser(std::unique_ptr<ModbusClient> client, DeviceProfile profile, Clock& clock,
                         ModbusLaserOptions options)
    : client_(std::move(client)), profile_(std::move(profile)), clock_(clock), options_(std::move(options)) {
  if (options_.reconnect_backoff.empty()) options_.reconnect_backoff.emplace_back(500);
}

ModbusLaser::~ModbusLaser() { disconnect(); }

Result<void> ModbusLaser::connect() {
  // The link counts as lost only after three consecutive timeouts (docs/protocols.md, "Modbus failure policy"), so a
  // first exchange that times out (a server still starting, a loaded host) closes the link,
  // reopens it and tries again rather than failing the connect.
  Result<void> last;
  for (int attempt = 0; attempt < 3; ++attempt) {
    last = connect_once();
    if (last || last.error().code != Errc::timeout) return last;
  }
  return last;
}

Result<void> ModbusLaser::connect_once() {
  if (connected_) return {};
  if (auto c = client_->connect(); !c)
    return fail(Errc::device, fmt::format("{}: cannot connect: {} ({})", options_.name, to_string(c.error().failure),
                                          c.error().detail));
  connected_ = true;
  link_lost_ = false;
  need_reopen_ = false;
  // The first transaction is a state read; a connect never leaves a laser emitting that no run owns.
  if (auto a = after_reconnect(); !a) {
    disconnect();
    return a;
  }
  if (auto id = read_identity(); !id) {
    disconnect();
    return id;
  }
  return {};
}

void ModbusLaser::disconnect() {
  if (!connected_) return;
  if (!options_.observe_only && !link_lost_) (void)disable_emission();
  client_->close();
  connected_ = false;
}

Result<void> ModbusLaser::read_identity() {
  identity_ = LaserIdentity{};
  identity_.model = profile_.name;
  identity_.has_watchdog = profile_.has_watchdog;
  identity_.has_interlock = profile_.find("interlock_closed") != nullptr;
  auto get = [&](const char* n) -> Result<std::optional<double>> {
    const SignalMap* s = profile_.find(n);
    if (!s) return std::optional<double>{};
    auto v = read_signal(*s);
    if (!v) return tl::unexpected(v.error());
    return std::optional<double>{*v};
  };
  auto mv = get("map_version");
  if (!mv) return tl::unexpected(mv.error());
  if (*mv) identity_.map_version = static_cast<int>(**mv);
  if (profile_.map_version && identity_.map_version != *profile_.map_version)
    return fail(Errc::unsupported, fmt::format("{}: IR {} (map_version) reads {}, profile '{}' needs {}", options_.name,
                                               profile_.find("map_version")->addr, identity_.map_version, profile_.id,
                                               *profile_.map_version));
  auto fw = get("fw_version");
  if (!fw) return tl::unexpected(fw.error());
  if (*fw) {
    const auto v = static_cast<unsigned>(**fw);
    identity_.firmware = fmt::format("{}.{}", v >> 8, v & 0xFF);
  }
  auto maxp = get("max_power");
  if (!maxp) return tl::unexpected(maxp.error());
  identity_.max_power_mw = maxp->value_or(0.0);
  auto tmin = get("tune_min");
  auto tmax = get("tune_max");
  if (!tmin) return tl::unexpected(tmin.error());
  if (!tmax) return tl::unexpected(tmax.error());
  const double fixed = profile_.wavelength_nm.value_or(0.0);
  identity_.tune_min_nm = tmin->value_or(fixed);
  identity_.tune_max_nm = tmax->value_or(fixed);
  if (const SignalMap* wd = profile_.find("watchdog_timeout"); wd && profile_.has_watchdog) {
    if (options_.watchdog_timeout && !options_.observe_only) {
      // Changed only while the laser is off (the connect above switched it off); never 0.
      if (auto w = write_signal(*wd, static_cast<double>(options_.watchdog_timeout->count())); !w) return w;
    }
    auto v = read_signal(*wd);
    if (!v) return tl::unexpected(v.error());
    watchdog_timeout_ = std::chrono::milliseconds(static_cast<long>(*v));
  }
  if (const SignalMap* wu = profile_.find("warmup"); wu && options_.warmup && !options_.observe_only)
    if (auto w = write_signal(*wu, static_cast<double>(options_.warmup->count())); !w) return w;
  if (const SignalMap* hb = profile_.find("heartbeat")) {
    auto v = read_signal(*hb);
    if (!v) return tl::unexpected(v.error());
    heartbeat_ = static_cast<std::uint16_t>(*v);
  }
  return {};
}

Result<void> ModbusLaser::set_power_mw(double power_mw) {
  const SignalMap* s = profile_.find("power_setpoint");
  if (s->unit != "mW")
    return fail(Errc::unsupported,
                fmt::format("{}: {} takes {} (scale {}), not mW: set-power in mW is not possible on {}", options_.name,
                            s->where(), s->unit, s->scale, profile_.name));
  if (!std::isfinite(power_mw) || power_mw < 0.0 || (identity_.max_power_mw > 0.0 && power_mw > identity_.max_power_mw))
    return fail(Errc::invalid_argument, fmt::format("{}: power {} mW is outside the device's range 0 ... {} mW",
                                                    options_.name, power_mw, identity_.max_power_mw));
  if (auto w = write_signal(*s, power_mw); !w) return w;
  auto back = read_signal(*s);
  if (!back) return tl::unexpected(back.error());
  if (std::fabs(*back - power_mw) > s->scale * 0.5)
    return fail(Errc::device,
                fmt::format("{}: {} reads back {} mW after writing {} mW", options_.name, s->where(), *back, power_mw));
  power_set_ = true;
  power_setpoint_mw_ = *back;
  return {};
}

Result<void> ModbusLaser::set_wavelength_nm(double wavelength_nm) {
  const SignalMap* s = profile_.find("wavelength_setpoint");
  const bool in_range = std::isfinite(wavelength_nm) && wavelength_nm >= identity_.tune_min_nm - 1e-9 &&
                        wavelength_nm <= identity_.tune_max_nm + 1e-9;
  if (!in_range)
    return fail(Errc::invalid_argument,
                fmt::format("{}: wavelength {} nm is outside the device's range {} ... {} nm", options_.name,
                            wavelength_nm, identity_.tune_min_nm, identity_.tune_max_nm));
  if (!s) return {};  // fixed-wavelength laser asked for its own wavelength
  if (auto w = write_signal(*s, wavelength_nm); !w) return w;
  auto back = read_signal(*s);
  if (!back) return tl::unexpected(back.error());
  if (std::fabs(*back - wavelength_nm) > s->scale * 0.5)
    return fail(Errc::device, fmt::format("{}: {} reads back {} nm after writing {} nm", options_.name, s->where(),
                                          *back, wavelength_nm));
  return {};
}

Result<double> ModbusLaser::power_setpoint_mw() {
  if (!connected_) return fail(Errc::device, fmt::format("{}: not connected", options_.name));
  return read_signal(*profile_.find("power_setpoint"));
}

Result<void> ModbusLaser::arm() {
  if (const SignalMap* c = profile_.find("clear_fault")) return write_signal(*c, 1.0);
  return {};
}

Result<void> ModbusLaser::write_emission(bool on) {
  const SignalMap* s = profile_.find("emission_enable");
  Error last{Errc::device, ""};
  for (int attempt = 0; attempt < options_.emission_attempts; ++attempt) {
    auto w = write_signal(*s, on ? 1.0 : 0.0);
    if (!w) {
      last = w.error();
      // A refusal (exception) is an answer, not a lost packet: do not insist on switching on.
      if (on && last_failure_ && is_exception(*last_failure_)) return w;
      if (link_lost_) break;
      continue;
    }
    auto back = read_signal(*s);
    if (back && (*back != 0.0) == on) return {};
    last = back ? Error{Errc::device,
                        fmt::format("{}: {} reads back {} after writing {} (attempt {} of {})", options_.name,
                                    s->where(), *back, on ? 1 : 0, attempt + 1, options_.emission_attempts)}
                : back.error();
    if (link_lost_) break;
  }
  return tl::unexpected(last);
}

Result<void> ModbusLaser::enable_emission() {
  auto st = status();
  if (!st) return tl::unexpected(st.error());
  auto refuse = [&](const std::string& why) {
    return fail(Errc::safety, fmt::format("{}: emission refused: {}", options_.name, why));
  };
  if (st->fault_bits != 0) return refuse(fmt::format("fault latched ({})", describe_faults(st->fault_bits)));
  if (st->interlock_closed && !*st->interlock_closed) return refuse("interlock open");
  if (st->state != LaserState::armed) return refuse(fmt::format("laser is {}, not ARMED", to_string(st->state)));
  if (!power_set_ || power_setpoint_mw_ <= 0.0) return refuse("no power set-point (set a power > 0 first)");
  enabling_ = true;
  auto w = write_emission(true);
  enabling_ = false;
  if (!w) {
    (void)write_emission(false);  // whatever happened, leave it off
    return w;
  }
  return {};
}

Result<void> ModbusLaser::disable_emission() { return write_emission(false); }

Result<void> ModbusLaser::heartbeat() {
  const SignalMap* s = profile_.find("heartbeat");
  if (!s || !profile_.has_watchdog) return {};
  const std::uint16_t next = static_cast<std::uint16_t>(heartbeat_ + 1);
  auto w = write_signal(*s, next);
  if (w) heartbeat_ = next;
  return w;
}

Result<LaserStatus> ModbusLaser::status() {
  // Stamped before the first request: the status is at least as recent as this, which is what
  // "a status read after the exposure ended" needs (a stamp taken after the replies could
  // belong to a read whose state register was answered before the exposure ended).
  const auto requested_at = clock_.now();
  auto st = read_status();
  if (st) st->read_at = requested_at;
  return st;
}

Result<LaserStatus> ModbusLaser::read_status() {
  // Read every status signal in as few requests as possible: one span per register kind
  // (RBL-1: IR0-IR7 in one FC04 request), unless a span would exceed 125 registers.
  std::vector<std::pair<const SignalMap*, double>> values;
  for (RegisterKind kind : {RegisterKind::input, RegisterKind::discrete_input}) {
    int lo = 65536;
    int hi = -1;
    for (const auto& [n, s] : profile_.signals)
      if (s.kind == kind && is_status_signal(s)) {
        lo = std::min(lo, s.addr);
        hi = std::max(hi, s.addr + s.words());
      }
    if (hi < 0) continue;
    const bool one_span = hi - lo <= 125;
    std::vector<std::uint16_t> span;
    if (one_span) {
      auto w = read_words(kind, lo, hi - lo, fmt::format("{} {}..{} (status)", to_string(kind), lo, hi - 1));
      if (!w) return tl::unexpected(w.error());
      span = std::move(*w);
    }
    for (const auto& [n, s] : profile_.signals) {
      if (s.kind != kind || !is_status_signal(s)) continue;
      if (!one_span) {
        auto v = read_signal(s);
        if (!v) return tl::unexpected(v.error());
        values.emplace_back(&s, *v);
        continue;
      }
      const std::uint16_t* w = span.data() + (s.addr - lo);
      double v = decode_signal(s, w);
      if (s.bit) v = static_cast<double>((w[0] >> *s.bit) & 1u);
      if (s.equals) v = w[0] == *s.equals ? 1.0 : 0.0;
      values.emplace_back(&s, v);
    }
  }
  return decode_status(values);
}

LaserStatus ModbusLaser::decode_status(const std::vector<std::pair<const SignalMap*, double>>& values) const {
  LaserStatus st;
  st.read_at = clock_.now();
  for (const auto& [s, v] : values) {
    const auto raw = static_cast<int>(std::lround(v));
    if (s->name == "state") {
      const auto it = s->states.find(raw);
      st.state = it == s->states.end() ? LaserState::unknown : it->second;
    } else if (s->name == "actual_power" && s->unit == "mW") {
      st.actual_power_mw = v;
    } else if (s->name == "actual_wavelength") {
      st.actual_wavelength_nm = v;
    } else if (s->name == "diode_temp") {
      st.diode_temp_c = v;
    } else if (s->name == "tec_temp") {
      st.tec_temp_c = v;
    } else if (s->name == "interlock_closed") {
      st.interlock_closed = raw != 0;
    } else if (s->name == "shutter_open") {
      st.shutter_open = raw != 0;
    } else if (s->name == "diode_current_on") {
      st.diode_current_on = raw != 0;
    } else if (s->name == "tec_stable") {
      st.tec_stable = raw != 0;
    } else if (!s->fault_enum.empty()) {
      if (const auto it = s->fault_enum.find(raw); it != s->fault_enum.end()) st.fault_bits |= it->second;
    } else if (!s->fault_bits.empty()) {
      for (const auto& [mask, bits] : s->fault_bits)
        if (raw & mask) st.fault_bits |= bits;
    } else if (s->name == "faults") {
      st.fault_bits |= static_cast<std::uint16_t>(raw);
    }
  }
  if (!st.actual_wavelength_nm && profile_.wavelength_nm) st.actual_wavelength_nm = profile_.wavelength_nm;
  if (profile_.armed_when_off && st.state == LaserState::off && st.fault_bits == 0 &&
      st.interlock_closed.value_or(true))
    st.state = LaserState::armed;
  return st;
}

}  // namespace ramanbench::instruments
