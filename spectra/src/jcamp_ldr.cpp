// JCAMP-DX structure: lines -> labelled data records (LDRs) -> blocks, including LINK blocks
// with nested blocks. Comments (`$$` to the end of the line) are removed here, so every later
// stage sees only data.
#include <algorithm>
#include <cctype>
#include <fmt/format.h>

#include "jcamp_detail.hpp"
#include "ramanbench/base/text.hpp"

namespace ramanbench::spectra::jcamp {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim_blanks(std::string_view s) { return base::trim(s, base::k_blanks); }

// Splits on \n, \r\n and a lone \r; strips comments and trailing blanks.
std::vector<TextLine> split_lines(std::string_view text) {
  std::vector<TextLine> lines;
  std::size_t number = 1;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && text[i] != '\n' && text[i] != '\r') continue;
    if (i == text.size() && start == i && !lines.empty()) break;  // the final line break ends no line
    std::string_view line = text.substr(start, i - start);
    if (const auto c = line.find("$$"); c != std::string_view::npos) line = line.substr(0, c);
    while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);
    lines.push_back({number++, line});
    if (i + 1 < text.size() && text[i] == '\r' && text[i + 1] == '\n') ++i;
    start = i + 1;
  }
  return lines;
}

bool starts_ldr(std::string_view line) { return trim_blanks(line).starts_with("##"); }

Result<std::vector<Ldr>> split_ldrs(std::span<const TextLine> lines, std::string_view what) {
  std::vector<Ldr> ldrs;
  for (const TextLine& tl : lines) {
    if (!starts_ldr(tl.text)) {
      if (!ldrs.empty()) {
        ldrs.back().lines.push_back(tl);
      } else if (!trim_blanks(tl.text).empty()) {
        return fail(Errc::parse_error,
                    fmt::format("{}:{}: text before the first ##TITLE= (not a JCAMP-DX file?)", what, tl.number));
      }
      continue;
    }
    const std::string_view body = trim_blanks(tl.text).substr(2);
    const auto eq = body.find('=');
    if (eq == std::string_view::npos)
      return fail(Errc::parse_error,
                  fmt::format("{}:{}: label '##{}' has no '='", what, tl.number, sanitize_value(body, 40)));
    Ldr ldr;
    ldr.label = std::string(trim_blanks(body.substr(0, eq)));
    ldr.key = normalise_label(ldr.label);
    ldr.line = tl.number;
    std::string_view first = body.substr(eq + 1);
    while (!first.empty() && is_blank(first.front())) first.remove_prefix(1);
    ldr.lines.push_back({tl.number, first});
    ldrs.push_back(std::move(ldr));
  }
  return ldrs;
}

bool all_blank(std::span<const TextLine> lines) {
  return std::all_of(lines.begin(), lines.end(), [](const TextLine& l) { return trim_blanks(l.text).empty(); });
}

}  // namespace

std::string Ldr::value() const {
  std::string v;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i > 0) v += '\n';
    v += lines[i].text;
  }
  const auto b = v.find_first_not_of(" \t\n");
  if (b == std::string::npos) return {};
  const auto e = v.find_last_not_of(" \t\n");
  return v.substr(b, e - b + 1);
}

std::string normalise_label(std::string_view label) {
  std::string key;
  key.reserve(label.size());
  for (char c : label) {
    if (is_blank(c) || c == '-' || c == '/' || c == '_') continue;
    key += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return key;
}

Result<std::vector<Block>> split_blocks(std::string_view text, std::string_view what) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // UTF-8 byte order mark
  while (!text.empty() && (text.back() == '\x1a' || text.back() == '\0')) text.remove_suffix(1);  // DOS EOF
  const std::vector<TextLine> lines = split_lines(text);
  auto ldrs = split_ldrs(lines, what);
  if (!ldrs) return tl::unexpected(ldrs.error());
  if (ldrs->empty())
    return fail(Errc::parse_error, fmt::format("{}:1: no JCAMP-DX block (a block starts with ##TITLE=)", what));

  std::vector<Block> done;
  std::vector<Block> open;  // innermost last
  for (Ldr& ldr : *ldrs) {
    if (ldr.key == "TITLE") {
      if (!open.empty()) ++open.back().nested_blocks;
      Block b;
      b.title_line = ldr.line;
      b.ldrs.push_back(std::move(ldr));
      open.push_back(std::move(b));
    } else if (ldr.key == "END") {
      if (open.empty())
        return fail(Errc::parse_error, fmt::format("{}:{}: ##END= without an open block", what, ldr.line));
      if (!all_blank(ldr.lines)) {
        const auto stray = std::find_if(ldr.lines.begin(), ldr.lines.end(),
                                        [](const TextLine& l) { return !trim_blanks(l.text).empty(); });
        return fail(Errc::parse_error,
                    fmt::format("{}:{}: unexpected text after ##END= (missing ##TITLE=?)", what, stray->number));
      }
      Block b = std::move(open.back());
      open.pop_back();
      b.end_line = ldr.line;
      done.push_back(std::move(b));
    } else {
      if (open.empty())
        return fail(Errc::parse_error, fmt::format("{}:{}: ##{}= outside a block (a block starts with ##TITLE=)", what,
                                                   ldr.line, sanitize_value(ldr.label, 40)));
      open.back().ldrs.push_back(std::move(ldr));
    }
  }
  if (!open.empty()) {
    const Block& b = open.back();
    return fail(Errc::parse_error,
                fmt::format("{}:{}: the file ends inside the block '{}' opened at line {}: ##END= is missing "
                            "(truncated file?)",
                            what, lines.empty() ? 1 : lines.back().number, sanitize_value(b.ldrs.front().value(), 40),
                            b.title_line));
  }
  std::sort(done.begin(), done.end(), [](const Block& a, const Block& b) { return a.title_line < b.title_line; });
  return done;
}

}  // namespace ramanbench::spectra::jcamp
