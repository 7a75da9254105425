// Certified relative-intensity standards (NIST SRM 2241 and relatives): their response models
// and the loader for assets/calibration/intensity_standards.json.
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ramanbench/spectra/intensity_correction.hpp"
#include "reference_io.hpp"

namespace ramanbench::spectra {
namespace {

constexpr const char* k_log_normal_keys[] = {"H", "w", "ro", "x0", "m", "b"};

Result<IntensityStandard> parse_one(const nlohmann::json& j, std::string_view where) {
  if (!j.is_object()) return fail(Errc::parse_error, fmt::format("{}: must be an object", where));
  IntensityStandard s;
  const auto str = [&](const char* key, std::string& out, bool required) -> Result<void> {
    if (!j.contains(key)) {
      if (required) return fail(Errc::parse_error, fmt::format("{}: '{}' is missing", where, key));
      return {};
    }
    if (!j[key].is_string()) return fail(Errc::parse_error, fmt::format("{}: '{}' must be a string", where, key));
    out = j[key].get<std::string>();
    return {};
  };
  std::string model;
  for (auto [key, out, required] : {std::tuple{"id", &s.id, true}, std::tuple{"description", &s.description, false},
                                    std::tuple{"source", &s.source, false}, std::tuple{"model", &model, true}}) {
    if (auto ok = str(key, *out, required); !ok) return tl::unexpected(ok.error());
  }
  if (j.contains("aliases")) {
    if (!j["aliases"].is_array()) return fail(Errc::parse_error, fmt::format("{}: 'aliases' must be an array", where));
    for (const auto& a : j["aliases"]) {
      if (!a.is_string()) return fail(Errc::parse_error, fmt::format("{}: 'aliases' must hold strings", where));
      s.aliases.push_back(a.get<std::string>());
    }
  }
  if (!j.contains("excitation_nm") || !j["excitation_nm"].is_number() || !(j["excitation_nm"].get<double>() > 0))
    return fail(Errc::parse_error, fmt::format("{}: 'excitation_nm' must be a positive number", where));
  s.excitation_nm = j["excitation_nm"].get<double>();
  const auto& range = j.contains("raman_shift_cm1") ? j["raman_shift_cm1"] : nlohmann::json();
  if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number() ||
      !(range[0].get<double>() < range[1].get<double>()))
    return fail(Errc::parse_error, fmt::format("{}: 'raman_shift_cm1' must be [min, max] with min < max", where));
  s.min_shift_cm1 = range[0].get<double>();
  s.max_shift_cm1 = range[1].get<double>();
  if (!j.contains("params") || !j["params"].is_object())
    return fail(Errc::parse_error, fmt::format("{}: 'params' must be an object", where));
  const auto& p = j["params"];
  const auto number = [&](const std::string& key) -> Result<double> {
    if (!p.contains(key) || !p[key].is_number() || !std::isfinite(p[key].get<double>()))
      return fail(Errc::parse_error, fmt::format("{}: 'params.{}' must be a finite number", where, key));
    return p[key].get<double>();
  };
  if (model == "polynomial") {
    s.model = ResponseModel::polynomial;
    for (int k = 0; k < 10 && p.contains(fmt::format("A{}", k)); ++k) {
      auto a = number(fmt::format("A{}", k));
      if (!a) return tl::unexpected(a.error());
      s.params.push_back(*a);
    }
    if (s.params.empty() || s.params.size() != p.size())
      return fail(Errc::parse_error, fmt::format("{}: polynomial 'params' must be A0, A1, ... without gaps", where));
  } else if (model == "log_normal") {
    s.model = ResponseModel::log_normal;
    for (const char* key : k_log_normal_keys) {
      auto a = number(key);
      if (!a) return tl::unexpected(a.error());
      s.params.push_back(*a);
    }
    if (!(s.params[1] > 0) || !(s.params[2] > 0) || s.params[2] == 1.0)
      return fail(Errc::parse_error, fmt::format("{}: log_normal needs w > 0 and ro > 0, ro != 1", where));
  } else {
    return fail(Errc::parse_error,
                fmt::format("{}: 'model' must be \"polynomial\" or \"log_normal\", got \"{}\"", where, model));
  }
  return s;
}

}  // namespace

double IntensityStandard::evaluate(double x) const {
  if (model == ResponseModel::polynomial) {
    double acc = 0;
    for (auto it = params.rbegin(); it != params.rend(); ++it) acc = acc * x + *it;
    return acc;
  }
  if (params.size() != 6) return std::nan("");
  const double h = params[0], w = params[1], ro = params[2], x0 = params[3], m = params[4], b = params[5];
  // Asymmetric log-normal: zero where its logarithm's argument is not positive (beyond the tail).
  const double arg = (x - x0) * (ro * ro - 1) / (w * ro) + 1;
  double peak = 0;
  if (arg > 0) {
    const double lr = std::log(ro);
    const double la = std::log(arg);
    peak = h * std::exp(-std::log(2.0) / (lr * lr) * la * la);
  }
  return peak + m * x + b;
}

Result<std::vector<IntensityStandard>> parse_intensity_standards(std::string_view json_text, std::string_view what) {
  const auto j = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return fail(Errc::parse_error, fmt::format("{}: not valid JSON", what));
  if (!j.is_object() || !j.contains("standards") || !j["standards"].is_array())
    return fail(Errc::parse_error, fmt::format("{}: top level must be an object with a 'standards' array", what));
  std::vector<IntensityStandard> out;
  for (std::size_t i = 0; i < j["standards"].size(); ++i) {
    auto s = parse_one(j["standards"][i], fmt::format("{}: standards[{}]", what, i));
    if (!s) return tl::unexpected(s.error());
    out.push_back(std::move(*s));
  }
  return out;
}

Result<std::vector<IntensityStandard>> load_intensity_standards(const std::filesystem::path& json_file) {
  auto text = xcal_detail::read_text_file(json_file);
  if (!text) return tl::unexpected(text.error());
  return parse_intensity_standards(*text, json_file.string());
}

Result<IntensityStandard> find_intensity_standard(std::span<const IntensityStandard> standards, std::string_view id) {
  const std::string key = xcal_detail::normalise_name(id);
  std::string known;
  for (const auto& s : standards) {
    if (xcal_detail::normalise_name(s.id) == key) return s;
    for (const auto& a : s.aliases)
      if (xcal_detail::normalise_name(a) == key) return s;
    known += known.empty() ? s.id : ", " + s.id;
  }
  return fail(Errc::invalid_argument, fmt::format("standard: unknown intensity standard '{}' (known: {})", id, known));
}

Result<double> certified_intensity(const IntensityStandard& standard, double shift_cm1) {
  if (!(shift_cm1 >= standard.min_shift_cm1 && shift_cm1 <= standard.max_shift_cm1))
    return fail(Errc::invalid_argument,
                fmt::format("shift_cm1: {} is outside the certified range {}..{} cm-1 of {}", shift_cm1,
                            standard.min_shift_cm1, standard.max_shift_cm1, standard.id));
  return standard.evaluate(shift_cm1);
}

}  // namespace ramanbench::spectra
