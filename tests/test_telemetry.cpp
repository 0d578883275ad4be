#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/telemetry.hpp"
#include "tests/test_support.hpp"

namespace magnav {
namespace {

std::string parse_error(const std::string& text) {
  try {
    parse_telemetry_csv(text, "log.csv");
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
  const double specials[] = {0.0, -0.0, 1e-300, -1e300, 0.1, 1.0 / 3.0, 123456789.123456789,
                             std::numeric_limits<double>::denorm_min()};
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

TEST(Telemetry, HeaderDrivenOptionalAndExtraColumns) {
  // A real robot's log: three columns, in its own order, with spaces and CRLF.
  std::string text = "# robot v2 log\r\ne_est_mm, t_s , s_odom_mm, mode\r\n0.5, 0.00, 0, 3\r\n-1.25,0.02,2.8,3\r\n\r\n";
  TelemetryTable t = parse_telemetry_csv(text, "log.csv");
  EXPECT_EQ(t.rows(), 2u);
  ASSERT_TRUE(t.has("mode"));
  EXPECT_FALSE(t.has("x_mm"));
  EXPECT_DOUBLE_EQ((*t.column("e_est_mm"))[1], -1.25);
  EXPECT_DOUBLE_EQ((*t.column("s_odom_mm"))[1], 2.8);
  TelemetryTable ignored = parse_telemetry_csv(text, "log.csv", {.keep_extra_columns = false});
  EXPECT_FALSE(ignored.has("mode"));
  EXPECT_EQ(ignored.names.size(), 3u);
  EXPECT_DOUBLE_EQ((*ignored.column("t_s"))[1], 0.02);
  // Without keeping them, extra columns are not even parsed.
  EXPECT_NO_THROW(parse_telemetry_csv("t_s,e_est_mm,mode\n0,1,fast\n", "x", {.keep_extra_columns = false}));
}

TEST(Telemetry, LastLineWithoutNewlineIsAcceptedWhenComplete) {
  TelemetryTable t = parse_telemetry_csv("t_s,e_true_mm\n0,1\n0.1,2", "log.csv");
  EXPECT_EQ(t.rows(), 2u);
}

TEST(Telemetry, EachBadInputNamesFileLineAndColumn) {
  struct Case { std::string text, expect; };
  const Case cases[] = {
      {"", "log.csv: empty file (no header line)"},
      {"# only a comment\n\n", "log.csv: empty file"},
      {"t_s,x_mm\n0,1\n", "log.csv:1: missing required column: need 'e_true_mm' or 'e_est_mm'"},
      {"x_mm,e_true_mm\n0,1\n", "log.csv:1: missing required column 't_s'"},
      {"t_s,e_true_mm,t_s\n", "log.csv:1:15: duplicate column 't_s'"},
      {"t_s,,e_true_mm\n", "log.csv:1:5: empty column name"},
      {"t_s,e_true_mm\n0,1\n0.1,abc\n", "log.csv:3:5: non-numeric value 'abc' in column 'e_true_mm'"},
      {"t_s,e_true_mm\n0,1\n0.1,nan\n", "log.csv:3:5: non-finite value 'nan' in column 'e_true_mm'"},
      {"t_s,e_true_mm\n0,inf\n", "log.csv:2:3: non-finite value 'inf'"},
      {"t_s,e_true_mm\n0,1\n0.1,1,2\n", "log.csv:3: expected 2 fields, got 3"},
      {"t_s,e_true_mm\n0,1\n0.1\n", "log.csv:3: expected 2 fields, got 1"},
      {"t_s,e_true_mm,x_mm\n0,1,2\n0.1,2", "log.csv:3: truncated last line (2 of 3 fields)"},
      {"t_s,e_true_mm\n0.2,1\n0.1,1\n", "log.csv:3:1: time goes backwards"},
      {"t_s,e_true_mm\n0.2,\n", "log.csv:2:5: empty field in column 'e_true_mm'"},
      {"t_s,e_true_mm\n0.2,1e999\n", "log.csv:2:5: non-numeric value '1e999'"},
  };
  for (const Case& c : cases) {
    std::string err = parse_error(c.text);
    EXPECT_NE(err.find(c.expect), std::string::npos) << "got: '" << err << "'\nwanted: " << c.expect;
  }
}

TEST(Telemetry, MissingFileIsAnInputError) {
  EXPECT_THROW(read_telemetry_csv("/nonexistent/log.csv"), InputError);
}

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
