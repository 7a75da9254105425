// Helpers shared by the subcommands.
#include <fmt/core.h>

#include <cstdio>

#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

#include "cli/commands.hpp"
#include "ramanbench/instruments/usb_trace.hpp"

namespace ramanbench::cli {

int report_error(std::string_view command, std::string_view message) {
  fmt::print(stderr, "ramanbench {}: error: {}\n", command, message);
  return 1;
}

Result<std::shared_ptr<instruments::TraceSink>> open_usb_trace(const std::string& path) {
  if (path.empty()) return std::shared_ptr<instruments::TraceSink>{};
  return instruments::TraceSink::open_file(path);
}

namespace {

// The number a text holds, when the whole text is one (strtod also reads "nan" and "inf").
std::optional<double> number_in(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

const CLI::Validator k_positive(
    [](std::string& s) -> std::string {
      const auto v = number_in(s);
      return v && *v > 0 ? std::string() : fmt::format("must be > 0, not '{}'", s);
    },
    "> 0", "positive");

const CLI::Validator k_non_negative(
    [](std::string& s) -> std::string {
      const auto v = number_in(s);
      return v && *v >= 0 ? std::string() : fmt::format("must be >= 0, not '{}'", s);
    },
    ">= 0", "non-negative");

void require_finite_numbers(CLI::App& app) {
  static const CLI::Validator finite(
      [](std::string& s) -> std::string {
        const auto v = number_in(s);
        return v && !std::isfinite(*v) ? fmt::format("must be a finite number, not '{}'", s) : std::string();
      },
      "", "finite");
  for (CLI::Option* o : app.get_options())
    if (o->get_type_name().rfind("FLOAT", 0) == 0) o->check(finite);  // "FLOAT" or "FLOAT:..." with validators
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) require_finite_numbers(*sub);
}

Result<GyroErrors> parse_gyro_errors(const std::string& text, std::string_view option) {
  GyroErrors g;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf%c", &g.arw_rad_per_sqrt_s, &g.bias_walk_rad_s_per_sqrt_s, &tail) != 2 ||
      !(g.arw_rad_per_sqrt_s >= 0 && g.arw_rad_per_sqrt_s <= 1) ||
      !(g.bias_walk_rad_s_per_sqrt_s >= 0 && g.bias_walk_rad_s_per_sqrt_s <= 1))
    return fail(Errc::invalid_argument, fmt::format("{} '{}': expected ARW:WALK, angle random walk in rad/sqrt(s) and "
                                                    "bias walk in rad/s/sqrt(s), each in [0, 1]",
                                                    option, text));
  return g;
}

}  // namespace ramanbench::cli
