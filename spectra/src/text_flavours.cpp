// Recognition and header syntax of the delimited-text flavours (RRUFF, ENLIGHTEN, Horiba,
// BWTek, JASCO, RamanBench CSV, generic tables).
#include <array>
#include <fmt/format.h>

#include "csv_header.hpp"
#include "text_flavour.hpp"

namespace ramanbench::spectra::text {
namespace {

// JCAMP-DX labels with blanks, '-', '_' and '/' removed, as the standard compares them.
std::string jcamp_label(std::string_view line) {
  std::string label;
  for (std::size_t i = 2; i < line.size() && line[i] != '='; ++i) {
    const char c = line[i];
    if (c == ' ' || c == '\t' || c == '-' || c == '_' || c == '/') continue;
    label += static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  }
  return label;
}

bool is_jcamp_label(std::string_view line) {
  if (!line.starts_with("##") || line.find('=') == std::string_view::npos) return false;
  static constexpr std::array<std::string_view, 8> kLabels = {"TITLE",     "JCAMPDX", "XYDATA",   "XYPOINTS",
                                                              "PEAKTABLE", "NTUPLES", "DATATYPE", "JCAMPCS"};
  const std::string label = jcamp_label(line);
  for (auto l : kLabels)
    if (label == l) return true;
  return false;
}

bool looks_like_labspec(std::string_view first) {
  if (!first.starts_with('#') || first.starts_with("##")) return false;
  const std::size_t eq = first.find('=');
  return eq != std::string_view::npos && eq > 1 && first.substr(0, eq).find(':') == std::string_view::npos;
}

Field make_field(std::string_view key, std::string_view value) {
  return {std::string(trim(key)), std::string(trim(value))};
}

constexpr std::array<std::string_view, 3> kEnlightenX = {"Wavenumber", "Wavelength", "Pixel"};
constexpr std::array<std::string_view, 2> kEnlightenY = {"Processed", "Raw"};
constexpr std::array<std::string_view, 1> kBwtekX = {"Raman Shift"};
constexpr std::array<std::string_view, 2> kBwtekY = {"Dark Subtracted #1", "Raw data #1"};

}  // namespace

std::string flavour_name(Flavour f, Delimiter d) {
  switch (f) {
    case Flavour::generic: return d == Delimiter::tab ? "tsv" : d == Delimiter::whitespace ? "whitespace" : "csv";
    case Flavour::ramanbench: return "ramanbench";
    case Flavour::rruff: return "rruff";
    case Flavour::enlighten: return "enlighten";
    case Flavour::horiba: return "horiba";
    case Flavour::bwtek: return "bwtek";
    case Flavour::jasco: return "jasco";
  }
  return "csv";
}

Result<Flavour> detect_flavour(std::span<const Line> lines, std::string_view what) {
  std::string_view first;
  bool jasco = false;
  for (const Line& line : lines) {
    const std::string_view t = trim(line.text);
    if (t.empty()) continue;
    if (starts_with_number(t)) break;
    if (first.empty()) first = t;
    if (is_jcamp_label(t))
      return fail(Errc::unsupported, fmt::format("{}:{}: this is JCAMP-DX ({}), not a delimited-text table; "
                                                 "read it with the JCAMP-DX reader",
                                                 what, line.number, t.substr(0, t.find('=') + 1)));
    // JASCO exports carry JCAMP-like labels without the "##": an XYDATA line before the
    // rows, and ORIGIN JASCO.
    if (iequals(t, "XYDATA") || (istarts_with(t, "ORIGIN") && lower(t).find("jasco") != std::string::npos))
      jasco = true;
  }
  if (first.starts_with(csv::kMagicLine)) return Flavour::ramanbench;
  if (istarts_with(first, "ENLIGHTEN Version")) return Flavour::enlighten;
  if (istarts_with(first, "File Version;")) return Flavour::bwtek;
  if (first.starts_with("##") && first.find('=') != std::string_view::npos) return Flavour::rruff;
  if (jasco) return Flavour::jasco;
  if (looks_like_labspec(first)) return Flavour::horiba;
  return Flavour::generic;
}

bool is_comment(std::string_view t, bool semicolon_rows) {
  if (t.empty()) return false;
  return t.front() == '#' || t.front() == '%' || t.starts_with("//") || (t.front() == ';' && !semicolon_rows);
}

std::string_view comment_body(std::string_view t, Flavour f) {
  if (f == Flavour::ramanbench && t.starts_with('#')) return t.substr(1);
  if (t.starts_with("//")) return trim(t.substr(2));
  const char marker = t.front();
  std::size_t i = 0;
  while (i < t.size() && t[i] == marker) ++i;
  return trim(t.substr(i));
}

CommentField split_comment_field(Flavour f, std::string_view body, Field& out) {
  if (f == Flavour::ramanbench) {
    switch (csv::parse_header_body(body, out)) {
      case csv::HeaderParse::field: return CommentField::field;
      case csv::HeaderParse::not_a_field: return CommentField::not_a_field;
      case csv::HeaderParse::malformed: return CommentField::malformed;
    }
  }
  // RRUFF and LabSpec use '=' and put ':' into keys and values ("Full time(mm:ss)=4:00").
  const std::size_t pos = (f == Flavour::rruff || f == Flavour::horiba) ? body.find('=') : body.find_first_of(":=");
  if (pos == std::string_view::npos || trim(body.substr(0, pos)).empty()) return CommentField::not_a_field;
  out = make_field(body.substr(0, pos), body.substr(pos + 1));
  return CommentField::field;
}

Field split_header_line(std::string_view line, Delimiter d) {
  std::size_t pos = std::string_view::npos;
  if (d != Delimiter::whitespace) pos = line.find(d == Delimiter::comma ? ',' : d == Delimiter::semicolon ? ';' : '\t');
  if (pos == std::string_view::npos) pos = line.find_first_of(":=\t");
  if (pos == std::string_view::npos) return make_field(line, "");
  Field f = make_field(line.substr(0, pos), line.substr(pos + 1));
  if ((d == Delimiter::comma || d == Delimiter::semicolon) && f.second.size() >= 2 && f.second.front() == '"' &&
      f.second.back() == '"')
    f.second = trim(std::string_view(f.second).substr(1, f.second.size() - 2));
  return f;
}

std::span<const std::string_view> default_x_names(Flavour f) {
  if (f == Flavour::enlighten) return kEnlightenX;
  if (f == Flavour::bwtek) return kBwtekX;
  return {};
}

std::span<const std::string_view> default_y_names(Flavour f) {
  if (f == Flavour::enlighten) return kEnlightenY;
  if (f == Flavour::bwtek) return kBwtekY;
  return {};
}

bool allows_blank_cells(Flavour f) { return f == Flavour::bwtek; }

bool is_end_marker(Flavour f, std::string_view body) {
  return f == Flavour::rruff && istarts_with(body, "END=") && trim(body.substr(4)).empty();
}

bool opens_trailer(Flavour f, std::string_view t) { return f == Flavour::jasco && t.starts_with("#####"); }

bool requires_end_marker(Flavour f) { return f == Flavour::rruff; }

std::string_view declared_rows_key(Flavour f) {
  switch (f) {
    case Flavour::jasco: return "NPOINTS";
    case Flavour::bwtek: return "pixel_num";
    case Flavour::ramanbench: return csv::kPointsKey;
    default: return {};
  }
}

}  // namespace ramanbench::spectra::text
