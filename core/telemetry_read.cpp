// Reading a telemetry CSV (telemetry.hpp): the header against the contract, then the rows
// straight into their columns, a big log's two halves on two threads.
#include "core/telemetry.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <future>
#include <optional>
#include <stdexcept>

#include "core/csv_dialect.hpp"
#include "core/csv_scan.hpp"
#include "core/error.hpp"
#include "core/file_bytes.hpp"
#include "core/format.hpp"
#include "core/huge_pages.hpp"
#include "core/text_lines.hpp"

namespace magnav {

namespace {

using csv_scan::count_newlines;
using csv_scan::parse_plain_number;
using csv_scan::skip_field;

using text::trim;

const TelemetryUnitVariant* unit_variant(std::string_view name) {
  for (const TelemetryUnitVariant& v : telemetry_unit_variants()) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

bool is_contract_column(std::string_view name) {
  return std::find(kTelemetryColumns.begin(), kTelemetryColumns.end(), name) != kTelemetryColumns.end() ||
         unit_variant(name) != nullptr;
}

// Whether a header name is contract column c, in any unit spelling.
bool names_column(std::string_view name, TelemetryColumn c) {
  const TelemetryUnitVariant* v = unit_variant(name);
  return (v && v->column == c) || telemetry_column_name(c) == name;
}

// Whether the reader parses the column `name` (as it stands after any rename).
bool wanted_column(std::string_view name, const TelemetryReadOptions& o) {
  if (o.columns.empty()) return o.keep_extra_columns || is_contract_column(name);
  for (TelemetryColumn c : o.columns) {
    if (names_column(name, c)) return true;
  }
  return false;
}

bool is_time_column(std::string_view name) { return name == "t_s" || name == "t_ms"; }

// The fields skipped by options.skip_when_present: the header has what stands in for them.
void skip_preferred_against(const TelemetryTable& table, const TelemetryReadOptions& options,
                            std::vector<int>& target) {
  const auto in_header = [&](TelemetryColumn c) {
    for (std::size_t f = 0; f < target.size(); ++f) {
      if (target[f] >= 0 && names_column(table.names[f], c)) return true;
    }
    return false;
  };
  for (const TelemetryReadOptions::Preference& p : options.skip_when_present) {
    if (p.instead.empty() || !std::all_of(p.instead.begin(), p.instead.end(), in_header)) continue;
    if (std::any_of(p.unless.begin(), p.unless.end(), in_header)) continue;
    for (std::size_t f = 0; f < target.size(); ++f) {
      if (target[f] >= 0 && !is_time_column(table.names[f]) && names_column(table.names[f], p.column)) target[f] = -1;
    }
  }
}

// "nan" in any case: how loggers write a value they do not have.
bool is_missing_text(std::string_view raw) {
  if (raw.empty()) return true;
  if (raw.front() == '+' || raw.front() == '-') raw.remove_prefix(1);
  return raw.size() == 3 && (raw[0] | 0x20) == 'n' && (raw[1] | 0x20) == 'a' && (raw[2] | 0x20) == 'n';
}

class CsvParser {
 public:
  // `lines_before`: the number of the line before the text's first (for a part of a file).
  CsvParser(std::string_view text, const std::string& source, std::size_t lines_before = 0)
      : text_(text), source_(source), line_no_(lines_before) {}

  [[noreturn]] void fail(std::size_t line, std::size_t col, const std::string& what) const {
    std::string where = source_ + ":" + std::to_string(line);
    if (col > 0) where += ":" + std::to_string(col);
    throw InputError(where + ": " + what);
  }

  // Next line without its terminator; false at the end of the text.
  bool next_line(std::string_view& line, bool& terminated) {
    if (pos_ >= text_.size()) return false;
    const char* begin = text_.data() + pos_;
    const void* nl = std::memchr(begin, '\n', text_.size() - pos_);
    std::size_t len = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : text_.size() - pos_;
    line = std::string_view(begin, len);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    terminated = nl != nullptr;
    pos_ += len + (nl ? 1 : 0);
    ++line_no_;
    return true;
  }

  std::size_t line_no() const { return line_no_; }
  std::size_t position() const { return pos_; }
  const char* at() const { return text_.data() + pos_; }
  const char* end() const { return text_.data() + text_.size(); }
  // Past a line read without next_line, whose successor starts at `next`.
  void skip_line_to(const char* next) {
    pos_ = static_cast<std::size_t>(next - text_.data());
    ++line_no_;
  }

 private:
  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_no_ = 0;
};

std::optional<double> parse_number(std::string_view field) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  double v = 0.0;
  auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || end != field.data() + field.size() || field.empty()) return std::nullopt;
  return v;
}

// Columns logged in other units become the contract's, converted in place.
void convert_units(TelemetryTable& t, const std::string& source) {
  for (const TelemetryUnitVariant& v : telemetry_unit_variants()) {
    const int i = t.find(v.name);
    if (i < 0) continue;
    const std::string_view contract = telemetry_column_name(v.column);
    if (t.has(contract)) {
      throw InputError(source + ": columns '" + std::string(v.name) + "' and '" + std::string(contract) +
                       "' give the same quantity: keep one");
    }
    t.names[static_cast<std::size_t>(i)] = std::string(contract);
    for (double& x : t.columns[static_cast<std::size_t>(i)]) x *= v.scale;
  }
}

// Which fields of a row are read and into which column: worked out from the header.
struct RowPlan {
  std::size_t n_fields = 0;
  std::size_t t_field = 0;                          // the time's field, n_fields when there is none
  std::vector<int> target;                          // field -> column, or -1 when not kept
  std::vector<char> parsed;                         // whether a field is read at all (char: no bit proxies)
  const std::vector<std::string>* names = nullptr;  // each field's column name, for messages
};

struct RowsParsed {
  std::size_t rows = 0;       // rows written
  std::size_t last_line = 0;  // the number of the body's last line
  double last_t = -INFINITY;  // the time of its last row
};

// Where a body's rows go: each kept column's rows [first, end), the columns sized before
// (two threads fill disjoint ranges of the same columns, by index).
struct RowRange {
  std::size_t first = 0, end = 0;
};

// The row at p when it is plain numbers separated by commas, as many as the plan's fields,
// and ends in a newline: its values in row[] (the fields read), and the next line's start.
// nullptr for anything else, with row[] undefined. `end` is the text's last newline (so
// the numbers need no bound checks): a row ending there is left to the general path.
const char* parse_plain_row(const RowPlan& plan, const char* p, const char* end, double* row) {
  for (std::size_t f = 0; f < plan.n_fields; ++f) {
    if (plan.parsed[f]) {
      p = parse_plain_number<true>(p, end, row[f]);
      if (!p) return nullptr;
    } else {
      p = skip_field(p, end);  // a column nobody reads: only its end
    }
    if (p == end) return nullptr;  // the text's last line: the general path checks it
    const bool last = f + 1 == plan.n_fields;
    if (*p == ',' && !last) {
      ++p;
      continue;
    }
    if (!last) return nullptr;
    if (*p == '\r') ++p;
    return p < end && *p == '\n' ? p + 1 : nullptr;
  }
  return nullptr;
}

// The rows of one body of text written into the columns by the plan: the fast path for a
// plain row, the general one (comments, blanks, trimmed or missing cells, errors) for the
// rest. Fields are parsed into a row buffer and committed only once the count is right, so
// that a short row is reported as such, not as a parse error in a later column.
class RowsParser {
 public:
  RowsParser(const RowPlan& plan, std::string_view body, std::size_t lines_before, double last_t,
             std::vector<Column<double>>& columns, RowRange range, const std::string& source)
      : plan_(plan),
        csv_(body, source, lines_before),
        last_t_(last_t),
        row_(plan.n_fields),
        room_(range.end - range.first) {
    for (std::size_t f = 0; f < plan.n_fields; ++f) {
      if (plan.target[f] >= 0)
        kept_.push_back({f, columns[static_cast<std::size_t>(plan.target[f])].data() + range.first});
    }
    // The fast path reads up to the last newline without bound checks (see parse_plain_row).
    const void* nl = body.empty() ? nullptr : memrchr(body.data(), '\n', body.size());
    last_newline_ = nl ? static_cast<const char*>(nl) : body.data();
  }

