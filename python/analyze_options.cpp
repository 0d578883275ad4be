#include "python/analyze_options.hpp"

#include "core/json_reader.hpp"

namespace magnav::python {

AnalyzeOptions analyze_options_from_json(const nlohmann::json& options) {
  AnalyzeOptions r;
  AlignOptions& al = r.analysis.align;
  MetricsOptions& m = r.analysis.metrics;
  SegmentRule& seg = r.segments;
  JsonObject o(options, "magnav.analyze", "");
  if (o.has("channel")) {
    const std::string c = o.choice("channel", {"auto", "true", "estimated"});
    al.channel = c == "true" ? ErrorChannel::truth : c == "estimated" ? ErrorChannel::estimated : ErrorChannel::automatic;
  }
  m.end.lost_threshold_mm = o.number_or("lost_threshold_mm", m.end.lost_threshold_mm, Bounds::positive());
  m.end.lost_time_s = o.number_or("lost_time_s", m.end.lost_time_s, Bounds::non_negative());
  m.lost_distance_mm = o.number_or("lost_distance_mm", m.lost_distance_mm, Bounds::non_negative());
  m.end.fall_deg = o.number_or("fall_deg", m.end.fall_deg, Bounds::positive());
  m.steady_skip_mm = o.number_or("steady_skip_mm", m.steady_skip_mm, Bounds::non_negative());
  m.completion_tolerance_mm = o.number_or("completion_tolerance_mm", m.completion_tolerance_mm, Bounds::non_negative());
  al.gate_distance_mm = o.number_or("distance_gate_mm", al.gate_distance_mm, Bounds::positive());
  al.gate_heading_deg = o.number_or("heading_gate_deg", al.gate_heading_deg, Bounds::closed(0, 180));
  al.start_distance_mm = o.number_or("start_distance_mm", al.start_distance_mm, Bounds::non_negative());
  al.t_start_s = o.number_or("t_start", al.t_start_s);
  al.t_end_s = o.number_or("t_end", al.t_end_s);
  al.sensor_lead_mm = o.number_or("sensor_lead_mm", al.sensor_lead_mm);
  al.max_speed_mm_s = o.number_or("max_speed_mm_s", al.max_speed_mm_s, Bounds::positive());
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
  seg.corner_turn_deg = o.number_or("segment_corner_turn_deg", seg.corner_turn_deg, Bounds::closed(1, 180));
  seg.corner_length_mm = o.number_or("segment_corner_length_mm", seg.corner_length_mm, Bounds::positive());
  seg.corner_before_mm = o.number_or("segment_corner_before_mm", seg.corner_before_mm, Bounds::non_negative());
  seg.corner_after_mm = o.number_or("segment_corner_after_mm", seg.corner_after_mm, Bounds::non_negative());
  seg.straight_radius_mm = o.number_or("segment_straight_radius_mm", seg.straight_radius_mm, Bounds::positive());
  seg.curve_turn_deg = o.number_or("segment_curve_turn_deg", seg.curve_turn_deg, Bounds::non_negative());
  seg.window_mm = o.number_or("segment_window_mm", seg.window_mm, Bounds::positive());
  o.finish();
  return r;
}

}  // namespace magnav::python
