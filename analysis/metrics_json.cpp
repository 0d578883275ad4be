#include "analysis/metrics_json.hpp"

#include "core/json_fields.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/track_json.hpp"

namespace magnav {

namespace {

// segment_rule's fields by name, both ways.
constexpr std::pair<const char*, double SegmentRule::*> kSegmentRuleFields[] = {
    {"corner_turn_deg", &SegmentRule::corner_turn_deg},
    {"corner_length_mm", &SegmentRule::corner_length_mm},
    {"corner_before_mm", &SegmentRule::corner_before_mm},
    {"corner_after_mm", &SegmentRule::corner_after_mm},
    {"straight_radius_mm", &SegmentRule::straight_radius_mm},
    {"curve_turn_deg", &SegmentRule::curve_turn_deg},
    {"window_mm", &SegmentRule::window_mm}};

nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
// An unbounded time window is written as null.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// Time-weighted: the span as time_s; distance-weighted: time_s null, the span as travel_mm.
nlohmann::json stats_json(const ErrorStats& s, Weighting w) {
  nlohmann::json j = {{"max_abs_mm", opt(s.max_abs_mm)},
                      {"rmse_mm", opt(s.rmse_mm)},
                      {"mean_abs_mm", opt(s.mean_abs_mm)},
                      {"mean_signed_mm", opt(s.mean_signed_mm)},
                      {"median_abs_mm", opt(s.median_abs_mm)},
                      {"std_mm", opt(s.std_mm)},
                      {"sample_mean_abs_mm", opt(s.sample_mean_abs_mm)},
                      {"samples", s.samples},
                      {"peak_at_mm", opt(s.peak_at_mm)},
                      {"rebound_mm", opt(s.rebound_mm)},
                      {"settle_mm", opt(s.settle_mm)}};
  if (w == Weighting::time) {
    j["time_s"] = s.span;
  } else {
    j["time_s"] = nullptr;
    j["travel_mm"] = s.span;
  }
  return j;
}

nlohmann::json channel_json(const ChannelMetrics& c, bool closed, Weighting w) {
  nlohmann::json j;
  j["error_channel"] = channel_name(c.channel);
  nlohmann::json overall = stats_json(c.overall, w);
  const nlohmann::json integral = c.overall.samples ? nlohmann::json(c.overall.abs_integral) : nlohmann::json(nullptr);
  // The IAE is a time integral: without a clock it is null, and ∫|e| ds is the area.
  overall["iae_mm_s"] = w == Weighting::time ? integral : nlohmann::json(nullptr);
  if (w == Weighting::distance) overall["abs_area_mm2"] = integral;
  j["overall"] = overall;
  nlohmann::json by_kind;
  for (RegionKind k : kRegionKinds) {
    if (!kind_reported(c, k)) continue;
    const KindMetrics& km = c.kind(k);
    nlohmann::json e = stats_json(km.stats, w);
    if (k == RegionKind::curve) e["steady_state_mm"] = opt(km.steady_state_mm);
    by_kind[region_kind_name(k)] = e;
  }
  j["by_kind"] = by_kind;
  nlohmann::json segs = nlohmann::json::array();
  for (const SegmentMetrics& s : c.segments) {
    nlohmann::json e = stats_json(s.stats, w);
    e["name"] = s.name;
    e["kind"] = region_kind_name(s.kind);
    add_region_shape(e, s.shape);
    if (closed) e["lap"] = s.lap;
    e["s_start_mm"] = s.s_start_mm;
    e["s_end_mm"] = s.s_end_mm;
    e["completed"] = s.completed;
    if (s.kind == RegionKind::curve) e["steady_state_mm"] = opt(s.steady_state_mm);
    segs.push_back(e);
  }
  j["segments"] = segs;
  if (closed) {
    nlohmann::json laps = nlohmann::json::array();
    for (const LapMetrics& l : c.laps) {
      laps.push_back({{"lap", l.lap},
                      {"t_start_s", finite_or_null(l.t_start_s)},
                      {"t_end_s", finite_or_null(l.t_end_s)},
                      {"complete", l.complete},
                      {"rmse_mm", opt(l.stats.rmse_mm)},
                      {"mean_abs_mm", opt(l.stats.mean_abs_mm)},
                      {"max_abs_mm", opt(l.stats.max_abs_mm)},
                      {"samples", l.stats.samples}});
    }
    j["laps"] = laps;
  }
  return j;
}

// A strict reader of the fields metrics_to_json writes (core/json_fields.hpp); errors name
// the JSON path.
class MetricsReader : public JsonFields {
 public:
  using JsonFields::JsonFields;

