// Scanning a CSV's bytes quickly, for the telemetry reader (telemetry_read.cpp): the
// newlines in a stretch (to size columns once), a plain decimal number by Clinger's fast
// path (the same double as std::from_chars, or a request for it), and the end of a field
// nobody reads. Inline: each is called per field or per block of a million-row log.
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace magnav::csv_scan {

// How many '\n' bytes s holds. A bound on its rows (one more for a last line without one),
// to size the columns once: sixteen bytes to a compare (GCC and Clang vector types: SSE2 on
// x86-64, NEON on ARM), counted in unsigned byte lanes that are emptied every 255 blocks, before
// one can wrap. 12 ms for the benchmark's 100 MB log here, a twentieth of parsing it.
inline std::size_t count_newlines(std::string_view s) {
  using Bytes = signed char __attribute__((vector_size(16)));
  using Counts = unsigned char __attribute__((vector_size(16)));  // unsigned: wrapping is defined
  constexpr std::size_t kWidth = sizeof(Bytes), kBlocksPerSum = 255;
  Bytes newline;
  for (std::size_t k = 0; k < kWidth; ++k) newline[k] = '\n';
  const char* p = s.data();
  std::size_t left = s.size(), count = 0;
  while (left >= kWidth) {
    Counts lanes{};  // each lane counts up as its compares give all ones (255, i.e. -1 mod 256)
    const std::size_t blocks = std::min(left / kWidth, kBlocksPerSum);
    for (std::size_t b = 0; b < blocks; ++b, p += kWidth) {
      Bytes v;
      std::memcpy(&v, p, kWidth);
      lanes -= reinterpret_cast<Counts>(v == newline);
    }
    left -= blocks * kWidth;
    for (std::size_t k = 0; k < kWidth; ++k) count += lanes[k];
  }
  for (; left > 0; --left, ++p) count += *p == '\n';
  return count;
}

// m = m * 10^k + the k decimal digits at p; returns the first non-digit. Byte by byte: a
// log's numbers are short (a few digits each side of the point), where eight-bytes-at-a-time
// (SWAR) parsing measured slower here. kToNewline: the caller knows a '\n' lies at or before
// `end` (which is readable), so the run of digits stops by itself, with no bound check.
template <bool kToNewline>
inline const char* accumulate_digits(const char* p, const char* end, uint64_t& m) {
  for (; (kToNewline || p < end) && static_cast<unsigned>(*p - '0') < 10; ++p)
    m = m * 10 + static_cast<unsigned>(*p - '0');
  return p;
}

// The common case without from_chars: [+-]digits[.digits][(e|E)[+-]digits] with at most
// 19 significant digits whose value fits in 53 bits and a decimal exponent within 22.
// Then the mantissa and the power of ten are both exact doubles and one division or
// multiplication is correctly rounded (Clinger's fast path): the same double as
// from_chars. Returns the end of the number, or nullptr to ask for the general parser.
// kToNewline as for accumulate_digits: every byte up to `end` may be read.
template <bool kToNewline = false>
inline const char* parse_plain_number(const char* p, const char* end, double& out) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const auto more = [&] { return kToNewline || p < end; };
  bool negative = false;
  if (more() && (*p == '-' || *p == '+')) negative = *p++ == '-';
  uint64_t m = 0;
  int exp10 = 0;
  const char* first = p;
  p = accumulate_digits<kToNewline>(p, end, m);
  int digits = static_cast<int>(p - first);
  bool any = p > first;
  if (more() && *p == '.') {
    const char* frac = ++p;
    p = accumulate_digits<kToNewline>(p, end, m);
    digits += static_cast<int>(p - frac);
    exp10 -= static_cast<int>(p - frac);
    any = any || p > frac;
  }
  if (!any || digits > 19) return nullptr;
  if (more() && (*p == 'e' || *p == 'E')) {
    ++p;
    bool eneg = false;
    if (more() && (*p == '-' || *p == '+')) eneg = *p++ == '-';
    const char* e0 = p;
    int e = 0;
    for (; more() && static_cast<unsigned>(*p - '0') < 10 && e < 1000; ++p) e = e * 10 + (*p - '0');
    if (p == e0 || e >= 1000) return nullptr;
    exp10 += eneg ? -e : e;
  }
  if (m > (uint64_t{1} << 53) || exp10 < -22 || exp10 > 22) return nullptr;
  const double v = static_cast<double>(m);
  out = exp10 < 0 ? v / kPow10[-exp10] : v * kPow10[exp10];
  if (negative) out = -out;
  return p;
}

// The end of a field nobody reads: the first ',' or '\n' at or after p, or end. Eight bytes
// at a time while eight remain (a log's fields are short: one word usually holds the end);
// in each, a byte equal to the one sought is a zero byte of the word XOR it, and the
// lowest flag of the classic zero-byte test (x - 0x01..) & ~x & 0x80.. marks the first one
// exactly (a borrow can only flag bytes above it). Bytes are little-endian in the word.
inline const char* skip_field(const char* p, const char* end) {
  constexpr uint64_t kOnes = 0x0101010101010101ull, kHighs = 0x8080808080808080ull;
  static_assert(std::endian::native == std::endian::little);
  while (end - p >= 8) {
    uint64_t w;
    std::memcpy(&w, p, 8);
    const uint64_t comma = w ^ (kOnes * ','), newline = w ^ (kOnes * '\n');
    const uint64_t hits = (((comma - kOnes) & ~comma) | ((newline - kOnes) & ~newline)) & kHighs;
    if (hits) return p + (std::countr_zero(hits) >> 3);
    p += 8;
  }
  while (p < end && *p != ',' && *p != '\n') ++p;
  return p;
}

}  // namespace magnav::csv_scan
