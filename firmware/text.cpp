#include "firmware/text.hpp"

namespace magnav::fw {

TextBuffer::TextBuffer(char* buf, std::size_t size) : buf_(buf), size_(size) {
  if (size_ > 0) buf_[0] = '\0';
}

void TextBuffer::put(char c) {
  if (len_ + 1 >= size_) return;
  buf_[len_++] = c;
  buf_[len_] = '\0';
}

TextBuffer& TextBuffer::text(const char* s) {
  while (*s) put(*s++);
  return *this;
}

TextBuffer& TextBuffer::integer(int32_t v) {
  char digits[12];
  int n = 0;
  uint32_t u = v < 0 ? 0u - static_cast<uint32_t>(v) : static_cast<uint32_t>(v);
  do {
    digits[n++] = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u != 0);
  if (v < 0) put('-');
  while (n > 0) put(digits[--n]);
  return *this;
}

TextBuffer& TextBuffer::real(float value) {
  double v = value;
  if (v != v) return text("nan");
  if (v < 0) {
    put('-');
    v = -v;
  }
  if (v > 3.5e38) return text("inf");
  if (v == 0.0) return text("0");
  // Decimal exponent and six significant digits: m in [100000, 999999], v ~ m * 10^(e - 5).
  int e = 0;
  double scaled = v;
  while (scaled >= 10.0) scaled /= 10.0, ++e;
  while (scaled < 1.0) scaled *= 10.0, --e;
  uint32_t m = static_cast<uint32_t>(scaled * 100000.0 + 0.5);
  if (m >= 1000000) m /= 10, ++e;
  char d[6];
  for (int i = 5; i >= 0; --i, m /= 10) d[i] = static_cast<char>('0' + m % 10);
  int last = 5;  // the last significant digit after dropping trailing zeros
  while (last > 0 && d[last] == '0') --last;
  if (e < -4 || e >= 6) {
    put(d[0]);
    if (last > 0) put('.');
    for (int i = 1; i <= last; ++i) put(d[i]);
    put('e');
    put(e < 0 ? '-' : '+');
    const int ae = e < 0 ? -e : e;
    if (ae < 10) put('0');
    return integer(ae);
  }
  if (e < 0) {
    put('0');
    put('.');
    for (int i = -1; i > e; --i) put('0');
    for (int i = 0; i <= last; ++i) put(d[i]);
    return *this;
  }
  for (int i = 0; i <= e; ++i) put(d[i]);
  if (last > e) {
    put('.');
    for (int i = e + 1; i <= last; ++i) put(d[i]);
  }
  return *this;
}

}  // namespace magnav::fw