  ErrorStats stats(const nlohmann::json& j, const std::string& path, Weighting w) const {
    ErrorStats s;
    s.max_abs_mm = optional_number(j, "max_abs_mm", path);
    s.rmse_mm = optional_number(j, "rmse_mm", path);
    s.mean_abs_mm = optional_number(j, "mean_abs_mm", path);
    s.mean_signed_mm = optional_number(j, "mean_signed_mm", path);
    s.median_abs_mm = optional_number(j, "median_abs_mm", path);
    s.std_mm = optional_number(j, "std_mm", path);
    s.sample_mean_abs_mm = optional_number(j, "sample_mean_abs_mm", path);
    s.peak_at_mm = optional_number(j, "peak_at_mm", path);
    s.rebound_mm = optional_number(j, "rebound_mm", path);
    s.settle_mm = optional_number(j, "settle_mm", path);
    s.samples = count(j, "samples", path);
    s.span = w == Weighting::time ? number(j, "time_s", path) : number(j, "travel_mm", path);
    return s;
  }

  RegionKind kind(const nlohmann::json& j, const std::string& path) const {
    const std::string name = text(j, "kind", path);
    if (const auto k = region_kind_from_name(name)) return *k;
    fail(path + "/kind", "unknown region kind \"" + name + "\"");
  }

