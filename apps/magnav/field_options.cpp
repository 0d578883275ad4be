#include "apps/magnav/field_options.hpp"

#include <algorithm>
#include <cstdlib>

#include "core/error.hpp"
#include "core/json_reader.hpp"

namespace magnav::cli {

std::pair<std::string, std::string> parse_rename(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError("--rename " + text + ": expected NEW=OLD, e.g. x_m=odom_x");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::string flag_of(const char* declared_name) {
  std::string flag = "--" + std::string(declared_name);
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

void check_bounds(CLI::Option& option, const Bounds& bounds) {
  if (!(bounds.gt || bounds.ge || bounds.lt || bounds.le)) return;
  // Text that is no number is left to CLI11's conversion, which says so.
  option.check(CLI::Validator(
      [bounds](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') return {};
        return bounds_violation(v, bounds);
      },
      bounds_text(bounds)));
}

std::string option_help(const char* help, const char* unit, const char* name) {
  const std::string u = unit, n = name;
  const bool named = u.empty() || (n.size() > u.size() && n.ends_with("_" + u));
  return named ? std::string(help) : std::string(help) + " (" + u + ")";
}

}  // namespace magnav::cli
