// CSV dialects: the same table written as the loggers write it (a '#' header, comment
// lines, ';' with decimal commas, tab, whitespace, a BOM, CRLF) reads as the plain comma
// CSV does, for random tables; and the files no dialect explains are refused by line.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/telemetry.hpp"

namespace magnav {
namespace {

struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
};

Table random_table(std::mt19937& rng) {
  std::uniform_int_distribution<int> columns(2, 6), rows(1, 40);
  std::uniform_real_distribution<double> value(-5000.0, 5000.0);
  Table t;
  t.names = {"t_s"};
  const std::vector<std::string> more = {"x_mm", "y_mm", "heading_rad", "e_est_mm", "pitch_deg", "speed"};
  for (int c = 1; c < columns(rng); ++c) t.names.push_back(more[static_cast<std::size_t>(c - 1)]);
  const int n = rows(rng);
  for (int r = 0; r < n; ++r) {
    std::vector<double> row = {0.01 * r};
    for (std::size_t c = 1; c < t.names.size(); ++c) row.push_back(std::round(value(rng) * 1e4) / 1e4);
    t.rows.push_back(row);
  }
  return t;
}

struct Dialect {
  std::string name, sep, eol, bom;
  bool hash_header = false, decimal_comma = false, comments = false, pad = false;
};

std::string number(double v, bool decimal_comma) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  std::string s = buf;
  if (decimal_comma) {
    for (char& c : s) c = c == '.' ? ',' : c;
  }
  return s;
}

std::string write(const Table& t, const Dialect& d) {
  std::string out = d.bom;
  if (d.comments) out += "# written by a test" + d.eol + "#" + d.eol;
  if (d.hash_header) out += "# ";
  for (std::size_t c = 0; c < t.names.size(); ++c) out += (c ? d.sep : "") + t.names[c];
  out += d.eol;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (d.comments && r == t.rows.size() / 2) out += "# halfway" + d.eol;
    if (d.pad) out += "  ";
    for (std::size_t c = 0; c < t.names.size(); ++c) out += (c ? d.sep : "") + number(t.rows[r][c], d.decimal_comma);
    out += d.eol;
  }
  return out;
}

TEST(CsvDialects, EveryDialectReadsAsThePlainCsv) {
  const std::vector<Dialect> dialects = {
      {"hash header", ",", "\n", "", true},
      {"comments and CRLF", ",", "\r\n", "", false, false, true},
      {"BOM", ",", "\n", "\xEF\xBB\xBF"},
      {"semicolon, decimal comma", ";", "\n", "", false, true},
      {"semicolon, hash header, CRLF, BOM", ";", "\r\n", "\xEF\xBB\xBF", true, true, true},
      {"tab", "\t", "\n", ""},
      {"whitespace, padded", "   ", "\n", "", false, false, false, true},
      {"whitespace, hash header (numpy.savetxt)", " ", "\n", "", true},
  };
  std::mt19937 rng(20261225);
  for (int trial = 0; trial < 60; ++trial) {
    const Table t = random_table(rng);
    const TelemetryTable plain = parse_telemetry_csv(write(t, {"plain", ",", "\n", ""}), "plain.csv");
    for (const Dialect& d : dialects) {
      SCOPED_TRACE(d.name + ", trial " + std::to_string(trial));
      const TelemetryTable read = parse_telemetry_csv(write(t, d), "dialect.csv");
      ASSERT_EQ(read.names, plain.names);
      ASSERT_EQ(read.rows(), t.rows.size());
      for (std::size_t c = 0; c < read.columns.size(); ++c) {
        for (std::size_t r = 0; r < read.rows(); ++r) ASSERT_EQ(read.columns[c][r], plain.columns[c][r]);
      }
    }
  }
}

std::string refusal(const std::string& text, const TelemetryReadOptions& o = {}) {
  try {
    parse_telemetry_csv(text, "log.csv", o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvDialects, NumbersWithoutNamesAreRefusedByLine) {
  EXPECT_EQ(refusal("\n1.0,2.0\n2.0,3.0\n"),
            "log.csv:2: the first line is numbers, not column names: add a header line such as t_s,x_mm,y_mm");
  const std::string e = refusal("# t_s,x_mm\n0.0,1.0,2.0\n");
  EXPECT_NE(e.find("log.csv:1: the comment line above the first row names 2 columns, the row (line 2) has 3"),
            std::string::npos)
      << e;
}

TEST(CsvDialects, ANameNoWriterCouldGiveBackIsRefused) {
  // Found by fuzz_log_text: a name holding NULs, and one after a second byte-order mark,
  // were read, and written back as text that reads otherwise.
  EXPECT_EQ(refusal(std::string("t_s,x\0y\n0,1\n", 12)), "log.csv:1:5: a control byte (0x00) in a column name");
  EXPECT_EQ(refusal("# a comment\n\xEF\xBB\xBFt_s,x_mm\n0,1\n"),
            "log.csv:2:1: a byte-order mark inside the file, at a column name");
}

TEST(CsvDialects, AMissingColumnIsRefusedWithTheColumnsFound) {
  TelemetryReadOptions o;
  o.require_time = false;
  const TelemetryTable t = parse_telemetry_csv("# x_m;y_m;w_tr_right_m\n1,5;2,5;3\n", "course.csv", o);
  EXPECT_EQ(found_columns_text(t.source_columns, t.names), "found x_m, y_m, w_tr_right_m");
  ASSERT_NE(t.column(TelemetryColumn::x_mm), nullptr);
  EXPECT_EQ((*t.column(TelemetryColumn::x_mm))[0], 1500.0);
  EXPECT_EQ((*t.column(TelemetryColumn::y_mm))[0], 2500.0);
}

}  // namespace
}  // namespace magnav
