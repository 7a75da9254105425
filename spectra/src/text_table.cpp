// Lines -> header fields, column names and numeric columns. One pass, a small state machine:
// header lines until the first row that starts with a number, then a data block in which
// every non-comment line must be a complete numeric row, then an optional trailer the flavour
// recognises. Header lines are interpreted only once the data block's delimiter is known.
#include "text_table.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace ramanbench::spectra::text {
namespace {

struct PendingLine {
  enum class Kind { field, comment, raw };
  Kind kind = Kind::raw;
  std::size_t line = 0;
  std::string_view text;  // comment body or raw line
  Field field;            // Kind::field
};

class TableParser {
 public:
  explicit TableParser(std::string_view what) : what_(what) {}

  Result<TableParse> run(std::string_view text) {
    if (text.starts_with("\xFF\xFE") || text.starts_with("\xFE\xFF"))
      return error(1, "UTF-16 text is not supported; save the file as UTF-8");
    const std::vector<Line> lines = split_lines(text);
    auto flavour = detect_flavour(lines, what_);
    if (!flavour) return tl::unexpected(flavour.error());
    out_.flavour = *flavour;
    bool any_text = false;
    for (const Line& line : lines) {
      const std::string_view t = trim(line.text);
      any_text = any_text || !t.empty();
      Result<void> r;
      switch (state_) {
        case State::header: r = header_line(line, t); break;
        case State::data: r = data_line(line, t); break;
        case State::trailer: r = trailer_line(line, t); break;
        case State::ended:
          if (!t.empty()) r = error(line.number, fmt::format("text after the end marker: '{}'", excerpt(t)));
          break;
      }
      if (!r) return tl::unexpected(r.error());
    }
    if (!any_text) return error(1, "empty file");
    if (auto r = finish(lines.back().number); !r) return tl::unexpected(r.error());
    return std::move(out_);
  }

 private:
  enum class State { header, data, trailer, ended };

  tl::unexpected<Error> error(std::size_t line, const std::string& message) const {
    return fail(Errc::parse_error, fmt::format("{}:{}: {}", what_, line, message));
  }

  void add_field(Field f, std::size_t line) {
    if (f.first.empty()) return;
    out_.table.header_fields.push_back(std::move(f));
    out_.field_lines.push_back(line);
  }

  Result<void> header_line(const Line& line, std::string_view t) {
    if (t.empty()) return {};
    if (is_comment(t, false)) {
      const std::string_view body = comment_body(t, out_.flavour);
      PendingLine p{PendingLine::Kind::comment, line.number, body, {}};
      switch (split_comment_field(out_.flavour, body, p.field)) {
        case CommentField::field: p.kind = PendingLine::Kind::field; break;
        case CommentField::not_a_field: break;
        case CommentField::malformed: return error(line.number, "malformed quoted text in a header line");
      }
      pending_.push_back(std::move(p));
      return {};
    }
    if (!starts_with_number(t)) {
      pending_.push_back({PendingLine::Kind::raw, line.number, t, {}});
      return {};
    }
    return start_data(line, t);
  }

  // The names of a header line split with `d`, when they are as many as the columns and none
  // is a number.
  bool column_names_of(const PendingLine& p, Delimiter d, std::size_t columns,
                       std::vector<std::string_view>& names) const {
    split_cells(p.text, d, names);
    bool ok = names.size() == columns;
    bool any_name = false;
    for (auto& n : names) {
      // LabSpec and numpy write the name row as a comment: "#Wave<TAB>#Intensity".
      if (p.kind == PendingLine::Kind::comment)
        while (n.starts_with('#')) n = trim(n.substr(1));
      double v = 0;
      const CellKind k = parse_cell(n, out_.syntax.decimal_comma, v);
      ok = ok && (k == CellKind::text || k == CellKind::blank);
      any_name = any_name || !n.empty();
    }
    return ok && any_name;
  }

  // The last header line names the columns when it splits into as many cells as the first
  // row and none of them is a number, with the rows' delimiter or another (an "x,y" row above
  // whitespace-separated numbers); every other header line is a key/value pair.
  void resolve_header(std::size_t columns) {
    std::size_t names_at = pending_.size();
    if (!pending_.empty() && pending_.back().kind != PendingLine::Kind::field) {
      const PendingLine& p = pending_.back();
      std::vector<std::string_view> names;
      bool ok = column_names_of(p, out_.syntax.delimiter, columns, names);
      // Another separator only where it cannot be prose: a comma, semicolon or tab between the
      // names, or spaces between them above tab-separated rows.
      for (Delimiter d : {Delimiter::comma, Delimiter::semicolon, Delimiter::tab})
        if (!ok && d != out_.syntax.delimiter) ok = column_names_of(p, d, columns, names);
      if (!ok && out_.syntax.delimiter == Delimiter::tab)
        ok = column_names_of(p, Delimiter::whitespace, columns, names);
      if (ok) {
        names_at = pending_.size() - 1;
        out_.names_line = p.line;
        for (auto n : names) out_.table.column_names.emplace_back(n);
      }
    }
    if (out_.table.column_names.empty()) out_.table.column_names.assign(columns, std::string());
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      if (i == names_at) continue;
      PendingLine& p = pending_[i];
      if (p.kind == PendingLine::Kind::field)
        add_field(std::move(p.field), p.line);
      else if (p.kind == PendingLine::Kind::raw)
        add_field(split_header_line(p.text, out_.syntax.delimiter), p.line);
      // Comment lines that are not key/value pairs are prose for people.
    }
    pending_.clear();
  }

