// Strict loading of device profiles (TOML) into DeviceProfile, and the signal codec.
#include "ramanbench/instruments/profile_device.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ramanbench/base/config_table.hpp"

namespace ramanbench::instruments {
namespace {

const std::map<std::string_view, LaserState> k_state_names = {{"OFF", LaserState::off},
                                                              {"ARMED", LaserState::armed},
                                                              {"WARMUP", LaserState::warmup},
                                                              {"EMITTING", LaserState::emitting},
                                                              {"FAULT", LaserState::fault}};

const std::map<std::string_view, std::uint16_t> k_fault_names = {
    {"INTERLOCK", laser_fault::interlock},
    {"WATCHDOG", laser_fault::watchdog},
    {"DIODE_OVERTEMP", laser_fault::diode_overtemp},
    {"TEC", laser_fault::tec},
    {"OVERCURRENT", laser_fault::overcurrent},
    {"POWER_DEVIATION", laser_fault::power_deviation},
    {"SUPPLY", laser_fault::supply},
    {"WAVELENGTH_UNLOCKED", laser_fault::wavelength_unlocked},
    {"INTERNAL", laser_fault::internal}};

std::optional<long long> parse_int_key(const std::string& key) {
  try {
    std::size_t used = 0;
    const long long v = std::stoll(key, &used, 0);
    if (used != key.size()) return std::nullopt;
    return v;
  } catch (...) {
    return std::nullopt;
  }
}

bool is_fault_signal(std::string_view name) {
  return name == "faults" || name.starts_with("faults_") || name == "fault_code";
}

Result<SignalMap> parse_signal(const ConfigTable& t, const std::string& name, bool default_high_first) {
  if (auto ok = t.allow_only(
          {"fc", "addr", "type", "scale", "unit", "bit", "equals", "enum", "word_order", "fault_bits", "fault_enum"});
      !ok)
    return tl::unexpected(ok.error());
  SignalMap s;
  s.name = name;
  auto fc = t.integer("fc");
  if (!fc) return tl::unexpected(fc.error());
  if (!*fc)
    return tl::unexpected(t.error_at("fc", "is required (1/5 coil, 2 discrete input, 3/6/16 holding, 4 input)"));
  s.fc = static_cast<int>(**fc);
  switch (s.fc) {
    case 1:
    case 5:
    case 15: s.kind = RegisterKind::coil; break;
    case 2: s.kind = RegisterKind::discrete_input; break;
    case 3:
    case 6:
    case 16: s.kind = RegisterKind::holding; break;
    case 4: s.kind = RegisterKind::input; break;
    default:
      return tl::unexpected(t.error_at("fc", fmt::format("function code {} is not 1, 2, 3, 4, 5, 6, 15 or 16", s.fc)));
  }
  auto addr = t.integer("addr");
  if (!addr) return tl::unexpected(addr.error());
  if (!*addr) return tl::unexpected(t.error_at("addr", "is required"));
  if (**addr < 0 || **addr > 65535)
    return tl::unexpected(t.error_at("addr", "must be 0 ... 65535 (zero-based PDU address)"));
  s.addr = static_cast<int>(**addr);
  const bool bitwise = s.kind == RegisterKind::coil || s.kind == RegisterKind::discrete_input;
  auto type = t.string_or("type", bitwise ? "bool" : "u16");
  if (!type) return tl::unexpected(type.error());
  static const std::map<std::string_view, ValueType> types = {{"bool", ValueType::boolean},
                                                              {"u16", ValueType::u16},
                                                              {"i16", ValueType::i16},
                                                              {"u32", ValueType::u32},
                                                              {"i32", ValueType::i32}};
  const auto ti = types.find(*type);
  if (ti == types.end())
    return tl::unexpected(t.error_at("type", fmt::format("unknown type '{}' (bool, u16, i16, u32, i32)", *type)));
  s.type = ti->second;
  if (bitwise != (s.type == ValueType::boolean))
    return tl::unexpected(
        t.error_at("type", bitwise ? "coils and discrete inputs are bool" : "registers are u16, i16, u32 or i32"));
  if (s.fc == 6 && s.words() == 2)
    return tl::unexpected(t.error_at("fc", "a 32-bit value needs FC16 (both halves in one write), not FC06"));
  auto scale = t.number_or("scale", 1.0);
  if (!scale) return tl::unexpected(scale.error());
  if (!(*scale > 0.0) || *scale < 1e-9 || *scale > 1e9)
    return tl::unexpected(
        t.error_at("scale", fmt::format("impossible scale {} (must be > 0, within 1e-9 ... 1e9)", *scale)));
  if (bitwise && *scale != 1.0) return tl::unexpected(t.error_at("scale", "a bool has no scale"));
  s.scale = *scale;
  auto unit = t.string_or("unit", "");
  if (!unit) return tl::unexpected(unit.error());
  s.unit = *unit;
  auto order = t.string_or("word_order", default_high_first ? "high_first" : "low_first");
  if (!order) return tl::unexpected(order.error());
  if (*order != "high_first" && *order != "low_first")
    return tl::unexpected(t.error_at("word_order", "must be \"high_first\" or \"low_first\""));
  s.high_word_first = *order == "high_first";
  auto bit = t.integer("bit");
  if (!bit) return tl::unexpected(bit.error());
  if (*bit) {
    if (bitwise || **bit < 0 || **bit > 15 || s.words() != 1)
      return tl::unexpected(t.error_at("bit", "must be 0 ... 15 of a 16-bit register"));
    s.bit = static_cast<int>(**bit);
  }
  auto equals = t.integer("equals");
  if (!equals) return tl::unexpected(equals.error());
  if (*equals) s.equals = static_cast<int>(**equals);
  if (auto e = t.table("enum"); !e) {
    return tl::unexpected(e.error());
  } else if (*e) {
    if (name != "state") return tl::unexpected(t.error_at("enum", "only the state signal has an enum"));
    for (const auto& k : (*e)->keys()) {
      auto v = (*e)->required_string(k);
      if (!v) return tl::unexpected(v.error());
      const auto code = parse_int_key(k);
      const auto st = k_state_names.find(*v);
      if (!code || st == k_state_names.end())
        return tl::unexpected(
            (*e)->error_at(k, "expected INTEGER = \"OFF\"|\"ARMED\"|\"WARMUP\"|\"EMITTING\"|\"FAULT\""));
      s.states[static_cast<int>(*code)] = st->second;
    }
  }
  for (const char* key : {"fault_bits", "fault_enum"}) {
    auto ft = t.table(key);
    if (!ft) return tl::unexpected(ft.error());
    if (!*ft) continue;
    if (!is_fault_signal(name))
      return tl::unexpected(t.error_at(key, "only fault signals (faults, faults_N, fault_code) map fault bits"));
    for (const auto& k : (*ft)->keys()) {
      auto v = (*ft)->required_string(k);
      if (!v) return tl::unexpected(v.error());
      const auto code = parse_int_key(k);
      const auto f = k_fault_names.find(*v);
      if (!code || *code < 0 || *code > 65535 || f == k_fault_names.end())
        return tl::unexpected(
            (*ft)->error_at(k,
                            "expected MASK_OR_CODE = \"INTERLOCK\"|\"WATCHDOG\"|\"DIODE_OVERTEMP\"|\"TEC\"|"
                            "\"OVERCURRENT\"|\"POWER_DEVIATION\"|\"SUPPLY\"|\"WAVELENGTH_UNLOCKED\"|\"INTERNAL\""));
      if (std::string_view(key) == "fault_bits")
        s.fault_bits[static_cast<std::uint16_t>(*code)] |= f->second;
      else
        s.fault_enum[static_cast<int>(*code)] |= f->second;
    }
  }
  if (name == "state" && s.states.empty()) return tl::unexpected(t.error_at("fc", "the state signal needs an enum"));
  return s;
}

// Two signals may share a register only when each takes its own bit of it.
Result<void> check_overlaps(const DeviceProfile& p, const ConfigTable& signals) {
  std::vector<const SignalMap*> all;
  for (const auto& [n, s] : p.signals) all.push_back(&s);
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size(); ++j) {
      const SignalMap& a = *all[i];
      const SignalMap& b = *all[j];
      if (a.kind != b.kind) continue;
      const bool overlap = a.addr < b.addr + b.words() && b.addr < a.addr + a.words();
      if (!overlap) continue;
      if (a.bit && b.bit && *a.bit != *b.bit) continue;
      auto t = signals.table(b.name);
      return tl::unexpected((*t)->error_at(
          "addr", fmt::format("{} overlaps signal '{}' at {} {}", b.where(), a.name, to_string(a.kind), a.addr)));
    }
  return {};
}

}  // namespace

