// Writing telemetry CSV (telemetry.hpp): numbers of at most four decimals as that decimal,
// the rest by the shortest round trip; the file atomically.
#include "core/telemetry.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/atomic_file.hpp"
#include "core/huge_pages.hpp"

namespace magnav {

namespace {

// Most numbers in a log have at most four decimals (the simulator records at 1e-4; loggers
// print fixed decimals). Such a value is written as that decimal, trailing zeros dropped,
// without the general shortest-digits search (~10x the work): the decimal m / 10^4 reads
// back to v exactly when the correctly rounded quotient is v, and below 1e11 two such
// decimals are farther apart than v's rounding, so no shorter one reads back to v too.
// write_decimals<D>(dst, v, exact): v as its nearest decimal of D places (D even), at most
// 24 bytes at dst; returns the end, or nullptr when `exact` and v is not such a decimal, or
// when v is too large for the integer path (|v| 10^D must stay below 2^51).
template <int D>
char* write_decimals(char* dst, double v, bool exact) {
  static_assert(D % 2 == 0 && D >= 2 && D <= 6);
  constexpr double kScale = D == 2 ? 1e2 : D == 4 ? 1e4 : 1e6;
  constexpr uint64_t kScaleInt = D == 2 ? 100 : D == 4 ? 10000 : 1000000;
  if (!(std::fabs(v) < 2e15 / kScale)) return nullptr;
  // The nearest integer to v * 10^D without a libm call: adding and taking away 1.5 * 2^52
  // leaves no fraction bits (round to nearest even; ties are checked below anyway).
  constexpr double kRound = 0x1.8p52;
  const double m = (v * kScale + kRound) - kRound;
  if (exact && m / kScale != v) return nullptr;
  // Written forward, two digits at a time from a table; no call, no variable-length copy.
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  const int64_t q = static_cast<int64_t>(m);
  // An exact -0 keeps its sign (it reads back as -0); a value rounded to 0 is written "0".
  if (q < 0 || (exact && std::signbit(v))) *dst++ = '-';
  const uint64_t u = static_cast<uint64_t>(q < 0 ? -q : q);
  uint64_t whole = u / kScaleInt;
  uint32_t frac = static_cast<uint32_t>(u - whole * kScaleInt);
  int digits = 1;
  for (uint64_t t = whole; t >= 10; t /= 10) ++digits;
  char* p = dst + digits;
  for (; whole >= 100; whole /= 100) {
    p -= 2;
    std::memcpy(p, kPairs + 2 * (whole % 100), 2);
  }
  if (whole >= 10) {
    std::memcpy(p - 2, kPairs + 2 * whole, 2);
  } else {
    p[-1] = static_cast<char>('0' + whole);
  }
  dst += digits;
  if (frac == 0) return dst;
  *dst++ = '.';
  // The D decimals, last pair first, then the trailing zeros dropped.
  for (int k = D - 2; k >= 0; k -= 2, frac /= 100) std::memcpy(dst + k, kPairs + 2 * (frac % 100), 2);
  char* last = dst + D;
  while (last[-1] == '0') --last;
  return last;
}

}  // namespace

char* write_csv_number(char* dst, double v) {
  if (char* e = write_decimals<4>(dst, v, true)) return e;
  auto [end, ec] = std::to_chars(dst, dst + 32, v);
  return ec == std::errc() ? end : dst;
}

char* write_csv_number_rounded(char* dst, double v, RoundedDecimals decimals) {
  char* e = decimals == RoundedDecimals::six ? write_decimals<6>(dst, v, false) : write_decimals<4>(dst, v, false);
  return e ? e : write_csv_number(dst, v);
}

void append_csv_number(std::string& out, double v) {
  char buf[32];
  out.append(buf, static_cast<std::size_t>(write_csv_number(buf, v) - buf));
}

std::string format_telemetry_csv(const TelemetryTable& table) {
  std::string out;
  for (std::size_t i = 0; i < table.names.size(); ++i) {
    if (i > 0) out.push_back(',');
    out += table.names[i];
  }
  out.push_back('\n');
  // About eight bytes a cell: reserved once. Each row is written into a buffer through a
  // cursor and appended whole: one append a row, not one a number.
  const std::size_t cols = table.names.size();
  reserve_with_huge_pages(out, out.size() + table.rows() * cols * 8);
  std::vector<char> row(cols * 33 + 1);
  for (std::size_t r = 0; r < table.rows(); ++r) {
    char* p = row.data();
    for (std::size_t c = 0; c < cols; ++c) {
      if (c > 0) *p++ = ',';
      p = write_csv_number(p, table.columns[c][r]);
    }
    *p++ = '\n';
    out.append(row.data(), static_cast<std::size_t>(p - row.data()));
  }
  return out;
}

void write_telemetry_csv(const std::string& path, const TelemetryTable& table) {
  write_file_atomically(path, format_telemetry_csv(table));
}

}  // namespace magnav
