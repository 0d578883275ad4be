#include "analysis/limits.hpp"

#include <sstream>

#include "core/error.hpp"
#include "core/json_path.hpp"
#include "core/json_reader.hpp"

namespace magnav {

namespace {

std::string show(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::vector<Limit> limits_from_json(const nlohmann::json& doc, const std::string& source) {
  JsonObject root(doc, source, "");
  JsonArray arr = root.array("limits");
  std::vector<Limit> out;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    JsonObject o = arr.object(i);
    Limit l;
    l.path = o.string("path");
    if (l.path.empty()) o.fail("path", "must not be empty");
    try {
      json_pointer_of(l.path);
    } catch (const nlohmann::json::exception&) {
      o.fail("path", "not a valid JSON pointer: \"" + l.path + "\"");
    }
    l.min = o.optional_number("min");
    l.max = o.optional_number("max");
    l.equals = o.optional_string("equals");
    if (!l.min && !l.max && !l.equals) o.fail_here("a limit needs min, max or equals");
    if (l.min && l.max && *l.min > *l.max) o.fail("max", "is below min");
    o.finish();
    out.push_back(l);
  }
  root.finish();
  return out;
}

std::vector<std::string> check_limits(const nlohmann::json& metrics, const std::vector<Limit>& limits,
                                      const std::string& source) {
  std::vector<std::string> violations;
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const Limit& l = limits[i];
    const nlohmann::json* found = json_at(metrics, l.path);
    if (!found) {
      throw InputError(source + ": /limits/" + std::to_string(i) + "/path: the metrics have no \"" + l.path + "\"");
    }
    const nlohmann::json& v = *found;
    if (l.equals) {
      if (!v.is_string() || v.get<std::string>() != *l.equals) {
        violations.push_back(l.path + " = " + v.dump() + ", expected \"" + *l.equals + "\"");
      }
    }
    if (!l.min && !l.max) continue;
    if (v.is_null()) {
      violations.push_back(l.path + " = null (the run never reached it)");
      continue;
    }
    if (!v.is_number()) {
      violations.push_back(l.path + " = " + v.dump() + " is not a number");
      continue;
    }
    double d = v.get<double>();
    if (l.min && d < *l.min) violations.push_back(l.path + " = " + show(d) + " < min " + show(*l.min));
    if (l.max && d > *l.max) violations.push_back(l.path + " = " + show(d) + " > max " + show(*l.max));
  }
  return violations;
}

}  // namespace magnav