std::string_view to_string(RegisterKind k) {
  switch (k) {
    case RegisterKind::coil: return "coil";
    case RegisterKind::discrete_input: return "DI";
    case RegisterKind::holding: return "HR";
    case RegisterKind::input: return "IR";
  }
  return "?";
}

std::string SignalMap::where() const { return fmt::format("{} {} ({})", to_string(kind), addr, name); }

const SignalMap* DeviceProfile::find(std::string_view signal) const {
  const auto it = signals.find(signal);
  return it == signals.end() ? nullptr : &it->second;
}

const std::vector<SignalSpec>& known_signals() {
  static const std::vector<SignalSpec> k = {{"state", true},
                                            {"emission_enable", true},
                                            {"power_setpoint", true},
                                            {"shutter", false},
                                            {"clear_fault", false},
                                            {"wavelength_setpoint", false},
                                            {"tec_setpoint", false},
                                            {"watchdog_timeout", false},
                                            {"heartbeat", false},
                                            {"warmup", false},
                                            {"actual_power", false},
                                            {"actual_wavelength", false},
                                            {"diode_temp", false},
                                            {"tec_temp", false},
                                            {"interlock_closed", false},
                                            {"shutter_open", false},
                                            {"diode_current_on", false},
                                            {"tec_stable", false},
                                            {"faults", false},
                                            {"faults_2", false},
                                            {"faults_3", false},
                                            {"faults_4", false},
                                            {"fault_code", false},
                                            {"fw_version", false},
                                            {"map_version", false},
                                            {"max_power", false},
                                            {"tune_min", false},
                                            {"tune_max", false},
                                            {"actual_current_percent", false},
                                            {"diode_current", false}};
  return k;
}

