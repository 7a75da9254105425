// `ramanbench convert IN --to csv|jdx|json --out FILE`: any readable spectrum file to one of
// the project's formats.
#include <fmt/core.h>
#include <memory>

#include "cli/commands.hpp"
#include "ramanbench/spectra/formats.hpp"
#include "ramanbench/version.hpp"

namespace ramanbench::cli {
namespace {

struct ConvertArgs {
  std::string input;
  std::string to;
  std::string out;
  std::string x_column;
  std::string y_column;
  std::string x_unit;
};

spectra::ColumnRef column_ref(const std::string& text) {
  if (text.empty()) return std::monostate{};
  if (text.find_first_not_of("0123456789") == std::string::npos) return static_cast<std::size_t>(std::stoul(text));
  return text;
}

int run_convert(const ConvertArgs& a) {
  const auto format = spectra::parse_file_format(a.to);
  if (!format) return report_error("convert", fmt::format("--to: unknown format '{}' (csv, jdx or json)", a.to));
  spectra::TextReadOptions opts;
  opts.x_column = column_ref(a.x_column);
  opts.y_column = column_ref(a.y_column);
  if (!a.x_unit.empty()) {
    opts.x_unit = spectra::parse_x_unit(a.x_unit);
    if (!opts.x_unit)
      return report_error("convert", fmt::format("--x-unit: unknown unit '{}' (pixel, nm or cm-1)", a.x_unit));
  }
  auto s = spectra::read_spectrum(a.input, opts);
  if (!s) return report_error("convert", s.error().message);
  if (s->meta.software_version.empty()) s->meta.software_version = k_software;
  if (auto w = spectra::write_spectrum(a.out, *s, *format); !w) return report_error("convert", w.error().message);
  // With --out - the spectrum is standard output, so the summary goes to standard error.
  fmt::print(a.out == "-" ? stderr : stdout, "{}: {} points ({}) -> {} [{}]\n", a.input, s->size(),
             spectra::to_string(s->x_unit), a.out, spectra::to_string(*format));
  return 0;
}

}  // namespace

void add_convert_command(CLI::App& root, CommandRun& run) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = root.add_subcommand("convert",
                                      "Convert a spectrum file (CSV/TSV/txt exports, JCAMP-DX, JSON) "
                                      "to CSV, JCAMP-DX or JSON");
  cmd->add_option("input", args->input, "Input spectrum file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--to", args->to, "Output format: csv, jdx or json")->required();
  cmd->add_option("--out", args->out,
                  "Output file (written atomically; - for standard output; a device or FIFO is written through)")
      ->required();
  cmd->add_option("--x-column", args->x_column, "Text input: x column by name or 0-based index");
  cmd->add_option("--y-column", args->y_column, "Text input: y column by name or 0-based index");
  cmd->add_option("--x-unit", args->x_unit, "Text input: x unit (pixel, nm, cm-1), overriding the file");
  cmd->callback([args, &run] { run = [args] { return run_convert(*args); }; });
}

}  // namespace ramanbench::cli
