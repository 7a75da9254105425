// Helper for the JCAMP-DX interoperability tests, so they need only the spectra library:
//   jcamp_interop_tool write IN.xy OUT.jdx    two-column text (x y, '#' comments) -> our writer
//   jcamp_interop_tool check IN.jdx EXPECTED.json
//       our reader on IN.jdx must give one spectrum whose x and y match EXPECTED
//       {"x": [...], "y": [...], "x_tolerance": t, "y_tolerance": t} point by point.
// Exit codes: 0 ok, 1 usage or I/O, 2 the file did not parse, 3 numbers differ.
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/jcamp_format.hpp"
#include "ramanbench/spectra/metadata_fields.hpp"

namespace {

using namespace ramanbench;
using namespace ramanbench::spectra;

constexpr int k_usage = 1;
constexpr int k_parse = 2;
constexpr int k_mismatch = 3;

int fail_with(int code, const std::string& message) {
  std::fprintf(stderr, "jcamp_interop_tool: %s\n", message.c_str());
  return code;
}

// Deliberately small: the text reader is another module's work and the tests must not
// depend on it; the derived ../shared xy files are plain "x y" rows.
Result<Spectrum> read_two_columns(const std::string& path) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  Spectrum s;
  s.x_unit = XUnit::raman_shift_cm1;
  s.y_label = "counts";
  std::size_t line_no = 0, start = 0;
  while (start < text->size()) {
    const auto end = std::min(text->find('\n', start), text->size());
    const std::string line = text->substr(start, end - start);
    start = end + 1;
    ++line_no;
    std::vector<std::string> fields;
    std::size_t pos = 0;
    while ((pos = line.find_first_not_of(" \t,;\r", pos)) != std::string::npos) {
      const auto field_end = std::min(line.find_first_of(" \t,;\r", pos), line.size());
      fields.push_back(line.substr(pos, field_end - pos));
      pos = field_end;
    }
    if (fields.empty() || fields[0].starts_with('#')) continue;
    const auto bad = [&] { return fail(Errc::parse_error, fmt::format("{}:{}: expected two numbers", path, line_no)); };
    if (fields.size() < 2) return bad();
    const auto x = parse_double(fields[0]);
    const auto y = parse_double(fields[1]);
    if (!x || !y) return bad();
    s.x.push_back(*x);
    s.y.push_back(*y);
  }
  return s;
}

int write_command(const std::string& in, const std::string& out) {
  auto s = read_two_columns(in);
  if (!s) return fail_with(k_usage, s.error().what());
  const auto slash = in.find_last_of('/');
  s->meta.title = in.substr(slash == std::string::npos ? 0 : slash + 1);
  s->meta.software_version = "jcamp_interop_tool";
  if (auto w = write_jcamp(out, *s); !w) return fail_with(k_usage, w.error().what());
  std::printf("wrote %zu points to %s\n", s->size(), out.c_str());
  return 0;
}

int check_command(const std::string& jdx, const std::string& expected_path) {
  auto spectra = read_jcamp(jdx);
  if (!spectra) return fail_with(k_parse, spectra.error().what());
  if (spectra->size() != 1) return fail_with(k_parse, fmt::format("{}: {} spectra, expected 1", jdx, spectra->size()));
  auto text = read_file(expected_path);
  if (!text) return fail_with(k_usage, text.error().what());
  const auto e = nlohmann::json::parse(*text, nullptr, false);
  if (!e.is_object() || !e.contains("x") || !e.contains("y"))
    return fail_with(k_usage, expected_path + ": needs x and y arrays");
  const auto ex = e["x"].get<std::vector<double>>();
  const auto ey = e["y"].get<std::vector<double>>();
  const double x_tol = e.value("x_tolerance", 0.0), y_tol = e.value("y_tolerance", 0.0);
  const Spectrum& s = spectra->front();
  if (s.size() != ey.size() || ex.size() != ey.size())
    return fail_with(k_mismatch, fmt::format("{}: {} points, expected {}", jdx, s.size(), ey.size()));
  double max_dx = 0, max_dy = 0;
  for (std::size_t i = 0; i < ey.size(); ++i) {
    const double dx = std::abs(s.x[i] - ex[i]), dy = std::abs(s.y[i] - ey[i]);
    if (!(dx <= x_tol) || !(dy <= y_tol))
      return fail_with(k_mismatch, fmt::format("{}: point {}: read ({}, {}), expected ({}, {}) within ({}, {})", jdx, i,
                                               s.x[i], s.y[i], ex[i], ey[i], x_tol, y_tol));
    max_dx = std::max(max_dx, dx);
    max_dy = std::max(max_dy, dy);
  }
  std::printf("%s: %zu points match (max |dx| = %g, max |dy| = %g)\n", jdx.c_str(), ey.size(), max_dx, max_dy);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string_view cmd = argc > 1 ? argv[1] : "";
  if (argc == 4 && cmd == "write") return write_command(argv[2], argv[3]);
  if (argc == 4 && cmd == "check") {
    try {
      return check_command(argv[2], argv[3]);
    } catch (const nlohmann::json::exception& e) {  // an expected file of the wrong shape
      return fail_with(k_usage, fmt::format("{}: {}", argv[3], e.what()));
    }
  }
  return fail_with(k_usage, "usage: jcamp_interop_tool write IN.xy OUT.jdx | check IN.jdx EXPECTED.json");
}