  RowsParsed run() {
    const std::size_t t_field = plan_.t_field;
    std::string_view line;
    bool terminated = false;
    for (;;) {
      // Nearly every row: plain numbers, the right count, time not going back, a newline at
      // its end; read in one pass that finds the line's end as it goes.
      if (const char* next =
              csv_.at() < last_newline_ ? parse_plain_row(plan_, csv_.at(), last_newline_, row_.data()) : nullptr) {
        if (t_field >= plan_.n_fields || row_[t_field] >= last_t_) {
          if (t_field < plan_.n_fields) last_t_ = row_[t_field];
          csv_.skip_line_to(next);
          commit_row();
          continue;
        }
      }
      if (!csv_.next_line(line, terminated)) break;
      if (line.empty() || line.front() == '#' || trim(line).empty()) continue;
      parse_general_row(line, terminated);
      commit_row();
    }
    return {n_, csv_.line_no(), last_t_};
  }

 private:
  // A row the fast path would not take, into row_, or an error naming its line and column.
  void parse_general_row(std::string_view line, bool terminated) {
    const std::size_t n_fields = plan_.n_fields;
    const char* p = line.data();
    const char* const line_end = p + line.size();
    std::size_t field = 0;
    for (;; ++field) {
      if (field < n_fields && plan_.parsed[field]) {
        // A plain number that ends at a comma or the line's end needs no search and no trim.
        const char* after = parse_plain_number(p, line_end, row_[field]);
        if (!after || (after != line_end && *after != ',')) {
          after = parse_other_cell(line, static_cast<std::size_t>(p - line.data()), field);
          if (!after) break;  // a short row: reported below
        }
        if (field == plan_.t_field) {
          if (row_[field] < last_t_) {
            csv_.fail(csv_.line_no(), static_cast<std::size_t>(p - line.data()) + 1,
                      "time goes backwards (t_s " + std::string(p, after) + " after an earlier, larger value)");
          }
          last_t_ = row_[field];
        }
        p = after;
      } else {
        while (p < line_end && *p != ',') ++p;  // a column nobody reads: only its end is needed
      }
      if (p == line_end) {
        ++field;
        break;
      }
      ++p;  // past the comma
    }
    if (field != n_fields) {
      if (!terminated && field < n_fields) {
        csv_.fail(csv_.line_no(), 0,
                  "truncated last line (" + std::to_string(field) + " of " + std::to_string(n_fields) + " fields)");
      }
      csv_.fail(csv_.line_no(), 0, "expected " + std::to_string(n_fields) + " fields, got " + std::to_string(field));
    }
  }

