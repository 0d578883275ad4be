#include "paper/wording.hpp"

#include "core/format.hpp"

namespace magnav::paper {

std::string with_thousands(double v) {
  std::string s = format("%.0f", v);
  const std::size_t digits_start = !s.empty() && s.front() == '-' ? 1 : 0;
  for (int k = static_cast<int>(s.size()) - 3; k > static_cast<int>(digits_start); k -= 3)
    s.insert(static_cast<std::size_t>(k), ",");
  return s;
}

std::string ordinal_word(int n) {
  static const char* words[] = {"first", "second",  "third",  "fourth", "fifth",
                                "sixth", "seventh", "eighth", "ninth",  "tenth"};
  if (n >= 1 && n <= 10) return words[n - 1];
  return std::to_string(n) + "th";
}

std::string capitalised_count(int n) {
  static const char* words[] = {"One", "Two", "Three", "Four", "Five", "Six", "Seven", "Eight", "Nine", "Ten"};
  if (n >= 1 && n <= 10) return words[n - 1];
  return std::to_string(n);
}

}  // namespace magnav::paper
