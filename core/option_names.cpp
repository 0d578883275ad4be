#include "core/option_names.hpp"

#include <algorithm>
#include <cctype>

namespace magnav {

std::string option_ref(std::string_view declared) { return "`" + std::string(declared) + "`"; }

namespace {

bool is_declared_name(std::string_view s) {
  return !s.empty() && std::islower(static_cast<unsigned char>(s.front())) &&
         std::all_of(s.begin(), s.end(), [](char c) {
           return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) ||
                  c == '_';
         });
}

}  // namespace

std::string spell_options(std::string_view message, OptionSpelling spelling) {
  std::string out;
  std::size_t at = 0;
  while (at < message.size()) {
    const std::size_t open = message.find('`', at);
    const std::size_t close = open == std::string_view::npos ? open : message.find('`', open + 1);
    if (close == std::string_view::npos) break;
    const std::string_view name = message.substr(open + 1, close - open - 1);
    out.append(message.substr(at, open - at));
    if (!is_declared_name(name)) {
      out.append(message.substr(open, close + 1 - open));
    } else if (spelling == OptionSpelling::cli) {
      std::string flag = "--" + std::string(name);
      std::replace(flag.begin(), flag.end(), '_', '-');
      out += flag;
    } else {
      out += std::string(name) + "=";
    }
    at = close + 1;
  }
  out.append(message.substr(std::min(at, message.size())));
  return out;
}

}  // namespace magnav