  // A field that is not a plain number: trimmed, then a NaN/empty cell of an optional
  // column, a number from_chars reads, or an error naming the line, column and field.
  // nullptr for a row with too few fields (the count error says more).
  const char* parse_other_cell(std::string_view row_text, std::size_t start, std::size_t field) {
    const void* comma = std::memchr(row_text.data() + start, ',', row_text.size() - start);
    const std::size_t end =
        comma ? static_cast<std::size_t>(static_cast<const char*>(comma) - row_text.data()) : row_text.size();
    const std::string_view raw = trim(row_text.substr(start, end - start));
    std::optional<double> v = parse_number(raw);
    const std::string& name = (*plan_.names)[field];
    // An optional column's empty or NaN cell: a value the robot did not log then.
    if (field != plan_.t_field && is_missing_text(raw)) v = NAN;
    if (!v || std::isinf(*v) || (field == plan_.t_field && std::isnan(*v))) {
      const std::size_t count = static_cast<std::size_t>(std::count(row_text.begin(), row_text.end(), ',')) + 1;
      if (count != plan_.n_fields) return nullptr;
      if (!v) {
        csv_.fail(csv_.line_no(), start + 1,
                  (raw.empty() ? std::string("empty field") : "non-numeric value '" + std::string(raw) + "'") +
                      " in column '" + name + "'");
      }
      csv_.fail(csv_.line_no(), start + 1, "non-finite value '" + std::string(raw) + "' in column '" + name + "'");
    }
    row_[field] = *v;
    return row_text.data() + end;
  }

