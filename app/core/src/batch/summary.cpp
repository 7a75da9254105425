// summary.csv rows: written from the journal's records, read back for reports.
#include "ramanbench/core/batch/summary.hpp"

#include <fmt/format.h>

#include <sstream>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/metadata_fields.hpp"

namespace ramanbench::core::batch {
namespace {

using spectra::format_double;

std::string opt(const std::optional<double>& v) { return v ? format_double(*v) : std::string(); }

// Quotes a field when it holds a comma, a quote or a newline (RFC 4180).
std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(std::move(cur));
  return out;
}

}  // namespace

std::string summary_header() {
  return "step,sample,excitation_nm,repeat,file,integration_ms,accumulations,power_mw,power_at_sample_mw,"
         "peak_position,peak_height,peak_snr,baseline_converged,spectrometer,timestamp_utc";
}

std::string format_summary_row(const SummaryRow& r) {
  return fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", r.step, field(r.sample), format_double(r.excitation_nm), r.repeat,
      field(r.file), format_double(r.integration_ms), r.accumulations, format_double(r.power_mw),
      opt(r.power_at_sample_mw), opt(r.peak_position), opt(r.peak_height), opt(r.peak_snr),
      r.baseline_converged ? (*r.baseline_converged ? "true" : "false") : "", field(r.spectrometer), r.timestamp_utc);
}

std::string format_summary(const std::vector<SummaryRow>& rows) {
  std::string s = summary_header() + "\n";
  for (const auto& r : rows) s += format_summary_row(r) + "\n";
  return s;
}

Result<std::vector<SummaryRow>> read_summary(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  std::istringstream in(*text);
  std::string line;
  int line_no = 0;
  std::vector<SummaryRow> rows;
  const auto bad = [&](const std::string& what) {
    return fail(Errc::parse_error, fmt::format("{}:{}: {}", path.string(), line_no, what));
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1) {
      if (line != summary_header()) return bad("not a summary.csv header");
      continue;
    }
    if (line.empty()) continue;
    const auto f = split_csv(line);
    if (f.size() != 15) return bad(fmt::format("{} fields, expected 15", f.size()));
    try {
      const auto num = [](const std::string& s) -> std::optional<double> {
        if (s.empty()) return std::nullopt;
        return std::stod(s);
      };
      SummaryRow r;
      r.step = std::stoul(f[0]);
      r.sample = f[1];
      r.excitation_nm = std::stod(f[2]);
      r.repeat = std::stoi(f[3]);
      r.file = f[4];
      r.integration_ms = std::stod(f[5]);
      r.accumulations = std::stoi(f[6]);
      r.power_mw = std::stod(f[7]);
      r.power_at_sample_mw = num(f[8]);
      r.peak_position = num(f[9]);
      r.peak_height = num(f[10]);
      r.peak_snr = num(f[11]);
      if (!f[12].empty()) r.baseline_converged = f[12] == "true";
      r.spectrometer = f[13];
      r.timestamp_utc = f[14];
      rows.push_back(std::move(r));
    } catch (const std::exception&) {
      return bad("a number does not parse");
    }
  }
  if (line_no == 0) return bad("empty file");
  return rows;
}

}  // namespace ramanbench::core::batch
