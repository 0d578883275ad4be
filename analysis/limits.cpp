#include "analysis/limits.hpp"

#include "core/error.hpp"
#include "core/json_path.hpp"
#include "core/json_reader.hpp"

namespace magnav {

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

}  // namespace magnav
