// printf into a std::string, for labels and messages (the compiler checks the format).
#pragma once

#include <string>

namespace magnav {

[[gnu::format(printf, 1, 2)]] std::string format(const char* fmt, ...);

}  // namespace magnav
