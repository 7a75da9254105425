// Escaping of RamanBench CSV header lines: plain where possible, JSON-quoted where needed.
#include "csv_header.hpp"

#include <fmt/format.h>

#include "text_syntax.hpp"

namespace ramanbench::spectra::csv {
namespace {

bool is_control(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }

bool needs_quotes(std::string_view s, bool is_key) {
  if (s.empty()) return is_key;
  if (s.front() == '"' || text::trim(s).size() != s.size()) return true;
  for (char c : s)
    if (is_control(c) || (is_key && c == ':')) return true;
  return false;
}

// JSON string escapes for ASCII controls only: other bytes (UTF-8 or not) pass through, so
// the writer never fails on text a device or file handed us.
void append_quoted(std::string& out, std::string_view s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (is_control(c))
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
          out += c;
    }
  }
  out += '"';
}

void append_utf8(std::string& out, unsigned cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Decodes a quoted string starting at s[0] == '"'; returns the index after the closing
// quote, or npos when the string is malformed.
std::size_t read_quoted(std::string_view s, std::string& out) {
  out.clear();
  for (std::size_t i = 1; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '"') return i + 1;
    if (c != '\\') {
      out += c;
      continue;
    }
    if (++i >= s.size()) return std::string_view::npos;
    switch (s[i]) {
      case '"': out += '"'; break;
      case '\\': out += '\\'; break;
      case '/': out += '/'; break;
      case 'b': out += '\b'; break;
      case 'f': out += '\f'; break;
      case 'n': out += '\n'; break;
      case 'r': out += '\r'; break;
      case 't': out += '\t'; break;
      case 'u': {
        if (i + 4 >= s.size()) return std::string_view::npos;
        unsigned cp = 0;
        for (std::size_t k = 1; k <= 4; ++k) {
          const char h = s[i + k];
          cp <<= 4;
          if (h >= '0' && h <= '9')
            cp |= static_cast<unsigned>(h - '0');
          else if (h >= 'a' && h <= 'f')
            cp |= static_cast<unsigned>(h - 'a' + 10);
          else if (h >= 'A' && h <= 'F')
            cp |= static_cast<unsigned>(h - 'A' + 10);
          else
            return std::string_view::npos;
        }
        append_utf8(out, cp);
        i += 4;
        break;
      }
      default: return std::string_view::npos;
    }
  }
  return std::string_view::npos;
}

}  // namespace

std::string header_line(std::string_view key, std::string_view value) {
  std::string out = "# ";
  if (needs_quotes(key, true))
    append_quoted(out, key);
  else
    out += key;
  out += ':';
  if (value.empty()) return out;
  out += ' ';
  if (needs_quotes(value, false))
    append_quoted(out, value);
  else
    out += value;
  return out;
}

HeaderParse parse_header_body(std::string_view body, Field& field) {
  // Exactly one '#' was removed by the caller; the writer puts one blank after it.
  if (body.starts_with(' ')) body.remove_prefix(1);
  std::string_view rest;
  if (body.starts_with('"')) {
    const std::size_t end = read_quoted(body, field.first);
    if (end == std::string_view::npos) return HeaderParse::malformed;
    rest = text::trim(body.substr(end));
    if (!rest.starts_with(':')) return HeaderParse::malformed;
  } else {
    const std::size_t colon = body.find(':');
    if (colon == std::string_view::npos) return HeaderParse::not_a_field;
    field.first = text::trim(body.substr(0, colon));
    rest = body.substr(colon);
  }
  const std::string_view value = text::trim(rest.substr(1));
  if (value.starts_with('"')) {
    const std::size_t end = read_quoted(value, field.second);
    if (end != value.size()) return HeaderParse::malformed;
  } else {
    field.second = value;
  }
  return HeaderParse::field;
}

}  // namespace ramanbench::spectra::csv
