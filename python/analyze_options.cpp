#include "python/analyze_options.hpp"

#include "core/declared_field_json.hpp"
#include "core/json_reader.hpp"

namespace magnav::python {

namespace {

// Every field of the table the options give, validated as a file's would be.
template <class Root>
void read_fields(JsonObject& o, std::span<const DeclaredField<Root>> table, Root& into) {
  for (const DeclaredField<Root>& f : table) {
    if (!o.has(f.name)) continue;
    const std::optional<FieldError> e = set_field_json(into, f, o.value(f.name));
    if (e) o.fail(f.name, e->why);
  }
}

}  // namespace

AnalyzeOptions analyze_options_from_json(const nlohmann::json& options) {
  AnalyzeOptions r;
  AlignOptions& al = r.analysis.align;
  JsonObject o(options, "magnav.analyze", "");
  if (o.has("channel")) {
    const std::string c = o.choice("channel", {"auto", "true", "estimated"});
    al.channel = c == "true"        ? ErrorChannel::truth
                 : c == "estimated" ? ErrorChannel::estimated
                                    : ErrorChannel::automatic;
  }
  if (o.has("rename")) {
    JsonObject renames = o.object("rename");
    for (const auto& [to, from] : renames.entries()) {
      if (!from->is_string()) renames.fail(to, "expected the log's column name (a string)");
      r.analysis.renames.emplace_back(to, from->get<std::string>());
    }
  }
  if (o.has("route")) {
    std::vector<std::string> branches;
    JsonArray a = o.array("route");
    for (std::size_t i = 0; i < a.size(); ++i) branches.push_back(a.string(i));
    r.analysis.route.planned = branches;
  }
  read_fields(o, analysis_option_fields(), r.analysis);
  read_fields(o, segment_rule_fields(), r.segments);
  read_fields(o, course_option_fields(), r.course);
  o.finish();
  return r;
}

}  // namespace magnav::python
