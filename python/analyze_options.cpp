#include "python/analyze_options.hpp"

#include "core/json_reader.hpp"

namespace magnav::python {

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
  for (const AnalysisNumberOption& n : analysis_number_options()) {
    double& field = n.field(r.analysis);
    field = o.number_or(n.name, field, n.bounds);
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
  if (o.has("route_end_tag")) r.analysis.route.end_tag = static_cast<int>(o.integer("route_end_tag", 1, 1 << 30));
  if (o.has("closed")) r.course.closed = o.boolean_or("closed", false);
  if (o.has("line_width_mm")) r.course.line_width_mm = o.number("line_width_mm", Bounds::positive());
  for (const SegmentRuleOption& n : kSegmentRuleOptions) {
    r.segments.*n.field = o.number_or(n.name, r.segments.*n.field, n.bounds);
  }
  o.finish();
  return r;
}

}  // namespace magnav::python
