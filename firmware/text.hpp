// Messages without printf. On a microcontroller the printf family reaches malloc for
// floating-point conversions (newlib's does: the target build's no-heap link check caught
// it), and the firmware has no heap: this writes into a fixed buffer and truncates.
#pragma once

#include <cstddef>
#include <cstdint>

namespace magnav::fw {

class TextBuffer {
 public:
  // Writes into buf[0, size), always NUL-terminated (size >= 1).
  TextBuffer(char* buf, std::size_t size);
  TextBuffer& text(const char* s);
  TextBuffer& integer(int32_t v);
  // Six significant digits, trailing zeros dropped, as %g writes them: 12.5, 0.002,
  // 1e+06, -3.5e-05, nan, inf.
  TextBuffer& real(float v);

 private:
  void put(char c);
  char* buf_;
  std::size_t size_, len_ = 0;
};

}  // namespace magnav::fw