  Result<void> start_data(const Line& line, std::string_view t) {
    out_.syntax = detect_syntax(t);
    split_cells(t, out_.syntax.delimiter, cells_);
    if (cells_.size() < 2)
      return error(line.number,
                   fmt::format("only one column ('{}'); a spectrum needs at least two (x and y)", excerpt(t)));
    columns_ = cells_.size();
    first_row_line_ = line.number;
    resolve_header(columns_);
    out_.table.columns.assign(columns_, {});
    state_ = State::data;
    return data_line(line, t);
  }

  Result<void> data_line(const Line& line, std::string_view t) {
    if (t.empty()) return {};
    if (is_comment(t, out_.syntax.delimiter == Delimiter::semicolon)) {
      const std::string_view body = comment_body(t, out_.flavour);
      if (is_end_marker(out_.flavour, body))
        state_ = State::ended;
      else if (opens_trailer(out_.flavour, t))
        state_ = State::trailer;
      return {};
    }
    if (!starts_with_number(t))
      return error(line.number, fmt::format("'{}' is not a row of numbers, but the data block started on line {}",
                                            excerpt(t), first_row_line_));
    split_cells(t, out_.syntax.delimiter, cells_);
    if (cells_.size() != columns_)
      return error(line.number, fmt::format("row has {} column{}, expected {} as on line {}", cells_.size(),
                                            cells_.size() == 1 ? "" : "s", columns_, first_row_line_));
    for (std::size_t c = 0; c < columns_; ++c) {
      double v = 0;
      switch (parse_cell(cells_[c], out_.syntax.decimal_comma, v)) {
        case CellKind::number: break;
        case CellKind::blank:
          if (!allows_blank_cells(out_.flavour))
            return error(line.number, fmt::format("empty cell in {}", column_label(out_.table, c)));
          v = std::numeric_limits<double>::quiet_NaN();
          break;
        case CellKind::text:
          return error(line.number,
                       fmt::format("'{}' in {} is not a number", excerpt(cells_[c]), column_label(out_.table, c)));
        case CellKind::non_finite:
          return error(line.number, fmt::format("'{}' in {} is not a finite number", excerpt(cells_[c]),
                                                column_label(out_.table, c)));
      }
      out_.table.columns[c].push_back(v);
    }
    out_.table.row_lines.push_back(line.number);
    return {};
  }

  Result<void> trailer_line(const Line& line, std::string_view t) {
    if (t.empty() || is_comment(t, false) || (t.starts_with('[') && t.ends_with(']'))) return {};
    add_field(split_header_line(t, Delimiter::tab), line.number);
    return {};
  }

  Result<void> finish(std::size_t last_line) {
    TextTable& t = out_.table;
    if (state_ == State::header) return error(last_line, "no data rows (expected rows of two or more numbers)");
    if (t.row_lines.size() < 2)
      return error(first_row_line_, "only one data row; a spectrum needs at least two points");
    if (requires_end_marker(out_.flavour) && state_ != State::ended)
      return error(last_line, "the file ends without its \"##END=\" line (truncated?)");
    if (const std::string_view key = declared_rows_key(out_.flavour); !key.empty()) {
      for (std::size_t i = 0; i < t.header_fields.size(); ++i) {
        if (!iequals(t.header_fields[i].first, key)) continue;
        const auto n = parse_count(t.header_fields[i].second);
        if (!n) {
          if (out_.flavour == Flavour::ramanbench)
            return error(out_.field_lines[i], fmt::format("'{}' is not a row count", t.header_fields[i].second));
          break;
        }
        if (static_cast<std::size_t>(*n) != t.row_lines.size())
          return error(out_.field_lines[i], fmt::format("{} says {} rows but the data block has {} (truncated?)", key,
                                                        *n, t.row_lines.size()));
        break;
      }
    }
    t.flavour = flavour_name(out_.flavour, out_.syntax.delimiter);
    return {};
  }

  std::string_view what_;
  TableParse out_;
  State state_ = State::header;
  std::vector<PendingLine> pending_;
  std::vector<std::string_view> cells_;
  std::size_t columns_ = 0;
  std::size_t first_row_line_ = 0;
};

}  // namespace

std::string excerpt(std::string_view text) {
  constexpr std::size_t kMax = 40;
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : text[i];
  }
  if (text.size() > kMax) out += "...";
  return out;
}

std::string column_label(const TextTable& t, std::size_t column) {
  if (column < t.column_names.size() && !t.column_names[column].empty())
    return fmt::format("column {} ('{}')", column + 1, excerpt(t.column_names[column]));
  return fmt::format("column {}", column + 1);
}

Result<TableParse> parse_table(std::string_view text, std::string_view what) { return TableParser(what).run(text); }

}  // namespace ramanbench::spectra::text

namespace ramanbench::spectra {

Result<TextTable> parse_text_table(std::string_view text, std::string_view what) {
  auto parsed = text::parse_table(text, what);
  if (!parsed) return tl::unexpected(parsed.error());
  return std::move(parsed->table);
}

}  // namespace ramanbench::spectra