  void commit_row() {
    // The range is the body's newline count (+ 1): only a miscounted one could overflow it.
    if (n_ == room_) throw std::logic_error("telemetry parse: more rows than the newlines counted");
    for (const Kept& k : kept_) k.rows[n_] = row_[k.field];
    ++n_;
  }

  struct Kept {
    std::size_t field;
    double* rows;  // the column's row range.first
  };
  const RowPlan& plan_;
  CsvParser csv_;
  const char* last_newline_ = nullptr;
  double last_t_;
  std::vector<double> row_;
  std::vector<Kept> kept_;  // each kept field and its column, in field order
  const std::size_t room_;
  std::size_t n_ = 0;
};

// The rows of `body` (whole lines; line `lines_before` + 1 is its first) written into
// `columns` by the plan, from row range.first on. `last_t`: the time before the body's
// first row. Throws InputError naming the file, line and column of the first bad cell.
RowsParsed parse_rows(const RowPlan& plan, std::string_view body, std::size_t lines_before, double last_t,
                      std::vector<Column<double>>& columns, RowRange range, const std::string& source) {
  return RowsParser(plan, body, lines_before, last_t, columns, range, source).run();
}

// The header's names, renamed as asked, into the table's columns: a column for each field
// read, a placeholder (kept for the duplicate check, dropped at the end) for each not.
// Returns field index -> column index, or -1 for a field skipped.
std::vector<int> columns_from_header(std::string_view line, std::size_t header_line, const CsvParser& csv,
                                     const TelemetryReadOptions& options, TelemetryTable& table) {
  std::vector<int> target;
  std::vector<bool> renamed(options.renames.size(), false);
  for (std::size_t start = 0;;) {
    std::size_t comma = line.find(',', start);
    std::string_view name =
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (name.empty()) csv.fail(header_line, start + 1, "empty column name in header");
    // A name no writer could give back as it is: a control byte, or a byte-order mark (one
    // that starts a file is skipped before the header is looked for).
    const auto odd =
        std::find_if(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
    if (odd != name.end() || name.starts_with("\xEF\xBB\xBF")) {
      csv.fail(header_line, start + 1,
               odd != name.end() ? format("a control byte (0x%02x) in a column name", static_cast<unsigned char>(*odd))
                                 : std::string("a byte-order mark inside the file, at a column name"));
    }
    for (std::size_t r = 0; r < options.renames.size(); ++r) {
      if (name == options.renames[r].second) {
        name = options.renames[r].first;
        renamed[r] = true;
        break;
      }
    }
    if (table.has(name)) csv.fail(header_line, start + 1, "duplicate column '" + std::string(name) + "'");
    if (wanted_column(name, options) || is_time_column(name)) {
      target.push_back(table.add_column(name));
    } else {
      target.push_back(-1);
      table.names.emplace_back(name);  // remembered for duplicate checks, dropped below
      table.columns.emplace_back();
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  for (std::size_t r = 0; r < options.renames.size(); ++r) {
    if (!renamed[r]) {
      csv.fail(header_line, 0,
               "`rename` " + options.renames[r].first + "=" + options.renames[r].second + ": no column '" +
                   options.renames[r].second + "' in the header");
    }
  }
  if (options.require_time && !table.has("t_s") && !table.has("t_ms")) {
    csv.fail(header_line, 0, "missing required column 't_s' (or 't_ms')");
  }
  return target;
}

// The rows of `body` parsed into the kept columns. Each kept column is sized once, to a
// bound on the rows (the newlines), and the rows are written in place: no regrowth, no
// second buffer, no copy. Fresh pages are the costly part on a virtual machine (the kernel
// zeroes each), so none is taken that a row will not fill, and the columns' pages are
// faulted in whole (huge_pages.hpp).
//
// A big log is parsed in two halves at once, split at a line's end. An error in the second
// half is reported only after the first has parsed cleanly (the first error in the file
// wins), by parsing the second half again knowing its first line's number and the time
// before it: errors are rare, so that costs nothing in the common case.
void parse_body(std::string_view body, std::size_t header_line, const RowPlan& plan, TelemetryTable& table,
                const std::vector<Column<double>*>& kept_columns, const std::string& source,
                const Parallelism& parallelism) {
  const auto size_columns = [&](std::size_t from, std::size_t to, std::size_t rows) {
    for (std::size_t k = from; k < to; ++k) {
      reserve_with_huge_pages(*kept_columns[k], rows);
      kept_columns[k]->resize(rows);
    }
  };
  const auto cut_columns = [&](std::size_t rows) {
    for (Column<double>* c : kept_columns) c->resize(rows);
  };
  constexpr std::size_t kSplitBytes = std::size_t{8} << 20;
  const std::size_t split = body.size() >= kSplitBytes ? body.find('\n', body.size() / 2) : std::string_view::npos;
  if (split == std::string_view::npos || split + 1 >= body.size() || !parallelism.parallel()) {
    const std::size_t bound = count_newlines(body) + 1;
    size_columns(0, kept_columns.size(), bound);
    cut_columns(parse_rows(plan, body, header_line, -INFINITY, table.columns, {0, bound}, source).rows);
    return;
  }
  // Rows [0, head_bound) are the first half's (it ends in a newline), the rest the second's.
  // The two threads count, then size half the columns each, then parse a half each. (The
  // futures join in their destructors, also when this thread throws.)
  const std::string_view first = body.substr(0, split + 1), second = body.substr(split + 1);
  std::future<std::size_t> tail_counted = start_beside(parallelism, [&] { return count_newlines(second) + 1; });
  const std::size_t head_bound = count_newlines(first);
  const std::size_t bound = head_bound + tail_counted.get();
  const std::size_t half = kept_columns.size() / 2;
  std::future<void> sized = start_beside(parallelism, [&] { size_columns(half, kept_columns.size(), bound); });
  size_columns(0, half, bound);
  sized.get();
  std::future<std::optional<RowsParsed>> tail_parsed = start_beside(parallelism, [&]() -> std::optional<RowsParsed> {
    try {
      return parse_rows(plan, second, 0, -INFINITY, table.columns, {head_bound, bound}, source);
    } catch (const InputError&) {
      return std::nullopt;
    }
  });
  const RowsParsed head = parse_rows(plan, first, header_line, -INFINITY, table.columns, {0, head_bound}, source);
  const std::optional<RowsParsed> tail = tail_parsed.get();
  const Column<double>* t =
      plan.t_field < plan.n_fields ? &table.columns[static_cast<std::size_t>(plan.target[plan.t_field])] : nullptr;
  if (!tail || (t && tail->rows > 0 && (*t)[head_bound] < head.last_t)) {
    // Throws where it should, with the right line number or the time going back at the split.
    parse_rows(plan, second, head.last_line, head.last_t, table.columns, {head_bound, bound}, source);
  }
  // Close the gap the first half's comment and blank lines left (none in most logs).
  if (head.rows < head_bound) {
    for (Column<double>* c : kept_columns) {
      std::copy(c->begin() + static_cast<std::ptrdiff_t>(head_bound),
                c->begin() + static_cast<std::ptrdiff_t>(head_bound + tail->rows),
                c->begin() + static_cast<std::ptrdiff_t>(head.rows));
    }
  }
  cut_columns(head.rows + tail->rows);
}

}  // namespace

// The header read into columns, the rows planned (which fields are parsed, where each
// goes), the body parsed in place, the placeholders dropped, the units converted.
TelemetryTable parse_telemetry_csv(std::string_view text, const std::string& source,
                                   const TelemetryReadOptions& options) {
  const CsvLayout layout = sniff_csv_layout(text, source);
  if (!layout.plain()) {
    // Another delimiter: the text rewritten as plain CSV, line for line, and read as such.
    const std::string plain = to_plain_csv(text, layout);
    return parse_telemetry_csv(plain, source, options);
  }
  const std::string_view line = csv_header_text(text, layout);
  const std::size_t header_line = layout.header_line;
  const std::string_view body = text.substr(layout.body_begin);
  CsvParser csv(body, source, header_line);
  TelemetryTable table;
  std::vector<int> target = columns_from_header(line, header_line, csv, options, table);
  table.source_columns = table.names;
  const std::size_t n_fields = target.size();
  skip_preferred_against(table, options, target);
  std::vector<Column<double>*> kept_columns;
  for (std::size_t i = 0; i < n_fields; ++i) {
    if (target[i] >= 0) kept_columns.push_back(&table.columns[static_cast<std::size_t>(target[i])]);
  }
  RowPlan plan;
  plan.n_fields = n_fields;
  plan.t_field = static_cast<std::size_t>(std::find_if(table.names.begin(), table.names.end(), is_time_column) -
                                          table.names.begin());
  plan.target = target;
  plan.names = &table.names;
  for (std::size_t f = 0; f < n_fields; ++f) plan.parsed.push_back(target[f] >= 0 || f == plan.t_field);
  parse_body(body, header_line, plan, table, kept_columns, source, options.parallelism);

  if (!options.keep_extra_columns || !options.columns.empty() || !options.skip_when_present.empty()) {
    // Drop the placeholder columns kept only for header checks.
    TelemetryTable kept;
    kept.source_columns = std::move(table.source_columns);
    for (std::size_t i = 0; i < n_fields; ++i) {
      if (target[i] >= 0) {
        kept.names.push_back(std::move(table.names[i]));
        kept.columns.push_back(std::move(table.columns[i]));
      }
    }
    table = std::move(kept);
  }
  convert_units(table, source);
  return table;
}

TelemetryTable read_telemetry_csv(const std::string& path, const TelemetryReadOptions& options) {
  const FileBytes bytes(path);
  return parse_telemetry_csv(bytes.view(), path, options);
}
namespace {

// Renames applied to a view's names, and every column checked to be as long as the first.
void rename_and_check_lengths(std::vector<std::string>& names, const std::vector<std::span<const double>>& columns,
                              const std::vector<std::pair<std::string, std::string>>& renames,
                              const std::string& source) {
  const auto find = [&](const std::string& n) { return std::find(names.begin(), names.end(), n); };
  for (const auto& [to, from] : renames) {
    const auto it = find(from);
    if (it == names.end()) throw InputError(source + ": `rename` " + to + "=" + from + ": no column '" + from + "'");
    if (find(to) != names.end())
      throw InputError(source + ": `rename` " + to + "=" + from + ": there is a column '" + to + "' already");
    *it = to;
  }
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].size() != columns[0].size()) {
      throw InputError(source + ": column '" + names[c] + "' has " + std::to_string(columns[c].size()) + " values, '" +
                       names[0] + "' " + std::to_string(columns[0].size()));
    }
  }
}

}  // namespace

void normalise_telemetry_view(TelemetryView& v, const std::vector<std::pair<std::string, std::string>>& renames,
                              const std::string& source, std::vector<std::vector<double>>& converted) {
  rename_and_check_lengths(v.names, v.columns, renames, source);
  for (const TelemetryUnitVariant& u : telemetry_unit_variants()) {
    const int i = v.find(u.name);
    if (i < 0) continue;
    const std::string_view contract = telemetry_column_name(u.column);
    if (v.find(contract) >= 0) {
      throw InputError(source + ": columns '" + std::string(u.name) + "' and '" + std::string(contract) +
                       "' give the same quantity: keep one");
    }
    const std::span<const double> from = v.columns[static_cast<std::size_t>(i)];
    std::vector<double>& to = converted.emplace_back(from.begin(), from.end());
    for (double& x : to) x *= u.scale;
    v.names[static_cast<std::size_t>(i)] = std::string(contract);
    v.columns[static_cast<std::size_t>(i)] = to;
  }
}

}  // namespace magnav
