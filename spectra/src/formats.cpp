// Format choice and dispatch to the CSV, JCAMP-DX and JSON readers and writers.
#include "ramanbench/spectra/formats.hpp"

#include <cctype>
#include <fmt/format.h>

#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/spectra/jcamp_format.hpp"
#include "ramanbench/spectra/json_format.hpp"

namespace ramanbench::spectra {

std::string_view to_string(FileFormat f) {
  switch (f) {
    case FileFormat::csv: return "csv";
    case FileFormat::jcamp: return "jdx";
    case FileFormat::json: return "json";
  }
  return "csv";
}

std::optional<FileFormat> parse_file_format(std::string_view name) {
  if (name == "csv") return FileFormat::csv;
  if (name == "jdx" || name == "jcamp" || name == "dx" || name == "jcamp-dx") return FileFormat::jcamp;
  if (name == "json") return FileFormat::json;
  return std::nullopt;
}

std::string_view file_extension(FileFormat f) {
  switch (f) {
    case FileFormat::csv: return ".csv";
    case FileFormat::jcamp: return ".jdx";
    case FileFormat::json: return ".json";
  }
  return ".csv";
}

FileFormat detect_format(std::string_view head) {
  if (head.starts_with("\xEF\xBB\xBF")) head.remove_prefix(3);
  // Skip blanks and JCAMP-DX "$$" comment lines before the first label.
  for (;;) {
    while (!head.empty() && std::isspace(static_cast<unsigned char>(head.front()))) head.remove_prefix(1);
    if (!head.starts_with("$$")) break;
    const auto eol = head.find('\n');
    head = eol == std::string_view::npos ? std::string_view{} : head.substr(eol + 1);
  }
  if (head.starts_with("{")) return FileFormat::json;
  if (head.starts_with("##")) {
    // "##TITLE=" (any case, blanks allowed around the label) opens a JCAMP-DX block; RRUFF
    // text exports also start with "##NAMES=" but are plain x,y text.
    std::string label;
    for (std::size_t i = 2; i < head.size() && head[i] != '=' && head[i] != '\n'; ++i)
      if (!std::isspace(static_cast<unsigned char>(head[i])))
        label += static_cast<char>(std::toupper(static_cast<unsigned char>(head[i])));
    if (label == "TITLE") return FileFormat::jcamp;
  }
  return FileFormat::csv;
}

Result<Spectrum> parse_spectrum(std::string_view text, std::string_view what, const TextReadOptions& options) {
  switch (detect_format(text.substr(0, 4096))) {
    case FileFormat::json: return parse_json(text, what);
    case FileFormat::jcamp: {
      auto blocks = parse_jcamp(text, what);
      if (!blocks) return tl::unexpected(blocks.error());
      if (blocks->empty()) return fail(Errc::parse_error, fmt::format("{}: no JCAMP-DX block with data", what));
      return std::move(blocks->front());
    }
    case FileFormat::csv: return parse_text(text, what, options);
  }
  return fail(Errc::unsupported, fmt::format("{}: unknown format", what));
}

Result<Spectrum> read_spectrum(const std::filesystem::path& path, const TextReadOptions& options) {
  auto text = read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_spectrum(*text, path.string(), options);
}

Result<void> write_spectrum(const std::filesystem::path& path, const Spectrum& s, FileFormat format) {
  if (auto v = validate(s, path.string()); !v) return v;
  switch (format) {
    case FileFormat::csv: return write_csv(path, s);
    case FileFormat::jcamp: return write_jcamp(path, s);
    case FileFormat::json: return write_json(path, s, JsonContent::with_data);
  }
  return fail(Errc::unsupported, "unknown format");
}

}  // namespace ramanbench::spectra
