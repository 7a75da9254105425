// ASDF, the ASCII squeezed difference form of JCAMP-DX data (McDonald & Wilks 1988, sec. 5):
// AFFN numbers, PAC (a sign separates values), SQZ (the first digit and its sign become
// @A-I / a-i), DIF (differences, %J-R / j-r) and DUP (repeat counts, S-Z / s), mixed freely
// on a line. The first character of each value says which form it is in.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "jcamp_detail.hpp"

namespace ramanbench::spectra::jcamp {
namespace {

enum class Form { affn, sqz, dif, dup };

std::string_view form_name(Form f) {
  switch (f) {
    case Form::affn: return "AFFN";
    case Form::sqz: return "SQZ";
    case Form::dif: return "DIF";
    case Form::dup: return "DUP";
  }
  return "?";
}

struct Token {
  Form form = Form::affn;
  double value = 0;  // the number (the repeat count for DUP)
  int decimals = 0;  // its resolution is 10^-decimals
};

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Reads the values of one data line, one at a time.
class Lexer {
 public:
  Lexer(std::string_view text, std::size_t line, std::string_view what) : text_(text), line_(line), what_(what) {}

  // nullopt at the end of the line.
  Result<std::optional<Token>> next() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == ',')) ++pos_;
    if (pos_ >= text_.size()) return std::optional<Token>{};
    const char c = text_[pos_];
    if (is_digit(c) || c == '.' || c == '+' || c == '-') return affn();
    if (c == '@') return pseudo(Form::sqz, '0', false);
    if (c >= 'A' && c <= 'I') return pseudo(Form::sqz, static_cast<char>('1' + (c - 'A')), false);
    if (c >= 'a' && c <= 'i') return pseudo(Form::sqz, static_cast<char>('1' + (c - 'a')), true);
    if (c == '%') return pseudo(Form::dif, '0', false);
    if (c >= 'J' && c <= 'R') return pseudo(Form::dif, static_cast<char>('1' + (c - 'J')), false);
    if (c >= 'j' && c <= 'r') return pseudo(Form::dif, static_cast<char>('1' + (c - 'j')), true);
    if (c >= 'S' && c <= 'Z') return pseudo(Form::dup, static_cast<char>('1' + (c - 'S')), false);
    if (c == 's') return pseudo(Form::dup, '9', false);
    if (c == '?') return error("'?' (a missing value) is not supported: every point needs a finite value");
    if (static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f)
      return error(fmt::format("unexpected character '{}' in the data", c));
    return error(fmt::format("unexpected byte 0x{:02x} in the data", static_cast<unsigned char>(c)));
  }

 private:
  tl::unexpected<Error> error(std::string_view message) const {
    return fail(Errc::parse_error, fmt::format("{}:{}: column {}: {}", what_, line_, pos_ + 1, message));
  }

  // Digits with at most one '.', appended to `out`; returns the count after the point.
  int digits(std::string& out, bool allow_point) {
    int after_point = -1;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (is_digit(c)) {
        out += c;
        if (after_point >= 0) ++after_point;
      } else if (c == '.' && allow_point && after_point < 0) {
        out += c;
        after_point = 0;
      } else {
        break;
      }
      ++pos_;
    }
    return std::max(after_point, 0);
  }

  Result<std::optional<Token>> finish(Form form, const std::string& number, int decimals) {
    double v = 0;
    const auto r = std::from_chars(number.data(), number.data() + number.size(), v);
    if (r.ec != std::errc() || r.ptr != number.data() + number.size() || !std::isfinite(v))
      return error(fmt::format("'{}' is not a finite number", number));
    return Token{form, v, decimals};
  }

  Result<std::optional<Token>> affn() {
    std::string number;
    if (text_[pos_] == '+' || text_[pos_] == '-') {
      if (text_[pos_] == '-') number += '-';
      ++pos_;
    }
    const std::size_t mantissa_start = number.size();
    int decimals = digits(number, true);
    if (number.find_first_of("0123456789", mantissa_start) == std::string::npos)
      return error("a sign or '.' without digits");
    // "E" (or "e") then a sign and a digit is an exponent; otherwise it is an SQZ pseudo-digit.
    if (pos_ + 2 < text_.size() && (text_[pos_] == 'E' || text_[pos_] == 'e') &&
        (text_[pos_ + 1] == '+' || text_[pos_ + 1] == '-') && is_digit(text_[pos_ + 2])) {
      const bool negative_exponent = text_[pos_ + 1] == '-';
      pos_ += 2;
      std::string exp_digits;
      digits(exp_digits, false);
      int exponent = 0;
      const auto r = std::from_chars(exp_digits.data(), exp_digits.data() + exp_digits.size(), exponent);
      if (r.ec != std::errc() || exp_digits.size() > 4) return error("exponent out of range");
      number += negative_exponent ? "e-" : "e+";
      number += exp_digits;
      decimals += negative_exponent ? exponent : -exponent;
    }
    return finish(Form::affn, number, decimals);
  }

  Result<std::optional<Token>> pseudo(Form form, char first_digit, bool negative) {
    ++pos_;
    std::string number = negative ? "-" : "";
    number += first_digit;
    const int decimals = digits(number, form != Form::dup);
    if (form == Form::dup && pos_ < text_.size() && text_[pos_] == '.')
      return error("a DUP count must be a whole number");
    return finish(form, number, decimals);
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_;
  std::string_view what_;
};

