#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include <sys/stat.h>

#include "core/atomic_file.hpp"
#include "core/csv_scan.hpp"
#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/telemetry.hpp"
#include "tests/support/test_support.hpp"

namespace magnav {
namespace {

std::string parse_error(const std::string& text, const TelemetryReadOptions& options = {}) {
  try {
    parse_telemetry_csv(text, "log.csv", options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Telemetry, WriteReadRoundTripIsExact) {
  TelemetryTable t;
  for (auto name : kTelemetryColumns) t.add_column(name);
  t.add_column("extra_custom");
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  const double specials[] = {
      0.0, -0.0, 1e-300, -1e300, 0.1, 1.0 / 3.0, 123456789.123456789, std::numeric_limits<double>::denorm_min()};
  for (int r = 0; r < 500; ++r) {
    for (std::size_t c = 0; c < t.names.size(); ++c) {
      double v = r < 8 ? specials[r] : u(rng) * std::pow(10.0, static_cast<int>(c % 7) - 3);
      if (t.names[c] == "t_s") v = 0.005 * r;
      t.columns[c].push_back(v);
    }
  }
  test::TempDir dir;
  write_telemetry_csv(dir.file("t.csv"), t);
  TelemetryTable back = read_telemetry_csv(dir.file("t.csv"));
  ASSERT_EQ(back.names, t.names);
  ASSERT_EQ(back.rows(), t.rows());
  for (std::size_t c = 0; c < t.names.size(); ++c) {
    for (std::size_t r = 0; r < t.rows(); ++r) {
      ASSERT_EQ(std::memcmp(&back.columns[c][r], &t.columns[c][r], sizeof(double)), 0)
          << t.names[c] << " row " << r << ": " << back.columns[c][r] << " vs " << t.columns[c][r];
    }
  }
  // Same table, same bytes.
  EXPECT_EQ(format_telemetry_csv(back), test::slurp(dir.file("t.csv")));
}

// The reader's fast path for plain decimals must give the very double from_chars gives,
// for every spelling: short and long mantissas, exponents, signs, leading zeros, and
// the edges of the fast path (2^53, 19 digits, 10^+-22) where it must hand over.
TEST(Telemetry, FastNumberPathAgreesWithFromChars) {
  std::mt19937_64 rng(7);
  std::vector<std::string> spellings = {"0", "-0", "+0", "007", "0.1", "-.5", "5.", "9007199254740992",
                                        "9007199254740993", "1234567890123456789", "12345678901234567890", "1e22",
                                        "1e23", "1e-22", "1e-23", "2.5E+3", "-7e-0", "0.30000000000000004",
                                        "123456.789e-5", "4.9e-324", "1.7976931348623157e308",
                                        // digit runs read eight at a time: runs of 7, 8, 9, 16 and 17
                                        "1234567", "12345678", "123456789", "87654321.12345678", "1234567812345678",
                                        "12345678123456789", "0.00000001", "99999999.9"};
  for (int i = 0; i < 20000; ++i) {
    const double v =
        std::ldexp(static_cast<double>(rng() >> 11), static_cast<int>(rng() % 120) - 90) * ((rng() & 1) ? -1.0 : 1.0);
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest, like the writer
    spellings.emplace_back(buf, r.ptr);
    std::snprintf(buf, sizeof buf, "%.*f", static_cast<int>(rng() % 8), v / 1e6);
    spellings.emplace_back(buf);
    std::snprintf(buf, sizeof buf, "%.*e", static_cast<int>(rng() % 18), v);
    spellings.emplace_back(buf);
  }
  // Last on its line and inside it, followed by another field.
  for (const char* after : {"", ",12345678.12345678"}) {
    std::string csv = std::string("t_s,e_true_mm") + (*after ? ",pitch_deg" : "") + "\n";
    for (const std::string& s : spellings) csv += "0," + s + after + "\n";
    const TelemetryTable t = parse_telemetry_csv(csv, "numbers.csv");
    const auto& e = *t.column("e_true_mm");
    ASSERT_EQ(e.size(), spellings.size());
    for (std::size_t i = 0; i < spellings.size(); ++i) {
      std::string_view sv = spellings[i];
      if (sv.front() == '+') sv.remove_prefix(1);
      double want = 0;
      std::from_chars(sv.data(), sv.data() + sv.size(), want);
      EXPECT_EQ(std::bit_cast<uint64_t>(e[i]), std::bit_cast<uint64_t>(want))
          << spellings[i] << " followed by '" << after << "'";
    }
    if (*after) {
      EXPECT_EQ(t.column("pitch_deg")->back(), 12345678.12345678);
    }
  }
}

// The writer: every double reads back bit for bit, and a value with at most four decimals
// is written as that decimal (no exponent), whatever its size below 1e11.
TEST(Telemetry, WrittenNumbersReadBackExactlyAndFourDecimalsStayDecimals) {
  std::mt19937_64 rng(11);
  std::vector<double> values = {0.0,         -0.0,
                                1e-4,        -1e-4,
                                0.5,         123.4567,
                                -98765.4321, 99999999999.9999,
                                1e11,        1e-5,
                                0.1 + 0.2,   1.0 / 3.0,
                                4.9e-324,    1.7976931348623157e308};
  for (int i = 0; i < 20000; ++i) {
    const double wide = std::ldexp(static_cast<double>(rng() >> 11), static_cast<int>(rng() % 120) - 90);
    const double four =
        std::round(static_cast<double>(static_cast<int64_t>(rng() % 2000000000) - 1000000000) / 7.0) / 1e4;
    values.push_back((rng() & 1) ? -wide : wide);
    values.push_back(four);
  }
  for (double v : values) {
    std::string text;
    append_csv_number(text, v);
    double back = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), back);
    ASSERT_EQ(r.ptr, text.data() + text.size()) << text;
    EXPECT_EQ(std::bit_cast<uint64_t>(back), std::bit_cast<uint64_t>(v)) << text;
  }
  const auto written = [](double v) {
    std::string t;
    append_csv_number(t, v);
    return t;
  };
  EXPECT_EQ(written(1e-4), "0.0001");
  EXPECT_EQ(written(-2.5), "-2.5");
  EXPECT_EQ(written(1234.05), "1234.05");
  EXPECT_EQ(written(3e10), "30000000000");
  EXPECT_EQ(written(-0.0), "-0");
  EXPECT_EQ(written(0.1 + 0.2), "0.30000000000000004") << "not four decimals: the shortest exact form";
}

TEST(Telemetry, RoundedNumbersKeepTheirPlacesAndDropTrailingZeros) {
  const auto rounded = [](double v, RoundedDecimals d) {
    char buf[40];
    return std::string(buf, write_csv_number_rounded(buf, v, d));
  };
  EXPECT_EQ(rounded(1.23456789, RoundedDecimals::four), "1.2346");
  EXPECT_EQ(rounded(1.23456789, RoundedDecimals::six), "1.234568");
  EXPECT_EQ(rounded(-12.5, RoundedDecimals::four), "-12.5");
  EXPECT_EQ(rounded(0.1 + 0.2, RoundedDecimals::four), "0.3") << "rounded, not the shortest exact form";
  EXPECT_EQ(rounded(-0.00004, RoundedDecimals::four), "0") << "rounded to zero: no sign";
  EXPECT_EQ(rounded(-0.00006, RoundedDecimals::four), "-0.0001");
  EXPECT_EQ(rounded(2468.0, RoundedDecimals::six), "2468");
  EXPECT_EQ(rounded(0.0000004, RoundedDecimals::six), "0");
  EXPECT_EQ(rounded(3.5e12, RoundedDecimals::four), "3.5e+12") << "beyond the integer path: shortest text";
  EXPECT_EQ(rounded(1.25e9 + 0.1, RoundedDecimals::six), "1250000000.1");
  // Every rounded value reads back within half a unit of its last place.
  for (double v = -3.0; v < 3.0; v += 0.0123456789) {
    const std::string t = rounded(v, RoundedDecimals::four);
    EXPECT_LE(std::abs(std::stod(t) - v), 0.5e-4 + 1e-12) << t;
  }
}

TEST(Telemetry, HeaderDrivenOptionalAndExtraColumns) {
  // A real robot's log: three columns, in its own order, with spaces and CRLF.
  std::string text = "# robot v2 log\r\ne_est_mm, t_s , s_odom_mm, mode\r\n0.5, 0.00, 0, 3\r\n-1.25,0.02,2.8,3\r\n\r\n";
  TelemetryTable t = parse_telemetry_csv(text, "log.csv");
  EXPECT_EQ(t.rows(), 2u);
  ASSERT_TRUE(t.has("mode"));
  EXPECT_FALSE(t.has("x_mm"));
  EXPECT_DOUBLE_EQ((*t.column("e_est_mm"))[1], -1.25);
  EXPECT_DOUBLE_EQ((*t.column("s_odom_mm"))[1], 2.8);
  TelemetryTable ignored = parse_telemetry_csv(text, "log.csv", TelemetryReadOptions::contract_only());
  EXPECT_FALSE(ignored.has("mode"));
  EXPECT_EQ(ignored.names.size(), 3u);
  EXPECT_DOUBLE_EQ((*ignored.column("t_s"))[1], 0.02);
  // Without keeping them, extra columns are not even parsed.
  EXPECT_NO_THROW(parse_telemetry_csv("t_s,e_est_mm,mode\n0,1,fast\n", "x", TelemetryReadOptions::contract_only()));
}

TEST(Telemetry, AColumnIsSkippedOnlyWhenEveryStandInIsInTheHeader) {
  using C = TelemetryColumn;
  TelemetryReadOptions o = TelemetryReadOptions::contract_only();
  o.columns = {C::t_s, C::x_mm, C::y_mm, C::sx_mm, C::sy_mm, C::pitch_deg};
  o.skip_when_present = {{C::x_mm, {C::sx_mm, C::sy_mm}}, {C::pitch_deg, {C::pitch_true_deg}}};
  // Both stand-ins there (one in metres): x_mm is not parsed, not even its bad cell.
  const TelemetryTable both =
      parse_telemetry_csv("t_s,x_mm,y_mm,sx_m,sy_mm,pitch_deg\n0,oops,2,0.003,4,5\n", "log.csv", o);
  EXPECT_FALSE(both.has("x_mm"));
  EXPECT_TRUE(both.has("y_mm")) << "y_mm has no rule";
  EXPECT_DOUBLE_EQ((*both.column(C::sx_mm))[0], 3.0);
  EXPECT_DOUBLE_EQ((*both.column(C::pitch_deg))[0], 5.0) << "pitch_true_deg is not in the header";
  // One stand-in missing: the column is read.
  const TelemetryTable one = parse_telemetry_csv("t_s,x_mm,sx_mm\n0,1,3\n", "log.csv", o);
  ASSERT_TRUE(one.has("x_mm"));
  EXPECT_DOUBLE_EQ((*one.column(C::x_mm))[0], 1.0);
  // Every stand-in there, but a column that needs it too (a heading, taken at the axle): read.
  o.columns.push_back(C::heading_rad);
  o.skip_when_present[0].unless = {C::heading_rad};
  const TelemetryTable needed = parse_telemetry_csv("t_s,x_mm,sx_mm,sy_mm,heading_deg\n0,1,3,4,90\n", "log.csv", o);
  ASSERT_TRUE(needed.has("x_mm"));
  EXPECT_DOUBLE_EQ((*needed.column(C::x_mm))[0], 1.0);
  EXPECT_FALSE(parse_telemetry_csv("t_s,x_mm,sx_mm,sy_mm\n0,1,3,4\n", "log.csv", o).has("x_mm"));
}

// Columns nobody reads are skipped eight bytes at a time: their ends must be found exactly
// whatever the field's length and where it sits against the end of the text.
TEST(Telemetry, SkippedFieldsOfEveryLengthEndWhereTheyEnd) {
  for (int len = 0; len <= 19; ++len) {
    for (const bool last : {false, true}) {
      const std::string junk(static_cast<std::size_t>(len), 'x');
      std::string text = last ? "t_s,e_est_mm,junk\n" : "t_s,junk,e_est_mm\n";
      for (int row = 0; row < 3; ++row) {
        const std::string e = std::to_string(row + len) + ".5";
        text += std::to_string(row) + "," + (last ? e + "," + junk : junk + "," + e) + "\n";
      }
      const TelemetryTable t = parse_telemetry_csv(text, "log.csv", TelemetryReadOptions::contract_only());
      ASSERT_EQ(t.rows(), 3u) << len;
      EXPECT_DOUBLE_EQ((*t.column("e_est_mm"))[2], 2 + len + 0.5) << len << (last ? " last" : " middle");
      EXPECT_DOUBLE_EQ((*t.column("t_s"))[2], 2.0) << len;
    }
  }
}

TEST(Telemetry, LastLineWithoutNewlineIsAcceptedWhenComplete) {
  TelemetryTable t = parse_telemetry_csv("t_s,e_true_mm\n0,1\n0.1,2", "log.csv");
  EXPECT_EQ(t.rows(), 2u);
}

TEST(Telemetry, EachBadInputNamesFileLineAndColumn) {
  struct Case {
    std::string text, expect;
  };
  const Case cases[] = {
      {"", "log.csv: empty file (no header line)"},
      {"# only a comment\n\n", "log.csv: empty file"},
      {"x_mm,e_true_mm\n0,1\n", "log.csv:1: missing required column 't_s' (or 't_ms')"},
      {"t_s,e_true_mm,t_s\n", "log.csv:1:15: duplicate column 't_s'"},
      {"t_s,,e_true_mm\n", "log.csv:1:5: empty column name"},
      {"t_s,e_true_mm\n0,1\n0.1,abc\n", "log.csv:3:5: non-numeric value 'abc' in column 'e_true_mm'"},
      {"t_s,e_true_mm\n0,1\nnan,1\n", "log.csv:3:1: non-finite value 'nan' in column 't_s'"},
      {"t_s,e_true_mm\n0,inf\n", "log.csv:2:3: non-finite value 'inf'"},
      {"t_s,e_true_mm\n0,1\n0.1,1,2\n", "log.csv:3: expected 2 fields, got 3"},
      {"t_s,e_true_mm\n0,1\n0.1\n", "log.csv:3: expected 2 fields, got 1"},
      {"t_s,e_true_mm,x_mm\n0,1,2\n0.1,2", "log.csv:3: truncated last line (2 of 3 fields)"},
      {"t_s,e_true_mm\n0.2,1\n0.1,1\n", "log.csv:3:1: time goes backwards"},
      {"t_s,e_true_mm\n,1\n", "log.csv:2:1: empty field in column 't_s'"},
      {"t_s,x_m,x_mm\n0,1,2\n", "log.csv: columns 'x_m' and 'x_mm' give the same quantity: keep one"},
      {"t_s,e_true_mm\n0.2,1e999\n", "log.csv:2:5: non-numeric value '1e999'"},
  };
  for (const Case& c : cases) {
    std::string err = parse_error(c.text);
    EXPECT_NE(err.find(c.expect), std::string::npos) << "got: '" << err << "'\nwanted: " << c.expect;
  }
}

// A robot's own log: its units by suffix, its names mapped, its gaps left empty.
// A log over the size parsed in two halves at once: the same columns as row by row, and
// each error named at its own line wherever the split falls, the file's first error first.
TEST(Telemetry, BigLogParsedInHalvesGivesTheRowsAndTheErrorsOfOneParse) {
  constexpr int kRows = 400000;  // about 9 MB: over the split size
  std::vector<std::string> lines = {"t_s,e_true_mm,skipped,x_mm"};
  for (int i = 0; i < kRows; ++i) {
    lines.push_back(std::to_string(i) + "." + std::to_string(i % 7) + "," + (i % 2 ? "-" : "") +
                    std::to_string(i % 1000) + ".25,abc," + std::to_string(i % 13));
  }
  const auto join = [](const std::vector<std::string>& ls) {
    std::string out;
    for (const std::string& l : ls) out += l + "\n";
    return out;
  };
  const std::string text = join(lines);
  ASSERT_GT(text.size(), std::size_t{8} << 20);
  const TelemetryReadOptions contract = TelemetryReadOptions::contract_only();  // "skipped" is skipped
  const TelemetryTable t = parse_telemetry_csv(text, "log.csv", contract);
  ASSERT_EQ(t.rows(), static_cast<std::size_t>(kRows));
  const auto& ts = *t.column("t_s");
  const auto& e = *t.column("e_true_mm");
  const auto& x = *t.column("x_mm");
  for (int i = 0; i < kRows; i += 997) {
    EXPECT_EQ(ts[static_cast<std::size_t>(i)], i + (i % 7) / 10.0) << i;
    EXPECT_EQ(e[static_cast<std::size_t>(i)], (i % 2 ? -1 : 1) * (i % 1000 + 0.25)) << i;
    EXPECT_EQ(x[static_cast<std::size_t>(i)], i % 13) << i;
  }
  EXPECT_EQ(x.back(), (kRows - 1) % 13);

  // Comment and blank lines in both halves (the rows after the first half's gap close up
  // behind its rows) and a last line without its newline: the same columns, whole.
  std::string sparse = lines[0] + "\n";
  for (int i = 1; i <= kRows; ++i) {
    if (i % 1000 == 0) sparse += "# a note\n\n";
    sparse += lines[static_cast<std::size_t>(i)] + "\n";
  }
  sparse.pop_back();
  const TelemetryTable s = parse_telemetry_csv(sparse, "log.csv", contract);
  ASSERT_EQ(s.rows(), static_cast<std::size_t>(kRows));
  EXPECT_EQ(*s.column("t_s"), ts);
  EXPECT_EQ(*s.column("e_true_mm"), e);
  EXPECT_EQ(*s.column("x_mm"), x);

  // A bad cell late in the file (the second half): its own line and column.
  std::vector<std::string> bad = lines;
  bad[380000] = "380000.0,oops,abc,1";
  EXPECT_NE(parse_error(join(bad), contract).find("log.csv:380001:10: non-numeric value 'oops' in column 'e_true_mm'"),
            std::string::npos)
      << parse_error(join(bad), contract);
  // One early and one late: the early one.
  bad[1000] = "999.9,1,abc";
  EXPECT_NE(parse_error(join(bad), contract).find("log.csv:1001: expected 4 fields, got 3"), std::string::npos)
      << parse_error(join(bad), contract);
  // Time going backwards at every line of the middle's neighbourhood: wherever the split
  // falls, the first line that goes back is named.
  int middle = 0;  // the line holding the text's middle byte, where a split would fall
  for (std::size_t bytes = 0; bytes < text.size() / 2; ++middle)
    bytes += lines[static_cast<std::size_t>(middle)].size() + 1;
  for (int at = middle - 3; at <= middle + 3; ++at) {
    std::vector<std::string> back = lines;
    back[static_cast<std::size_t>(at)] = "1.0,0,abc,0";
    const std::string err = parse_error(join(back), contract);
    EXPECT_NE(err.find("log.csv:" + std::to_string(at + 1) + ":1: time goes backwards"), std::string::npos) << err;
  }
}

TEST(Telemetry, UnitsBySuffixRenamesAndMissingCells) {
  const std::string text =
      "time_ms,odom_x,y_m,heading_deg,pitch_rad,e_est_mm\n1000,0.5,-0.25,90,0.1,\n1020,0.6,,180,0.2,NaN\n";
  TelemetryReadOptions o;
  o.renames = {{"t_ms", "time_ms"}, {"x_m", "odom_x"}};
  const TelemetryTable t = parse_telemetry_csv(text, "log.csv", o);
  ASSERT_NE(t.column(TelemetryColumn::t_s), nullptr);
  EXPECT_DOUBLE_EQ((*t.column(TelemetryColumn::t_s))[1], 1.02);
  EXPECT_DOUBLE_EQ((*t.column(TelemetryColumn::x_mm))[0], 500.0);
  EXPECT_DOUBLE_EQ((*t.column(TelemetryColumn::y_mm))[0], -250.0);
  EXPECT_TRUE(std::isnan((*t.column(TelemetryColumn::y_mm))[1])) << "an empty cell is a missing value";
  EXPECT_DOUBLE_EQ((*t.column(TelemetryColumn::heading_rad))[1], kPi);
  EXPECT_NEAR((*t.column(TelemetryColumn::pitch_deg))[0], 5.729578, 1e-6);
  EXPECT_TRUE(std::isnan((*t.column(TelemetryColumn::e_est_mm))[1]));
  EXPECT_FALSE(t.has("time_ms"));
  // A rename of a column the log does not have is refused, not ignored.
  o.renames.push_back({"sx_mm", "sensor_x"});
  EXPECT_NE(parse_error(text, o).find("log.csv:1: `rename` sx_mm=sensor_x: no column 'sensor_x' in the header"),
            std::string::npos);
  // A pose log needs no error column.
  EXPECT_EQ(parse_telemetry_csv("t_s,x_mm,y_mm\n0,1,2\n", "log.csv").rows(), 1u);
  // Missing values go out as nan and come back missing.
  TelemetryTable w;
  w.add_column("t_s");
  w.add_column("e_est_mm");
  w.columns[0] = {0.0, 0.1};
  w.columns[1] = {NAN, 2.0};
  const TelemetryTable back = parse_telemetry_csv(format_telemetry_csv(w), "w.csv");
  EXPECT_TRUE(std::isnan(back.columns[1][0]));
  EXPECT_EQ(back.columns[1][1], 2.0);
}

TEST(Telemetry, MissingFileIsAnInputError) { EXPECT_THROW(read_telemetry_csv("/nonexistent/log.csv"), InputError); }

TEST(Telemetry, AtomicWriteLeavesNoTemporaryFiles) {
  test::TempDir dir;
  TelemetryTable t;
  t.add_column("t_s");
  t.add_column("e_true_mm");
  t.columns[0] = {0, 1};
  t.columns[1] = {2, 3};
  write_telemetry_csv(dir.file("a/b/t.csv"), t);
  write_telemetry_csv(dir.file("a/b/t.csv"), t);  // overwrite in place
  int files = 0;
  for (auto& e : std::filesystem::recursive_directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_EQ(test::slurp(dir.file("a/b/t.csv")), "t_s,e_true_mm\n0,2\n1,3\n");
}

}  // namespace
}  // namespace magnav

namespace magnav {
namespace {

// A file written in pieces appears whole or not at all: nothing at the path (and no
// temporary left) until commit, the pieces in order after it; a writer dropped before
// commit leaves the old file as it was.
TEST(AtomicFileWriter, PiecesAppearOnlyOnCommitAndAnAbandonedWriteLeavesNothing) {
  test::TempDir dir;
  const std::string path = dir.file("out/d.csv");
  {
    AtomicFileWriter w(path);
    w.append("a,b\n");
    w.append("1,2\n");
    EXPECT_FALSE(std::filesystem::exists(path));
    w.commit();
  }
  EXPECT_EQ(test::slurp(path), "a,b\n1,2\n");
  {
    AtomicFileWriter w(path);
    w.append("half");
  }
  EXPECT_EQ(test::slurp(path), "a,b\n1,2\n") << "an uncommitted write changes nothing";
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.file("out"))) files += e.is_regular_file();
  EXPECT_EQ(files, 1u) << "no temporary left behind";
}

// Replacing a file (exchanged with it, then the old one removed) leaves the new contents
// and nothing else; a folder in the way is refused, untouched, with the path named.
TEST(AtomicFileWriter, ReplacingAFileLeavesOnlyTheNewOneAndAFolderInTheWayIsRefused) {
  test::TempDir dir;
  const std::string path = dir.file("out/d.csv");
  write_file_atomically(path, "old\n");
  const auto inode = [&] {
    struct stat st {};
    ::stat(path.c_str(), &st);
    return st.st_ino;
  };
  const auto before = inode();
  {
    AtomicFileWriter w(path);
    w.append("new,");
    w.append("contents\n");
    EXPECT_EQ(test::slurp(path), "old\n") << "until the commit";
    w.commit();
  }
  EXPECT_EQ(test::slurp(path), "new,contents\n");
  EXPECT_NE(inode(), before) << "a new file, not the old one rewritten";
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.file("out"))) files += e.exists() ? 1 : 0;
  EXPECT_EQ(files, 1u) << "the old file is gone, no temporary left";
  std::filesystem::create_directories(dir.file("out/table"));
  try {
    write_file_atomically(dir.file("out/table"), "x");
    FAIL() << "a folder was replaced";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("out/table: cannot rename into place"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_directory(dir.file("out/table")));
  files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.file("out"))) files += e.exists() ? 1 : 0;
  EXPECT_EQ(files, 2u) << "d.csv and the folder: no temporary left";
}

// The vectorised newline count against a plain count, on strings of every length up to a
// few blocks and on long runs of newlines that fill each byte lane to its 255 (UBSan runs
// this: the lanes must count without overflow).
TEST(CsvScan, CountsNewlinesAsAPlainCountDoes) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 3);
  for (std::size_t n = 0; n < 100; ++n) {
    std::string s(n, 'x');
    for (char& c : s) c = byte(rng) == 0 ? '\n' : 'a';
    EXPECT_EQ(csv_scan::count_newlines(s), static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'))) << n;
  }
  for (std::size_t n : {16u * 255u, 16u * 255u + 1u, 16u * 256u, 100000u}) {
    const std::string all(n, '\n');
    EXPECT_EQ(csv_scan::count_newlines(all), n);
  }
}

}  // namespace
}  // namespace magnav