Result<DeviceProfile> parse_profile(std::string_view toml_text, std::string source_name) {
  auto doc = ConfigDocument::parse(toml_text, source_name);
  if (!doc) return tl::unexpected(doc.error());
  const ConfigTable root = (*doc)->root();
  if (auto ok = root.allow_only({"device", "signal"}); !ok) return tl::unexpected(ok.error());
  DeviceProfile p;
  p.source = source_name;
  auto dev = root.table("device");
  if (!dev) return tl::unexpected(dev.error());
  if (!*dev) return fail(Errc::parse_error, fmt::format("{}: missing [device] table", source_name));
  const ConfigTable& d = **dev;
  if (auto ok = d.allow_only({"name", "transport", "unit_id", "min_poll_ms", "word_order", "watchdog", "map_version",
                              "armed_when_off", "wavelength_nm"});
      !ok)
    return tl::unexpected(ok.error());
  auto name = d.required_string("name");
  if (!name) return tl::unexpected(name.error());
  p.name = *name;
  auto transport = d.string_or("transport", "any");
  if (!transport) return tl::unexpected(transport.error());
  if (*transport != "tcp" && *transport != "rtu" && *transport != "any")
    return tl::unexpected(d.error_at("transport", "must be \"tcp\", \"rtu\" or \"any\""));
  p.transport = *transport;
  auto unit = d.integer_or("unit_id", 1);
  if (!unit) return tl::unexpected(unit.error());
  if (*unit < 0 || *unit > 247) return tl::unexpected(d.error_at("unit_id", "must be 0 ... 247"));
  p.unit_id = static_cast<int>(*unit);
  auto poll = d.integer_or("min_poll_ms", 0);
  if (!poll) return tl::unexpected(poll.error());
  if (*poll < 0 || *poll > 60000) return tl::unexpected(d.error_at("min_poll_ms", "must be 0 ... 60000"));
  p.min_poll = std::chrono::milliseconds(*poll);
  auto order = d.string_or("word_order", "high_first");
  if (!order) return tl::unexpected(order.error());
  if (*order != "high_first" && *order != "low_first")
    return tl::unexpected(d.error_at("word_order", "must be \"high_first\" or \"low_first\""));
  auto wd = d.string_or("watchdog", "none");
  if (!wd) return tl::unexpected(wd.error());
  if (*wd != "register" && *wd != "none")
    return tl::unexpected(d.error_at("watchdog", "must be \"register\" or \"none\""));
  p.has_watchdog = *wd == "register";
  auto mv = d.integer("map_version");
  if (!mv) return tl::unexpected(mv.error());
  if (*mv) p.map_version = static_cast<int>(**mv);
  auto awo = d.boolean_or("armed_when_off", false);
  if (!awo) return tl::unexpected(awo.error());
  p.armed_when_off = *awo;
  auto wl = d.number("wavelength_nm");
  if (!wl) return tl::unexpected(wl.error());
  if (*wl && !(**wl > 100.0 && **wl < 20000.0))
    return tl::unexpected(d.error_at("wavelength_nm", "must be 100 ... 20000 nm"));
  p.wavelength_nm = *wl;

  auto sig = root.table("signal");
  if (!sig) return tl::unexpected(sig.error());
  if (!*sig) return fail(Errc::parse_error, fmt::format("{}: missing [signal.*] tables", source_name));
  for (const auto& key : (*sig)->keys()) {
    const auto& ks = known_signals();
    if (std::none_of(ks.begin(), ks.end(), [&](const SignalSpec& s) { return s.name == key; }))
      return tl::unexpected((*sig)->error_at(key, "unknown signal"));
    auto t = (*sig)->table(key);
    if (!t) return tl::unexpected(t.error());
    if (!*t) return tl::unexpected((*sig)->error_at(key, "expected a table"));
    auto s = parse_signal(**t, key, *order == "high_first");
    if (!s) return tl::unexpected(s.error());
    p.signals.emplace(key, std::move(*s));
  }
  for (const auto& spec : known_signals())
    if (spec.required && !p.find(spec.name))
      return fail(Errc::parse_error, fmt::format("{}: signal '{}' is required", source_name, spec.name));
  if (p.has_watchdog && (!p.find("heartbeat") || !p.find("watchdog_timeout")))
    return tl::unexpected(d.error_at("watchdog", "\"register\" needs the heartbeat and watchdog_timeout signals"));
  if (auto ok = check_overlaps(p, **sig); !ok) return tl::unexpected(ok.error());
  return p;
}

