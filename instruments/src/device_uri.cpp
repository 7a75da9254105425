// Parsing of instrument URIs into scheme, authority, path and query parameters.
#include "ramanbench/instruments/device_uri.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>

namespace ramanbench::instruments {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

Result<std::string> percent_decode(std::string_view s, std::string_view uri) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += s[i];
      continue;
    }
    if (i + 2 >= s.size() || hex_value(s[i + 1]) < 0 || hex_value(s[i + 2]) < 0)
      return fail(Errc::invalid_argument, fmt::format("device URI '{}': bad percent escape", uri));
    out += static_cast<char>(hex_value(s[i + 1]) * 16 + hex_value(s[i + 2]));
    i += 2;
  }
  return out;
}

}  // namespace

std::optional<std::string> DeviceUri::param(std::string_view key) const {
  const auto it = params.find(key);
  if (it == params.end()) return std::nullopt;
  return it->second;
}

Result<long long> DeviceUri::int_param(std::string_view key, long long fallback, long long min, long long max) const {
  const auto v = param(key);
  if (!v) return fallback;
  const bool digits = !v->empty() && std::all_of(v->begin(), v->end(),
                                                 [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  long long n = 0;
  if (digits && v->size() <= 12) n = std::stoll(*v);
  if (!digits || v->size() > 12 || n < min || n > max)
    return fail(
        Errc::invalid_argument,
        fmt::format("device URI '{}': parameter '{}' must be an integer {} ... {}, not '{}'", text, key, min, max, *v));
  return n;
}

Result<void> DeviceUri::allow_only_params(std::initializer_list<std::string_view> known) const {
  for (const auto& [k, v] : params)
    if (std::find(known.begin(), known.end(), k) == known.end()) {
      std::string list;
      for (auto n : known) list += (list.empty() ? "" : ", ") + std::string(n);
      return fail(Errc::invalid_argument,
                  fmt::format("device URI '{}': unknown parameter '{}' (known: {})", text, k, list));
    }
  return {};
}

Result<DeviceUri> parse_device_uri(std::string_view text) {
  DeviceUri u;
  u.text = std::string(text);
  const auto colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0)
    return fail(Errc::invalid_argument,
                fmt::format("device URI '{}': expected SCHEME:... (sim:laser, modbus-tcp://HOST:PORT, ...)", text));
  u.scheme = std::string(text.substr(0, colon));
  for (char c : u.scheme)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.'))
      return fail(Errc::invalid_argument, fmt::format("device URI '{}': bad scheme '{}'", text, u.scheme));
  std::transform(u.scheme.begin(), u.scheme.end(), u.scheme.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::string_view rest = text.substr(colon + 1);
  std::string_view query;
  if (const auto q = rest.find('?'); q != std::string_view::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  if (rest.starts_with("//")) {
    rest.remove_prefix(2);
    const auto slash = rest.find('/');
    u.authority = std::string(rest.substr(0, slash));
    auto path = slash == std::string_view::npos ? std::string_view{} : rest.substr(slash);
    auto dp = percent_decode(path, text);
    if (!dp) return tl::unexpected(dp.error());
    u.path = *dp;
    const auto pc = u.authority.rfind(':');
    const auto bracket = u.authority.rfind(']');
    if (pc != std::string::npos && (bracket == std::string::npos || pc > bracket)) {
      const std::string port = u.authority.substr(pc + 1);
      const bool digits = !port.empty() && port.size() <= 5 && std::all_of(port.begin(), port.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c));
      });
      u.host = u.authority.substr(0, pc);
      if (digits && std::stoul(port) <= 65535) {
        u.port = static_cast<unsigned>(std::stoul(port));
      } else if (u.scheme.starts_with("modbus")) {
        return fail(Errc::invalid_argument, fmt::format("device URI '{}': port '{}' is not 0 ... 65535", text, port));
      }
    } else {
      u.host = u.authority;
    }
  } else {
    auto dp = percent_decode(rest, text);
    if (!dp) return tl::unexpected(dp.error());
    u.path = *dp;
  }
  while (!query.empty()) {
    const auto amp = query.find('&');
    const auto item = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
    if (item.empty()) continue;
    const auto eq = item.find('=');
    auto key = percent_decode(item.substr(0, eq), text);
    auto value = percent_decode(eq == std::string_view::npos ? std::string_view{} : item.substr(eq + 1), text);
    if (!key) return tl::unexpected(key.error());
    if (!value) return tl::unexpected(value.error());
    if (key->empty()) return fail(Errc::invalid_argument, fmt::format("device URI '{}': empty parameter name", text));
    if (u.params.count(*key))
      return fail(Errc::invalid_argument, fmt::format("device URI '{}': parameter '{}' given twice", text, *key));
    u.params.emplace(std::move(*key), std::move(*value));
  }
  return u;
}

}  // namespace ramanbench::instruments