// State carried from one ordinate to the next, across lines.
struct Decoder {
  XppData out;
  std::size_t max_points = 0;
  bool have_last = false;
  double last = 0;           // the last ordinate decoded
  double last_dif = 0;       // the last difference applied
  bool dif_pending = false;  // the previous line ended on a DIF: its last ordinate comes again
  int max_decimals = 0;
  double dif_sum_abs = 0;  // |differences| added since the last absolute value (rounding bound)

  [[nodiscard]] double checkpoint_tolerance() const {
    // Half a unit of the finest written digit, plus what double rounding can have added over
    // the run of differences: a real mismatch is at least one unit.
    return 0.5 * std::pow(10.0, -max_decimals) + 4 * std::numeric_limits<double>::epsilon() * dif_sum_abs;
  }
};

}  // namespace

Result<XppData> decode_xppyy(std::span<const TextLine> lines, std::string_view what, std::size_t max_points) {
  Decoder d;
  d.max_points = max_points;
  auto push = [&](double v, std::size_t line) -> Result<void> {
    if (d.out.y_file.size() >= d.max_points)
      return fail(Errc::parse_error, fmt::format("{}:{}: more than {} ordinates", what, line, d.max_points));
    if (!std::isfinite(v))
      return fail(Errc::parse_error, fmt::format("{}:{}: the differences overflow (not finite)", what, line));
    d.out.y_file.push_back(v);
    d.last = v;
    d.have_last = true;
    return {};
  };
  for (const TextLine& tl : lines) {
    Lexer lex(tl.text, tl.number, what);
    auto x = lex.next();
    if (!x) return tl::unexpected(x.error());
    if (!*x) continue;  // blank line
    if ((*x)->form != Form::affn)
      return fail(Errc::parse_error, fmt::format("{}:{}: a data line must start with its X value in AFFN, not {}", what,
                                                 tl.number, form_name((*x)->form)));
    XLineStart start{tl.number, (*x)->value, std::pow(10.0, -(*x)->decimals),
                     d.dif_pending ? d.out.y_file.size() - 1 : d.out.y_file.size()};
    d.out.line_starts.push_back(start);
    bool first = true;
    bool prev_dup = false;
    bool prev_checkpoint = false;
    std::optional<Form> prev_form;  // form of the last value on this line that set an ordinate
    for (;;) {
      auto t = lex.next();
      if (!t) return tl::unexpected(t.error());
      if (!*t) break;
      const Token tok = **t;
      if (tok.form != Form::dup) d.max_decimals = std::max(d.max_decimals, tok.decimals);
      if (first && d.dif_pending) {
        first = false;
        if (tok.form == Form::dif || tok.form == Form::dup)
          return fail(Errc::parse_error,
                      fmt::format("{}:{}: the previous line ended on a DIF value, so this line must repeat its "
                                  "last Y as an absolute value (Y checkpoint), not start with {}",
                                  what, tl.number, form_name(tok.form)));
        if (std::abs(tok.value - d.last) > d.checkpoint_tolerance())
          return fail(Errc::parse_error,
                      fmt::format("{}:{}: Y checkpoint mismatch: the line starts with Y={} but the previous line "
                                  "ended at Y={}",
                                  what, tl.number, tok.value, d.last));
        // Go on from the written value: it is exact, the running sum may carry rounding.
        d.out.y_file.back() = tok.value;
        d.last = tok.value;
        d.dif_sum_abs = 0;
        d.dif_pending = false;
        prev_checkpoint = true;
        prev_form = Form::affn;
        continue;
      }
      first = false;
      if (tok.form == Form::affn || tok.form == Form::sqz) {
        if (auto r = push(tok.value, tl.number); !r) return tl::unexpected(r.error());
        d.dif_sum_abs = 0;
        prev_form = Form::affn;
      } else if (tok.form == Form::dif) {
        if (!d.have_last)
          return fail(Errc::parse_error,
                      fmt::format("{}:{}: a DIF value needs an ordinate before it", what, tl.number));
        d.last_dif = tok.value;
        d.dif_sum_abs += std::abs(tok.value);
        if (auto r = push(d.last + tok.value, tl.number); !r) return tl::unexpected(r.error());
        prev_form = Form::dif;
      } else {  // DUP: the previous value (or difference) occurs `count` times in all
        if (!prev_form || prev_dup || prev_checkpoint)
          return fail(Errc::parse_error,
                      fmt::format("{}:{}: a DUP count must follow a value on the same line{}", what, tl.number,
                                  prev_dup          ? " (not another DUP count)"
                                  : prev_checkpoint ? " (not the Y checkpoint)"
                                                    : ""));
        const double count = tok.value;
        if (count < 1 || count - 1 > static_cast<double>(d.max_points - d.out.y_file.size()))
          return fail(Errc::parse_error, fmt::format("{}:{}: DUP count {} is out of range", what, tl.number, count));
        for (std::size_t k = 1; k < static_cast<std::size_t>(count); ++k) {
          const double v = *prev_form == Form::dif ? d.last + d.last_dif : d.last;
          if (*prev_form == Form::dif) d.dif_sum_abs += std::abs(d.last_dif);
          if (auto r = push(v, tl.number); !r) return tl::unexpected(r.error());
        }
      }
      prev_dup = tok.form == Form::dup;
      prev_checkpoint = false;
    }
    if (prev_form) d.dif_pending = *prev_form == Form::dif && !prev_checkpoint;
  }
  return std::move(d.out);
}

Result<AffnTable> decode_affn_table(std::span<const TextLine> lines, std::string_view what, std::size_t max_values) {
  AffnTable table;
  for (const TextLine& tl : lines) {
    std::string_view rest = tl.text;
    while (!rest.empty()) {
      const auto b = rest.find_first_not_of(" \t,;");
      if (b == std::string_view::npos) break;
      rest.remove_prefix(b);
      const auto e = rest.find_first_of(" \t,;");
      const std::string_view tok = rest.substr(0, e);
      rest.remove_prefix(e == std::string_view::npos ? rest.size() : e);
      const auto v = parse_double(tok);
      if (!v)
        return fail(Errc::parse_error,
                    fmt::format("{}:{}: '{}' is not a finite number", what, tl.number, sanitize_value(tok, 40)));
      if (table.values.size() >= max_values)
        return fail(Errc::parse_error, fmt::format("{}:{}: more than {} values", what, tl.number, max_values));
      table.values.push_back(*v);
      table.lines.push_back(tl.number);
    }
  }
  return table;
}

}  // namespace ramanbench::spectra::jcamp