Result<DeviceProfile> load_profile(const std::filesystem::path& path) {
  auto doc = ConfigDocument::load(path);  // for the file's own read errors
  if (!doc) return tl::unexpected(doc.error());
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return fail(Errc::io_error, fmt::format("{}: cannot open", path.string()));
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  auto p = parse_profile(text, path.string());
  if (p) p->id = path.stem().string();
  return p;
}

Result<DeviceProfile> find_profile(std::string_view profile, const std::filesystem::path& search_dir) {
  const std::string name(profile);
  if (name.find('/') != std::string::npos || name.ends_with(".toml")) return load_profile(name);
  if (!search_dir.empty()) {
    const auto path = search_dir / (name + ".toml");
    if (std::filesystem::exists(path)) return load_profile(path);
  }
  if (name == "ramanbench-laser") {
    auto p = parse_profile(builtin_rbl1_profile_text(), "built-in ramanbench-laser.toml");
    if (p) p->id = name;
    return p;
  }
  return fail(Errc::not_found,
              fmt::format("profile '{}': no {}.toml in {}", name, name,
                          search_dir.empty() ? std::string("(no profile directory)") : search_dir.string()));
}

double decode_signal(const SignalMap& s, const std::uint16_t* words) {
  double raw = 0.0;
  switch (s.type) {
    case ValueType::boolean: raw = words[0] ? 1.0 : 0.0; break;
    case ValueType::u16: raw = words[0]; break;
    case ValueType::i16: raw = static_cast<std::int16_t>(words[0]); break;
    case ValueType::u32:
    case ValueType::i32: {
      const std::uint32_t hi = s.high_word_first ? words[0] : words[1];
      const std::uint32_t lo = s.high_word_first ? words[1] : words[0];
      const std::uint32_t u = (hi << 16) | lo;
      raw = s.type == ValueType::u32 ? static_cast<double>(u) : static_cast<double>(static_cast<std::int32_t>(u));
      break;
    }
  }
  return raw * s.scale;
}

Result<std::vector<std::uint16_t>> encode_signal(const SignalMap& s, double value) {
  if (!std::isfinite(value)) return fail(Errc::invalid_argument, fmt::format("{}: value is not finite", s.where()));
  const double raw = std::round(value / s.scale);
  double lo = 0.0;
  double hi = 0.0;
  switch (s.type) {
    case ValueType::boolean:
      lo = 0;
      hi = 1;
      break;
    case ValueType::u16:
      lo = 0;
      hi = 65535;
      break;
    case ValueType::i16:
      lo = -32768;
      hi = 32767;
      break;
    case ValueType::u32:
      lo = 0;
      hi = 4294967295.0;
      break;
    case ValueType::i32:
      lo = -2147483648.0;
      hi = 2147483647.0;
      break;
  }
  if (raw < lo || raw > hi)
    return fail(Errc::invalid_argument, fmt::format("{}: {} {} does not fit the register ({} ... {} {})", s.where(),
                                                    value, s.unit, lo * s.scale, hi * s.scale, s.unit));
  if (s.words() == 1) {
    const auto v = static_cast<long long>(raw);
    return std::vector<std::uint16_t>{static_cast<std::uint16_t>(v & 0xFFFF)};
  }
  const auto u = static_cast<std::uint32_t>(static_cast<long long>(raw) & 0xFFFFFFFFLL);
  const auto hi_w = static_cast<std::uint16_t>(u >> 16);
  const auto lo_w = static_cast<std::uint16_t>(u & 0xFFFF);
  return s.high_word_first ? std::vector<std::uint16_t>{hi_w, lo_w} : std::vector<std::uint16_t>{lo_w, hi_w};
}

}  // namespace ramanbench::instruments
