// Words for numbers in figure captions: "12,000", "second", "Five".
#pragma once

#include <string>

namespace magnav::paper {

// A whole number with thousands separators: 12000 -> "12,000".
std::string with_thousands(double v);
// 1 -> "first", 2 -> "second" ... 10 -> "tenth", then "11th".
std::string ordinal_word(int n);
// 1 -> "One" ... 10 -> "Ten", then the digits.
std::string capitalised_count(int n);

}  // namespace magnav::paper
