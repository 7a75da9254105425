// Metadata <-> JCAMP-DX labels: the private `##$RAMANBENCH <key>=<value>` labels that carry
// metadata_to_fields() exactly, the standard descriptive labels written for other programs,
// and the mapping of standard labels found in files from elsewhere.
#include <algorithm>
#include <cctype>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jcamp_detail.hpp"

namespace ramanbench::spectra::jcamp {
namespace {

constexpr std::size_t k_max_line = 80;
// JSON chunks leave room for one escaped trailing blank (see wrap_json).
constexpr std::size_t k_json_chunk = k_max_line - 6;

bool printable_ascii(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
}

bool plain_text(std::string_view s) {
  return printable_ascii(s) && s.find("$$") == std::string_view::npos &&
         (s.empty() || (s.front() != ' ' && s.back() != ' ' && s.front() != '"'));
}

bool plain_key(std::string_view key) {
  // "##$RAMANBENCH <key>=" must leave room on its line for a value.
  return !key.empty() && plain_text(key) && key.find('=') == std::string_view::npos &&
         2 + k_private_prefix.size() + 1 + key.size() + 1 <= 60;
}

// A JSON text in which '$' and '#' cannot appear raw: no `$$` comment, no line that
// starts with "##" once wrapped. Both can only occur inside JSON strings, where the
// \u escapes mean the same characters.
std::string json_text(const nlohmann::json& j) {
  const std::string dumped = j.dump(-1, ' ', /*ensure_ascii=*/true, nlohmann::json::error_handler_t::replace);
  std::string out;
  for (char c : dumped) {
    if (c == '$')
      out += "\\u0024";
    else if (c == '#')
      out += "\\u0023";
    else
      out += c;
  }
  return out;
}

// Writes `label=` and the JSON text over as many lines as needed. A line must not end in a
// blank (readers strip trailing blanks), so such a blank, always inside a JSON string, is
// written as \u0020.
void wrap_json(std::string& out, std::string_view label_part, std::string_view json) {
  out += label_part;
  std::size_t room = k_json_chunk > label_part.size() ? k_json_chunk - label_part.size() : 1;
  while (!json.empty()) {
    std::string_view chunk = json.substr(0, std::max<std::size_t>(room, 1));
    json.remove_prefix(chunk.size());
    if (chunk.back() == ' ') {
      out += chunk.substr(0, chunk.size() - 1);
      out += "\\u0020";
    } else {
      out += chunk;
    }
    out += '\n';
    room = k_json_chunk;
  }
  if (out.back() != '\n') out += '\n';
}

std::string canonical_label(std::string_view label) {
  std::string out;
  bool blank = false;
  for (char c : label) {
    if (c == ' ' || c == '\t') {
      blank = !out.empty();
      continue;
    }
    if (blank) out += ' ';
    blank = false;
    out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return out;
}

std::string extra_or(const Spectrum& s, const std::string& key, std::string_view fallback) {
  const auto it = s.meta.extra.find(key);
  return it != s.meta.extra.end() ? it->second : std::string(fallback);
}

void append_label(std::string& out, std::string_view label, std::string_view value) {
  const std::string head = fmt::format("##{}=", label);
  out += head;
  out += sanitize_value(value, k_max_line - head.size());
  out += '\n';
}

bool digits_at(std::string_view s, std::size_t pos, std::size_t n) {
  if (pos + n > s.size()) return false;
  return std::all_of(s.begin() + static_cast<std::ptrdiff_t>(pos), s.begin() + static_cast<std::ptrdiff_t>(pos + n),
                     [](char c) { return c >= '0' && c <= '9'; });
}

// ISO 8601 "YYYY-MM-DDTHH:MM:SS[.fff](Z|±HH:MM)" -> JCAMP-DX 5.01 "YYYY/MM/DD HH:MM:SS[.fff] ±HHMM".
std::optional<std::string> long_date(std::string_view t) {
  if (t.size() < 20 || !digits_at(t, 0, 4) || t[4] != '-' || !digits_at(t, 5, 2) || t[7] != '-' ||
      !digits_at(t, 8, 2) || (t[10] != 'T' && t[10] != ' ') || !digits_at(t, 11, 2) || t[13] != ':' ||
      !digits_at(t, 14, 2) || t[16] != ':' || !digits_at(t, 17, 2))
    return std::nullopt;
  std::size_t p = 19;
  std::string fraction;
  if (t[p] == '.') {
    ++p;
    while (p < t.size() && t[p] >= '0' && t[p] <= '9') fraction += t[p++];
    if (fraction.empty()) return std::nullopt;
  }
  std::string zone;
  const std::string_view rest = t.substr(p);
  if (rest == "Z")
    zone = "+0000";
  else if (rest.size() == 6 && (rest[0] == '+' || rest[0] == '-') && digits_at(rest, 1, 2) && rest[3] == ':' &&
           digits_at(rest, 4, 2))
    zone = fmt::format("{}{}{}", rest[0], rest.substr(1, 2), rest.substr(4, 2));
  else
    return std::nullopt;
  return fmt::format("{}/{}/{} {}{}{} {}", t.substr(0, 4), t.substr(5, 2), t.substr(8, 2), t.substr(11, 8),
                     fraction.empty() ? "" : ".", fraction, zone);
}

}  // namespace

std::string sanitize_value(std::string_view text, std::size_t max_chars) {
  std::string out;
  for (char c : text) {
    char v = (c >= 0x20 && c < 0x7f) ? c : (c == '\n' || c == '\t' || c == '\r') ? ' ' : '?';
    if (v == '$' && !out.empty() && out.back() == '$') v = '?';  // never "$$"
    out += v;
  }
  const auto b = out.find_first_not_of(' ');
  if (b == std::string::npos) return {};
  out = out.substr(b, out.find_last_not_of(' ') - b + 1);
  if (out.size() > max_chars) out.resize(max_chars);
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

void append_private_fields(std::string& out, const Spectrum& s) {
  for (const auto& [key, value] : metadata_to_fields(s)) {
    if (!plain_key(key)) {
      wrap_json(out, fmt::format("##{}=", k_private_prefix), json_text(nlohmann::json::array({key, value})));
      continue;
    }
    const std::string head = fmt::format("##{} {}=", k_private_prefix, key);
    if (plain_text(value) && head.size() + value.size() <= k_max_line) {
      out += head;
      out += value;
      out += '\n';
    } else {
      wrap_json(out, head, json_text(nlohmann::json(value)));
    }
  }
}

Result<std::optional<Field>> decode_private_field(const Ldr& ldr, std::string_view what) {
  const std::string_view label = ldr.label;
  if (label.size() < k_private_prefix.size() ||
      normalise_label(label.substr(0, k_private_prefix.size())) != normalise_label(k_private_prefix))
    return std::optional<Field>{};
  const std::string_view rest = label.substr(k_private_prefix.size());
  const bool pair_form = rest.find_first_not_of(" \t") == std::string_view::npos;
  if (!pair_form && rest.front() != ' ' && rest.front() != '\t') return std::optional<Field>{};  // ##$RAMANBENCHX
  std::string value = ldr.value();
  const bool json_value = pair_form || value.starts_with('"');
  if (!json_value) {
    const auto b = rest.find_first_not_of(" \t");
    return std::optional<Field>{Field{std::string(rest.substr(b)), std::move(value)}};
  }
  std::string joined;  // the writer wrapped the JSON text: join its lines again
  for (const TextLine& l : ldr.lines) joined += l.text;
  const auto j = nlohmann::json::parse(joined, nullptr, /*allow_exceptions=*/false);
  if (pair_form) {
    if (!j.is_array() || j.size() != 2 || !j[0].is_string() || !j[1].is_string())
      return fail(Errc::parse_error, fmt::format("{}:{}: ##{}= must hold a JSON array [\"key\", \"value\"]", what,
                                                 ldr.line, k_private_prefix));
    return std::optional<Field>{Field{j[0].get<std::string>(), j[1].get<std::string>()}};
  }
  if (!j.is_string())
    return fail(Errc::parse_error, fmt::format("{}:{}: ##{}=: a value starting with '\"' must be a JSON string", what,
                                               ldr.line, sanitize_value(label, 40)));
  const auto b = rest.find_first_not_of(" \t");
  return std::optional<Field>{Field{std::string(rest.substr(b)), j.get<std::string>()}};
}

void append_standard_metadata(std::string& out, const Spectrum& s) {
  const Metadata& m = s.meta;
  append_label(out, "ORIGIN",
               extra_or(s, "jcamp.ORIGIN", m.software_version.empty() ? "RamanBench" : m.software_version));
  append_label(out, "OWNER", extra_or(s, "jcamp.OWNER", ""));
  if (const auto d = long_date(m.timestamp_utc))
    append_label(out, "LONGDATE", *d);
  else if (m.extra.contains("jcamp.LONGDATE"))
    append_label(out, "LONGDATE", m.extra.at("jcamp.LONGDATE"));
  if (!m.sample.empty()) append_label(out, "SAMPLE DESCRIPTION", m.sample);
  if (!m.instrument_model.empty() || !m.instrument_serial.empty()) {
    std::string system = m.instrument_model;
    if (!m.instrument_serial.empty()) system += (system.empty() ? "serial " : " serial ") + m.instrument_serial;
    append_label(out, "SPECTROMETER/DATA SYSTEM", system);
  }
  if (!m.processing.empty()) {
    std::string p;
    for (const auto& stage : m.processing) p += (p.empty() ? "" : "; ") + stage;
    append_label(out, "DATA PROCESSING", p);
  }
}

void apply_foreign_label(Spectrum& s, const Ldr& ldr) {
  Metadata& m = s.meta;
  const std::string value = ldr.value();
  if (ldr.key == "TITLE") {
    m.title = value;
  } else if (ldr.key == "SAMPLEDESCRIPTION") {
    m.sample = value;
  } else if (ldr.key == "SPECTROMETERDATASYSTEM") {
    m.instrument_model = value;
  } else if (ldr.key == "DATAPROCESSING") {
    std::size_t start = 0;
    while (start <= value.size()) {
      const auto nl = value.find('\n', start);
      const std::string line = value.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
      if (line.find_first_not_of(" \t") != std::string::npos) m.processing.push_back(line);
      if (nl == std::string::npos) break;
      start = nl + 1;
    }
  } else {
    // A label given twice keeps both values, one per line (no empty lines: values are trimmed
    // when read back).
    std::string& slot = m.extra["jcamp." + canonical_label(ldr.label)];
    if (!value.empty()) slot += (slot.empty() ? "" : "\n") + value;
  }
}

}  // namespace ramanbench::spectra::jcamp
