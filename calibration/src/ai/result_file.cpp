// R.json read back (result_file.hpp); report.cpp writes it.
#include "ramanbench/calibration/result_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::calibration {
namespace {

using nlohmann::json;

struct Reader {
  const std::string& file;

  Error bad(const std::string& dotted, std::string_view what) const {
    return Error{Errc::parse_error, fmt::format("{}: key '{}' {}", file, dotted, what)};
  }
  Error missing(const std::string& dotted) const {
    return Error{Errc::parse_error, fmt::format("{}: missing key '{}'", file, dotted)};
  }
  // An optional finite number at j[key].
  Result<std::optional<double>> number(const json& j, const char* key, const std::string& dotted) const {
    const auto it = j.find(key);
    if (it == j.end() || it->is_null()) return std::optional<double>{};
    if (!it->is_number() || !std::isfinite(it->get<double>()))
      return tl::unexpected(bad(dotted, "is not a finite number"));
    return std::optional<double>(it->get<double>());
  }
  // An optional {"value", "sigma"} object at j[key]; present, it needs both.
  Result<std::optional<Estimate>> estimate(const json& j, const char* key) const {
    const auto it = j.find(key);
    if (it == j.end()) return std::optional<Estimate>{};
    if (!it->is_object()) return tl::unexpected(bad(key, "is not an object with value and sigma"));
    Estimate e;
    for (auto [field, out] : {std::pair{"value", &e.value}, std::pair{"sigma", &e.sigma}}) {
      const std::string dotted = fmt::format("{}.{}", key, field);
      auto v = number(*it, field, dotted);
      if (!v) return tl::unexpected(v.error());
      if (!*v) return tl::unexpected(missing(dotted));
      *out = **v;
    }
    return std::optional<Estimate>(e);
  }
  Result<std::string> string(const json& j, const char* key) const {
    const auto it = j.find(key);
    if (it == j.end()) return std::string();
    if (!it->is_string()) return tl::unexpected(bad(key, "is not a string"));
    return it->get<std::string>();
  }
};

}  // namespace

Result<void> write_result(const std::filesystem::path& path, const CalibrationReport& report) {
  return write_file_atomic(path, report_json(report));
}

Result<CalibrationResult> read_result(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  const std::string file = path.string();
  json j;
  try {
    j = json::parse(*text);
  } catch (const json::exception& e) {
    return fail(Errc::parse_error, fmt::format("{}: not JSON: {}", file, e.what()));
  }
  if (!j.is_object())
    return fail(Errc::parse_error, fmt::format("{}: not a calibration result (no JSON object)", file));
  const Reader in{file};
  CalibrationResult r;
  r.file = path;
  if (j.contains("geometry")) {
    if (!j["geometry"].is_string()) return tl::unexpected(in.bad("geometry", "is not a string"));
    r.geometry = j["geometry"].get<std::string>();
  }
  if (j.contains("converged")) {
    if (!j["converged"].is_boolean()) return tl::unexpected(in.bad("converged", "is not true or false"));
    r.converged = j["converged"].get<bool>();
  }
  if (j.contains("lambda_plausible")) {
    if (!j["lambda_plausible"].is_boolean()) return tl::unexpected(in.bad("lambda_plausible", "is not true or false"));
    r.lambda_plausible = j["lambda_plausible"].get<bool>();
  }
  for (auto [key, out] : {std::pair{"status", &r.status}, std::pair{"reason", &r.reason},
                          std::pair{"lambda_plausible_reason", &r.lambda_plausible_reason}}) {
    auto s = in.string(j, key);
    if (!s) return tl::unexpected(s.error());
    *out = std::move(*s);
  }
  for (auto [key, out] : {std::pair{"eps_k", &r.eps_k}, std::pair{"bias_rad_s", &r.bias_rad_s},
                          std::pair{"lambda_opt_nm", &r.lambda_opt_nm}}) {
    auto e = in.estimate(j, key);
    if (!e) return tl::unexpected(e.error());
    *out = *e;
  }
  if (const auto params = j.find("parameters"); params != j.end()) {
    if (!params->is_object()) return tl::unexpected(in.bad("parameters", "is not an object"));
    r.has_parameters = true;
    for (const auto& [name, entry] : params->items()) {
      const std::string at = "parameters." + name;
      if (!entry.is_object()) return tl::unexpected(in.bad(at, "is not an object"));
      ResultParameter p;
      p.name = name;
      auto v = in.number(entry, "value", at + ".value");
      auto s = in.number(entry, "sigma", at + ".sigma");
      if (!v) return tl::unexpected(v.error());
      if (!s) return tl::unexpected(s.error());
      p.value = *v;
      p.sigma = *s;
      if (const auto prior = entry.find("prior"); prior != entry.end()) {
        if (!prior->is_object()) return tl::unexpected(in.bad(at + ".prior", "is not an object"));
        p.has_prior = true;
        auto pv = in.number(*prior, "value", at + ".prior.value");
        auto ps = in.number(*prior, "sigma", at + ".prior.sigma");
        if (!pv) return tl::unexpected(pv.error());
        if (!ps) return tl::unexpected(ps.error());
        p.prior_value = *pv;
        p.prior_sigma = *ps;
      }
      r.parameters.push_back(std::move(p));
    }
  }
  return r;
}

const ResultParameter* CalibrationResult::parameter(std::string_view name) const {
  for (const auto& p : parameters)
    if (p.name == name) return &p;
  return nullptr;
}

Error CalibrationResult::missing_key(std::string_view dotted) const {
  return Error{Errc::parse_error, fmt::format("{}: missing key '{}'", file.string(), dotted)};
}

Result<double> CalibrationResult::parameter_value(std::string_view name) const {
  if (!has_parameters) return tl::unexpected(missing_key("parameters"));
  const auto* p = parameter(name);
  if (!p) return tl::unexpected(missing_key(fmt::format("parameters.{}", name)));
  if (!p->value) return tl::unexpected(missing_key(fmt::format("parameters.{}.value", name)));
  return *p->value;
}

Result<double> CalibrationResult::parameter_prior(std::string_view name) const {
  if (!has_parameters) return tl::unexpected(missing_key("parameters"));
  const auto* p = parameter(name);
  if (!p) return tl::unexpected(missing_key(fmt::format("parameters.{}", name)));
  if (!p->has_prior) return tl::unexpected(missing_key(fmt::format("parameters.{}.prior", name)));
  if (!p->prior_value) return tl::unexpected(missing_key(fmt::format("parameters.{}.prior.value", name)));
  return *p->prior_value;
}

}  // namespace ramanbench::calibration
