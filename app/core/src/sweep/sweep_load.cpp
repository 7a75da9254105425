// load_sweep_spectrum: a processed spectrum back from STEM.json, STEM.csv and STEM.peaks.csv.
#include <charconv>
#include <fmt/core.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ramanbench/core/sweep/sweep_report.hpp"
#include "ramanbench/instruments/device_uri.hpp"

namespace ramanbench::core::sweep {
namespace {

namespace fs = std::filesystem;

Result<std::string> slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return fail(Errc::not_found, fmt::format("{}: cannot open", p.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> f;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      f.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  return f;
}

std::optional<double> number(std::string_view s) {
  if (s.empty()) return std::nullopt;
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

// Rows of a CSV with a header naming the columns; '#' lines are comments.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string_view>> rows;
  std::vector<int> lines;
  std::string text;
};

Result<Table> read_table(const fs::path& p) {
  Table t;
  auto text = slurp(p);
  if (!text) return tl::unexpected(text.error());
  t.text = std::move(*text);
  std::string_view rest = t.text;
  int line_no = 0;
  while (!rest.empty()) {
    const auto nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    if (t.header.empty()) {
      for (auto f : split(line)) t.header.emplace_back(f);
      continue;
    }
    t.rows.push_back(split(line));
    t.lines.push_back(line_no);
  }
  if (t.header.empty()) return fail(Errc::parse_error, fmt::format("{}: no header line", p.string()));
  return t;
}

Result<std::size_t> column(const Table& t, const fs::path& p, std::string_view name) {
  for (std::size_t i = 0; i < t.header.size(); ++i)
    if (t.header[i] == name) return i;
  return fail(Errc::parse_error, fmt::format("{}: no column '{}'", p.string(), name));
}

Result<double> cell(const Table& t, const fs::path& p, std::size_t row, std::size_t col) {
  if (col >= t.rows[row].size())
    return fail(Errc::parse_error, fmt::format("{}:{}: missing column {}", p.string(), t.lines[row], t.header[col]));
  auto v = number(t.rows[row][col]);
  if (!v)
    return fail(Errc::parse_error, fmt::format("{}:{}: {} '{}' is not a number", p.string(), t.lines[row],
                                               t.header[col], t.rows[row][col]));
  return *v;
}

Result<double> json_number(const nlohmann::json& j, const char* section, const char* key, const fs::path& p) {
  if (!j.contains(section) || !j[section].contains(key) || !j[section][key].is_number())
    return fail(Errc::parse_error, fmt::format("{}: missing number {}.{}", p.string(), section, key));
  return j[section][key].get<double>();
}

}  // namespace

std::string simulated_sample_of(std::string_view spectrometer_uri) {
  auto uri = instruments::parse_device_uri(spectrometer_uri);
  if (!uri || uri->scheme != "sim") return {};
  return uri->param("sample").value_or("");
}

Result<SweepSpectrum> load_sweep_spectrum(const fs::path& stem, std::string sample, int repeat,
                                          std::optional<double> power_mw) {
  SweepSpectrum s;
  s.sample = std::move(sample);
  s.repeat = repeat;
  const fs::path json_path = fs::path(stem.string() + ".json");
  auto text = slurp(json_path);
  if (!text) return tl::unexpected(text.error());
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return fail(Errc::parse_error, fmt::format("{}: not JSON", json_path.string()));
  auto ex = json_number(j, "metadata", "excitation_nm", json_path);
  auto integration = json_number(j, "metadata", "integration_ms", json_path);
  auto noise = json_number(j, "processing", "noise_sigma", json_path);
  if (!ex) return tl::unexpected(ex.error());
  if (!integration) return tl::unexpected(integration.error());
  if (!noise) return tl::unexpected(noise.error());
  s.excitation_nm = *ex;
  s.integration_ms = *integration;
  s.noise_sigma = *noise;
  if (power_mw) {
    s.power_mw = *power_mw;
  } else {
    auto p = json_number(j, "metadata", "laser_power_mw", json_path);
    if (!p) return tl::unexpected(p.error());
    s.power_mw = *p;
  }
  const std::string unit = j.value("x_unit", std::string("nm"));
  const bool in_nm = unit == "nm";
  if (!in_nm && unit != "cm-1")
    return fail(Errc::parse_error, fmt::format("{}: x unit '{}' is neither nm nor cm-1", json_path.string(), unit));
  const auto to_shift = [&](double x) { return in_nm ? 1e7 / s.excitation_nm - 1e7 / x : x; };

  const fs::path csv_path = fs::path(stem.string() + ".csv");
  auto t = read_table(csv_path);
  if (!t) return tl::unexpected(t.error());
  auto cx = column(*t, csv_path, "x");
  auto cy = column(*t, csv_path, "corrected");
  if (!cx) return tl::unexpected(cx.error());
  if (!cy) return tl::unexpected(cy.error());
  for (std::size_t r = 0; r < t->rows.size(); ++r) {
    auto x = cell(*t, csv_path, r, *cx);
    auto y = cell(*t, csv_path, r, *cy);
    if (!x) return tl::unexpected(x.error());
    if (!y) return tl::unexpected(y.error());
    s.shift_cm1.push_back(to_shift(*x));
    s.corrected.push_back(*y);
  }
  if (s.shift_cm1.empty()) return fail(Errc::parse_error, fmt::format("{}: no data rows", csv_path.string()));

  const fs::path peaks_path = fs::path(stem.string() + ".peaks.csv");
  auto pk = read_table(peaks_path);
  if (!pk) return tl::unexpected(pk.error());
  auto cp = column(*pk, peaks_path, "position");
  auto ch = column(*pk, peaks_path, "height");
  auto cf = column(*pk, peaks_path, "fit_height");
  auto cs = column(*pk, peaks_path, "snr");
  if (!cp || !ch || !cf || !cs) return tl::unexpected((!cp ? cp : !ch ? ch : !cf ? cf : cs).error());
  for (std::size_t r = 0; r < pk->rows.size(); ++r) {
    auto pos = cell(*pk, peaks_path, r, *cp);
    auto h = cell(*pk, peaks_path, r, *ch);
    auto snr = cell(*pk, peaks_path, r, *cs);
    if (!pos) return tl::unexpected(pos.error());
    if (!h) return tl::unexpected(h.error());
    if (!snr) return tl::unexpected(snr.error());
    // Prefer the fitted amplitude: it separates overlapping bands.
    const auto fit = *cf < pk->rows[r].size() ? number(pk->rows[r][*cf]) : std::nullopt;
    s.peak_shifts_cm1.push_back(to_shift(*pos));
    s.peak_heights.push_back(fit ? *fit : *h);
    // The SNR scales with the height used.
    s.peak_snr.push_back(fit && *h != 0 ? *snr * *fit / *h : *snr);
  }
  return s;
}

}  // namespace ramanbench::core::sweep
