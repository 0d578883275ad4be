// Telling a CSV's dialect from its first lines (csv_dialect.hpp). Only the header and the
// first data row are looked at: a log's dialect does not change halfway down.
#include "core/csv_dialect.hpp"

#include <array>
#include <charconv>
#include <vector>

#include "core/error.hpp"
#include "core/text_lines.hpp"

namespace magnav {

namespace {

using text::is_blank_or_comment;
using text::is_space;
using text::Line;
using text::LineScanner;
using text::trim;

bool is_comment(std::string_view line) {
  const std::string_view t = trim(line);
  return !t.empty() && t.front() == '#';
}

// The header comment's names: the line after its '#' (and any more '#' or spaces).
std::string_view comment_body(std::string_view line) {
  std::string_view t = trim(line);
  while (!t.empty() && (t.front() == '#' || is_space(t.front()))) t.remove_prefix(1);
  return t;
}

std::vector<std::string_view> split(std::string_view line, CsvDelimiter d) {
  std::vector<std::string_view> fields;
  if (d == CsvDelimiter::whitespace) return text::whitespace_fields(line);
  const char sep = d == CsvDelimiter::comma ? ',' : d == CsvDelimiter::semicolon ? ';' : '\t';
  for (std::size_t from = 0;;) {
    const std::size_t at = line.find(sep, from);
    fields.push_back(trim(line.substr(from, at == std::string_view::npos ? std::string_view::npos : at - from)));
    if (at == std::string_view::npos) return fields;
    from = at + 1;
  }
}

// A cell a data row may hold: a number (with a decimal comma where allowed), or the
// empty or NaN cell of a value not logged.
bool is_number_cell(std::string_view f, bool decimal_comma) {
  if (f.empty()) return true;
  std::string s(f);
  if (decimal_comma) {
    for (char& c : s) c = c == ',' ? '.' : c;
  }
  const char* b = s.data() + (s.front() == '+' ? 1 : 0);
  double v = 0.0;
  const auto r = std::from_chars(b, s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool all_numbers(const std::vector<std::string_view>& fields, bool decimal_comma) {
  for (std::string_view f : fields) {
    if (!is_number_cell(f, decimal_comma)) return false;
  }
  return true;
}

constexpr std::array<CsvDelimiter, 4> kDelimiters = {CsvDelimiter::comma, CsvDelimiter::semicolon, CsvDelimiter::tab,
                                                     CsvDelimiter::whitespace};

// The delimiter of a header and its first row (either may be absent): the first that splits
// the header into more than one field and the row into as many.
CsvDelimiter delimiter_of(std::string_view header, const std::optional<std::string_view>& row) {
  for (CsvDelimiter d : kDelimiters) {
    const std::size_t n = split(header, d).size();
    if (n > 1 && (!row || split(*row, d).size() == n)) return d;
  }
  return CsvDelimiter::comma;
}

// The delimiter under which a row is numbers only (more than one of them), if any.
std::optional<CsvDelimiter> numeric_delimiter_of(std::string_view row) {
  for (CsvDelimiter d : kDelimiters) {
    const std::vector<std::string_view> f = split(row, d);
    if (f.size() > 1 && all_numbers(f, d != CsvDelimiter::comma)) return d;
  }
  return std::nullopt;
}

bool has_comma_in_cells(const std::vector<std::string_view>& fields) {
  for (std::string_view f : fields) {
    if (f.find(',') != std::string_view::npos) return true;
  }
  return false;
}

}  // namespace

std::string_view csv_delimiter_name(CsvDelimiter d) {
  switch (d) {
    case CsvDelimiter::comma:
      return "comma";
    case CsvDelimiter::semicolon:
      return "semicolon";
    case CsvDelimiter::tab:
      return "tab";
    case CsvDelimiter::whitespace:
      return "whitespace";
  }
  return "comma";
}

CsvLayout sniff_csv_layout(std::string_view text, const std::string& source) {
  CsvLayout layout;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") layout.bom_bytes = 3;
  LineScanner lines(text, layout.bom_bytes);
  std::optional<Line> last_comment, first, second;
  while (auto l = lines.next()) {
    if (trim(l->text).empty()) continue;
    if (is_comment(l->text)) {
      if (!first) last_comment = l;
      continue;
    }
    if (!first) {
      first = l;
      layout.body_begin = lines.position();
      continue;
    }
    second = l;
    break;
  }
  if (!first) throw InputError(source + ": empty file (no header line)");
  const std::optional<CsvDelimiter> numeric = numeric_delimiter_of(first->text);
  const Line* header = &*first;
  std::string_view names = first->text;
  std::optional<std::string_view> row = second ? std::optional(second->text) : std::nullopt;
  if (numeric) {
    // The first row is numbers: its names are the comment line above it, if one names as many.
    if (!last_comment) {
      throw InputError(source + ":" + std::to_string(first->number) +
                       ": the first line is numbers, not column names: add a header line such as t_s,x_mm,y_mm");
    }
    names = comment_body(last_comment->text);
    row = first->text;
    const std::size_t want = split(first->text, *numeric).size(), got = split(names, *numeric).size();
    if (got != want) {
      throw InputError(source + ":" + std::to_string(last_comment->number) + ": the comment line above the first row " +
                       "names " + std::to_string(got) + " columns, the row (line " + std::to_string(first->number) +
                       ") has " + std::to_string(want) + ": add a header line that names each");
    }
    header = &*last_comment;
    layout.header_is_comment = true;
    layout.body_begin = header->end < text.size() ? text.find('\n', header->end) + 1 : text.size();
    if (layout.body_begin == 0) layout.body_begin = text.size();
    layout.delimiter = *numeric;
  } else {
    layout.delimiter = delimiter_of(names, row);
  }
  layout.header_begin = header->begin;
  layout.header_end = header->end;
  layout.header_line = header->number;
  if (layout.delimiter != CsvDelimiter::comma && row)
    layout.decimal_comma = has_comma_in_cells(split(*row, layout.delimiter));
  return layout;
}

std::string_view csv_header_text(std::string_view text, const CsvLayout& layout) {
  const std::string_view line = text.substr(layout.header_begin, layout.header_end - layout.header_begin);
  return layout.header_is_comment ? comment_body(line) : line;
}

std::string to_plain_csv(std::string_view text, const CsvLayout& layout) {
  std::string out;
  out.reserve(text.size());
  LineScanner lines(text, layout.bom_bytes);
  while (auto l = lines.next()) {
    std::string_view line = l->text;
    const bool header = l->begin == layout.header_begin;
    if (header && layout.header_is_comment) line = comment_body(line);
    if (!header && is_blank_or_comment(line)) {
      out.append(line);
    } else {
      // Byte by byte (no fields gathered): the delimiter becomes a comma, a decimal comma a
      // point, and a run of whitespace between fields one comma.
      const bool decimal = layout.decimal_comma && !header;
      const char sep = layout.delimiter == CsvDelimiter::semicolon ? ';' : '\t';
      bool gap = false, any = false;
      for (const char c : line) {
        if (layout.delimiter == CsvDelimiter::whitespace) {
          if (is_space(c)) {
            gap = any;
            continue;
          }
          if (gap) out.push_back(',');
          gap = false, any = true;
          out.push_back(decimal && c == ',' ? '.' : c);
        } else {
          out.push_back(c == sep ? ',' : decimal && c == ',' ? '.' : c);
        }
      }
    }
    out.push_back('\n');
  }
  return out;
}

}  // namespace magnav