  // One channel: its overall and per-kind figures, and the segments and laps when present.
  ChannelMetrics channel(const nlohmann::json& j, const std::string& path, bool closed, Weighting w) const {
    ChannelMetrics c;
    const std::string name = text(j, "error_channel", path);
    const std::optional<Channel> ch = channel_from_name(name);
    if (!ch) fail(path + "/error_channel", "\"" + name + "\" is not a channel (true or estimated)");
    c.channel = *ch;
    c.overall = stats(at(j, "overall", path), path + "/overall", w);
    const char* integral = w == Weighting::time ? "iae_mm_s" : "abs_area_mm2";
    if (const auto v = optional_number(at(j, "overall", path), integral, path + "/overall"))
      c.overall.abs_integral = *v;
    const nlohmann::json& by_kind = at(j, "by_kind", path);
    for (RegionKind k : kRegionKinds) {
      const std::string kp = path + "/by_kind/" + region_kind_name(k);
      if (kind_is_optional(k) && !(by_kind.is_object() && by_kind.contains(region_kind_name(k)))) continue;
      const nlohmann::json& e = at(by_kind, region_kind_name(k), path + "/by_kind");
      KindMetrics& km = c.kind(k);
      km.stats = stats(e, kp, w);
      if (k == RegionKind::curve) km.steady_state_mm = optional_number(e, "steady_state_mm", kp);
    }
    if (j.contains("segments")) {
      const nlohmann::json& segs = j["segments"];
      if (!segs.is_array()) fail(path + "/segments", "expected an array");
      for (std::size_t i = 0; i < segs.size(); ++i) {
        const std::string sp = path + "/segments/" + std::to_string(i);
        SegmentMetrics seg;
        seg.name = text(segs[i], "name", sp);
        seg.kind = kind(segs[i], sp);
        seg.lap = closed ? integer(segs[i], "lap", sp) : -1;
        seg.s_start_mm = number(segs[i], "s_start_mm", sp);
        seg.s_end_mm = number(segs[i], "s_end_mm", sp);
        seg.completed = boolean(segs[i], "completed", sp);
        seg.stats = stats(segs[i], sp, w);
        if (segs[i].contains("turn_deg")) seg.shape.turn_deg = number(segs[i], "turn_deg", sp);
        if (segs[i].contains("radius_mm")) seg.shape.radius_mm = number(segs[i], "radius_mm", sp);
        if (seg.kind == RegionKind::curve) seg.steady_state_mm = optional_number(segs[i], "steady_state_mm", sp);
        c.segments.push_back(seg);
      }
    }
    if (closed && j.contains("laps")) {
      const nlohmann::json& laps = j["laps"];
      if (!laps.is_array()) fail(path + "/laps", "expected an array");
      for (std::size_t i = 0; i < laps.size(); ++i) {
        const std::string lp = path + "/laps/" + std::to_string(i);
        LapMetrics l;
        l.lap = integer(laps[i], "lap", lp);
        l.t_start_s = optional_number(laps[i], "t_start_s", lp).value_or(NAN);
        l.t_end_s = optional_number(laps[i], "t_end_s", lp).value_or(NAN);
        l.complete = boolean(laps[i], "complete", lp);
        l.stats.rmse_mm = optional_number(laps[i], "rmse_mm", lp);
        l.stats.mean_abs_mm = optional_number(laps[i], "mean_abs_mm", lp);
        l.stats.max_abs_mm = optional_number(laps[i], "max_abs_mm", lp);
        l.stats.samples = count(laps[i], "samples", lp);
        c.laps.push_back(l);
      }
    }
    return c;
  }
};

double finite_or_infinite(const MetricsReader& r, const nlohmann::json& j, const char* key, const std::string& path,
                          double inf) {
  const auto v = r.optional_number(j, key, path);
  return v ? *v : inf;
}

}  // namespace

nlohmann::json metrics_to_json(const RunMetrics& m, const RunInputs& in) {
  nlohmann::json j = channel_json(m.primary, m.closed, m.weighting);
  j["schema_version"] = kMetricsSchemaVersion;
  j["name"] = in.name;
  j["inputs"] = {{"telemetry", in.telemetry}, {"track", in.track}};
  j["status"] = run_status_name(m.status);
  j["status_reason"] = m.status_reason;
  j["distance_mm"] = m.distance_mm;
  j["max_s_mm"] = m.max_s_mm;
  j["track_length_mm"] = m.track_length_mm;
  j["closed"] = m.closed;
  if (m.closed) j["laps_completed"] = m.laps_completed;
  j["weighting"] = weighting_name(m.weighting);
  j["duration_s"] = opt(m.duration_s);
  j["s_source"] = m.s_source;
  j["regions_from"] = region_source_name(m.regions_from);
  if (m.segment_rule) {
    nlohmann::json& rule = j["segment_rule"] = nlohmann::json::object();
    for (const auto& [name, field] : kSegmentRuleFields) rule[name] = (*m.segment_rule).*field;
  }
  j["samples"] = {{"total", m.samples_total}, {"used", m.samples_used}, {"scored", m.samples_scored}};
  j["outside"] = {{"before_start", m.outside.before_start}, {"after_end", m.outside.after_end},
                  {"off_line", m.outside.off_line},         {"against_heading", m.outside.against_heading},
                  {"no_position", m.outside.no_position},   {"too_fast", m.outside.too_fast}};
  j["projection"] = {{"samples", m.projection.samples},
                     {"off_perpendicular", m.projection.off_perpendicular},
                     {"widened", m.projection.widened},
                     {"tolerance_mm", kPerpendicularToleranceMm}};
  j["pitch"] = {{"std_deg", opt(m.pitch_std_deg)},
                {"max_abs_deg", opt(m.pitch_max_abs_deg)},
                {"source", m.pitch_source.empty() ? nlohmann::json() : nlohmann::json(m.pitch_source)}};
  j["heading_error"] = m.heading ? nlohmann::json{{"at", heading_point_name(m.heading->at)},
                                                  {"samples", m.heading->samples},
                                                  {"rms_deg", opt(m.heading->rms_deg)},
                                                  {"max_abs_deg", opt(m.heading->max_abs_deg)}}
                                 : nlohmann::json(nullptr);
  const MetricsOptions& mo = m.gates.metrics;
  const AlignOptions& ao = m.gates.align;
  j["options"] = {
      {"lost_threshold_mm", mo.end.lost_threshold_mm}, {"lost_time_s", mo.end.lost_time_s},
      {"lost_distance_mm", mo.lost_distance_mm},       {"max_speed_mm_s", ao.max_speed_mm_s},
      {"window_margin_mm", ao.window_margin_mm},       {"fall_deg", mo.end.fall_deg},
      {"steady_skip_mm", mo.steady_skip_mm},           {"completion_tolerance_mm", mo.completion_tolerance_mm},
      {"distance_gate_mm", ao.gate_distance_mm},       {"heading_gate_deg", ao.gate_heading_deg},
      {"start_distance_mm", ao.start_distance_mm},     {"sensor_lead_mm", ao.sensor_lead_mm},
      {"t_start_s", finite_or_null(ao.t_start_s)},     {"t_end_s", finite_or_null(ao.t_end_s)}};
  nlohmann::json by_channel;
  by_channel[channel_name(m.primary.channel)] = channel_json(m.primary, m.closed, m.weighting);
  if (m.other) by_channel[channel_name(m.other->channel)] = channel_json(*m.other, m.closed, m.weighting);
  for (auto& [k, v] : by_channel.items()) {
    v.erase("segments");
    v.erase("laps");
  }
  j["by_channel"] = by_channel;
  if (m.route) {
    const auto names = [](const std::optional<std::vector<std::string>>& v) {
      return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
    };
    const RunMetrics::Route& rt = *m.route;
    j["route"] = {
        {"planned", names(rt.planned)},
        {"taken", names(rt.taken)},
        {"as_planned", rt.planned && rt.taken ? nlohmann::json(*rt.planned == *rt.taken) : nlohmann::json(nullptr)}};
  }
  return j;
}

namespace {

// The samples used and left out, and the projection's self-check.
void read_counts(const MetricsReader& r, const nlohmann::json& j, RunMetrics& m) {
  const nlohmann::json& samples = r.at(j, "samples", "");
  m.samples_total = r.count(samples, "total", "/samples");
  m.samples_used = r.count(samples, "used", "/samples");
  m.samples_scored = r.count(samples, "scored", "/samples");
  const nlohmann::json& outside = r.at(j, "outside", "");
  m.outside.before_start = r.count(outside, "before_start", "/outside");
  m.outside.after_end = r.count(outside, "after_end", "/outside");
  m.outside.off_line = r.count(outside, "off_line", "/outside");
  m.outside.against_heading = r.count(outside, "against_heading", "/outside");
  m.outside.no_position = r.count(outside, "no_position", "/outside");
  m.outside.too_fast = r.count(outside, "too_fast", "/outside");
  const nlohmann::json& projection = r.at(j, "projection", "");
  m.projection.samples = r.count(projection, "samples", "/projection");
  m.projection.off_perpendicular = r.count(projection, "off_perpendicular", "/projection");
  m.projection.widened = r.count(projection, "widened", "/projection");
}

void read_heading(const MetricsReader& r, const nlohmann::json& j, RunMetrics& m) {
  const nlohmann::json& h = r.at(j, "heading_error", "");
  if (h.is_null()) return;  // no heading logged
  HeadingStats hs;
  const std::string at = r.text(h, "at", "/heading_error");
  if (at != "axle" && at != "sensor") r.fail("/heading_error/at", "expected axle or sensor (got \"" + at + "\")");
  hs.at = at == "axle" ? HeadingPoint::axle : HeadingPoint::sensor;
  hs.samples = r.count(h, "samples", "/heading_error");
  hs.rms_deg = r.optional_number(h, "rms_deg", "/heading_error");
  hs.max_abs_deg = r.optional_number(h, "max_abs_deg", "/heading_error");
  m.heading = hs;
}

void read_route(const MetricsReader& r, const nlohmann::json& j, RunMetrics& m) {
  if (!j.contains("route")) return;  // a track without junctions
  const nlohmann::json& route = j["route"];
  RunMetrics::Route rt;
  for (const char* key : {"planned", "taken"}) {
    if (!route.contains(key)) r.fail(std::string("/route/") + key, "missing (null when unknown)");
    if (route[key].is_null()) continue;
    if (!route[key].is_array()) r.fail(std::string("/route/") + key, "expected a list of branch names or null");
    auto& list = std::string(key) == "planned" ? rt.planned : rt.taken;
    list.emplace();
    for (const nlohmann::json& name : route[key]) {
      if (!name.is_string()) r.fail(std::string("/route/") + key, "expected a list of branch names");
      list->push_back(name.get<std::string>());
    }
  }
  m.route = rt;
}

// The gates and tolerances the run was analysed with (options).
void read_gates(const MetricsReader& r, const nlohmann::json& o, AnalysisGates& gates) {
  MetricsOptions& mo = gates.metrics;
  AlignOptions& ao = gates.align;
  mo.end.lost_threshold_mm = r.number(o, "lost_threshold_mm", "/options");
  mo.end.lost_time_s = r.number(o, "lost_time_s", "/options");
  mo.lost_distance_mm = r.number(o, "lost_distance_mm", "/options");
  ao.max_speed_mm_s = r.number(o, "max_speed_mm_s", "/options");
  ao.window_margin_mm = r.number(o, "window_margin_mm", "/options");
  mo.end.fall_deg = r.number(o, "fall_deg", "/options");
  mo.steady_skip_mm = r.number(o, "steady_skip_mm", "/options");
  mo.completion_tolerance_mm = r.number(o, "completion_tolerance_mm", "/options");
  ao.gate_distance_mm = r.number(o, "distance_gate_mm", "/options");
  ao.gate_heading_deg = r.number(o, "heading_gate_deg", "/options");
  ao.start_distance_mm = r.number(o, "start_distance_mm", "/options");
  ao.sensor_lead_mm = r.number(o, "sensor_lead_mm", "/options");
  ao.t_start_s = finite_or_infinite(r, o, "t_start_s", "/options", -std::numeric_limits<double>::infinity());
  ao.t_end_s = finite_or_infinite(r, o, "t_end_s", "/options", std::numeric_limits<double>::infinity());
}

}  // namespace

RunMetrics metrics_from_json(const nlohmann::json& j, const std::string& source, RunInputs* inputs) {
  const MetricsReader r(source);
  if (!j.is_object()) r.fail("/", "expected a metrics object");
  RunMetrics m;
  const std::string status = r.text(j, "status", "");
  const auto parsed = run_status_from_name(status);
  if (!parsed) r.fail("/status", "expected completed, track_lost or fell (got \"" + status + "\")");
  m.status = *parsed;
  m.status_reason = r.text(j, "status_reason", "");
  m.distance_mm = r.number(j, "distance_mm", "");
  m.max_s_mm = r.number(j, "max_s_mm", "");
  m.track_length_mm = r.number(j, "track_length_mm", "");
  m.closed = r.boolean(j, "closed", "");
  if (m.closed) m.laps_completed = r.integer(j, "laps_completed", "");
  const std::string weighting = r.text(j, "weighting", "");
  if (weighting != "time" && weighting != "distance")
    r.fail("/weighting", "expected time or distance (got \"" + weighting + "\")");
  m.weighting = weighting == "time" ? Weighting::time : Weighting::distance;
  m.duration_s = r.optional_number(j, "duration_s", "");
  m.s_source = r.text(j, "s_source", "");
  const std::string from = r.text(j, "regions_from", "");
  const auto source_of = [&]() -> RegionSource {
    for (RegionSource k : {RegionSource::declared, RegionSource::rule, RegionSource::curvature})
      if (from == region_source_name(k)) return k;
    r.fail("/regions_from", "expected declared, rule or curvature (got \"" + from + "\")");
  };
  m.regions_from = source_of();
  if (j.contains("segment_rule")) {
    SegmentRule rule;
    for (const auto& [name, field] : kSegmentRuleFields)
      rule.*field = r.number(j["segment_rule"], name, "/segment_rule");
    m.segment_rule = rule;
  }
  read_counts(r, j, m);
  const nlohmann::json& pitch = r.at(j, "pitch", "");
  m.pitch_std_deg = r.optional_number(pitch, "std_deg", "/pitch");
  m.pitch_max_abs_deg = r.optional_number(pitch, "max_abs_deg", "/pitch");
  m.pitch_source = r.text_or_null(pitch, "source", "/pitch");
  read_heading(r, j, m);
  read_route(r, j, m);
  read_gates(r, r.at(j, "options", ""), m.gates);
  m.primary = r.channel(j, "", m.closed, m.weighting);
  const nlohmann::json& by_channel = r.at(j, "by_channel", "");
  for (auto it = by_channel.begin(); it != by_channel.end(); ++it) {
    if (it.key() != channel_name(m.primary.channel))
      m.other = r.channel(it.value(), "/by_channel/" + it.key(), m.closed, m.weighting);
  }
  if (inputs) {
    inputs->name = r.text(j, "name", "");
    const nlohmann::json& in = r.at(j, "inputs", "");
    inputs->telemetry = r.text(in, "telemetry", "/inputs");
    inputs->track = r.text(in, "track", "/inputs");
  }
  return m;
}

}  // namespace magnav
