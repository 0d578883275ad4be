#include "analysis/metric_paths.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace magnav {

namespace {

// A field of ErrorStats as stats_json writes it under a channel's overall or a kind.
using StatReading = std::function<std::optional<double>(const ErrorStats& s, Weighting w)>;

std::optional<StatReading> stat_at(std::string_view name) {
  using O = std::optional<double> ErrorStats::*;
  static const std::pair<std::string_view, O> kOptional[] = {{"max_abs_mm", &ErrorStats::max_abs_mm},
                                                             {"rmse_mm", &ErrorStats::rmse_mm},
                                                             {"mean_abs_mm", &ErrorStats::mean_abs_mm},
                                                             {"mean_signed_mm", &ErrorStats::mean_signed_mm},
                                                             {"median_abs_mm", &ErrorStats::median_abs_mm},
                                                             {"std_mm", &ErrorStats::std_mm},
                                                             {"sample_mean_abs_mm", &ErrorStats::sample_mean_abs_mm},
                                                             {"peak_at_mm", &ErrorStats::peak_at_mm},
                                                             {"rebound_mm", &ErrorStats::rebound_mm},
                                                             {"settle_mm", &ErrorStats::settle_mm}};
  for (const auto& [n, field] : kOptional) {
    if (n == name) return StatReading([f = field](const ErrorStats& s, Weighting) { return s.*f; });
  }
  if (name == "samples")
    return StatReading([](const ErrorStats& s, Weighting) { return static_cast<double>(s.samples); });
  // The span: time_s when time-weighted (null otherwise), travel_mm when distance-weighted.
  if (name == "time_s") {
    return StatReading([](const ErrorStats& s, Weighting w) {
      return w == Weighting::time ? std::optional<double>(s.span) : std::nullopt;
    });
  }
  if (name == "travel_mm") {
    return StatReading([](const ErrorStats& s, Weighting w) {
      return w == Weighting::distance ? std::optional<double>(s.span) : std::nullopt;
    });
  }
  return std::nullopt;
}

// A figure of one channel, by its path inside the channel's part of metrics.json.
using ChannelReading = std::function<std::optional<double>(const ChannelMetrics& c, Weighting w)>;

std::optional<ChannelReading> channel_figure_at(const std::vector<std::string_view>& parts) {
  if (parts.size() == 2 && parts[0] == "overall") {
    // The integral: iae_mm_s when time-weighted, abs_area_mm2 when distance-weighted.
    if (parts[1] == "iae_mm_s" || parts[1] == "abs_area_mm2") {
      const Weighting needs = parts[1] == "iae_mm_s" ? Weighting::time : Weighting::distance;
      return ChannelReading([needs](const ChannelMetrics& c, Weighting w) -> std::optional<double> {
        if (w != needs || c.overall.samples == 0) return std::nullopt;
        return c.overall.abs_integral;
      });
    }
    if (const auto stat = stat_at(parts[1])) {
      return ChannelReading([stat = *stat](const ChannelMetrics& c, Weighting w) { return stat(c.overall, w); });
    }
    return std::nullopt;
  }
  if (parts.size() == 3 && parts[0] == "by_kind") {
    const std::optional<RegionKind> kind = region_kind_from_name(std::string(parts[1]));
    if (!kind) return std::nullopt;
    if (parts[2] == "steady_state_mm") {
      if (*kind != RegionKind::curve) return std::nullopt;
      return ChannelReading(
          [](const ChannelMetrics& c, Weighting) { return c.kind(RegionKind::curve).steady_state_mm; });
    }
    if (const auto stat = stat_at(parts[2])) {
      return ChannelReading([k = *kind, stat = *stat](const ChannelMetrics& c, Weighting w) -> std::optional<double> {
        if (!kind_reported(c, k)) return std::nullopt;  // a kind the file has not for this run
        return stat(c.kind(k).stats, w);
      });
    }
  }
  return std::nullopt;
}

std::vector<std::string_view> split_dots(std::string_view path) {
  std::vector<std::string_view> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (dot == std::string_view::npos) return parts;
    start = dot + 1;
  }
}

}  // namespace

std::optional<RunFigure> run_figure_at(std::string_view path) {
  using O = std::optional<double> RunMetrics::*;
  if (path == "distance_mm")
    return RunFigure([](const RunMetrics& m) -> std::optional<double> { return m.distance_mm; });
  if (path == "max_s_mm") return RunFigure([](const RunMetrics& m) -> std::optional<double> { return m.max_s_mm; });
  for (const auto& [name, field] : {std::pair<std::string_view, O>{"duration_s", &RunMetrics::duration_s},
                                    {"pitch.std_deg", &RunMetrics::pitch_std_deg},
                                    {"pitch.max_abs_deg", &RunMetrics::pitch_max_abs_deg}}) {
    if (path == name) return RunFigure([f = field](const RunMetrics& m) { return m.*f; });
  }
  if (path == "heading_error.rms_deg" || path == "heading_error.max_abs_deg" || path == "heading_error.samples") {
    const int field = path == "heading_error.samples"   ? 0
                      : path == "heading_error.rms_deg" ? 1
                                                        : 2;  // not a view of `path`
    return RunFigure([field](const RunMetrics& m) -> std::optional<double> {
      if (!m.heading) return std::nullopt;
      if (field == 0) return static_cast<double>(m.heading->samples);
      return field == 1 ? m.heading->rms_deg : m.heading->max_abs_deg;
    });
  }
  const std::vector<std::string_view> parts = split_dots(path);
  if (parts.size() >= 2 && parts[0] == "by_channel") {
    const std::optional<Channel> channel = channel_from_name(parts[1]);
    const auto figure = channel_figure_at({parts.begin() + 2, parts.end()});
    if (!channel || !figure) return std::nullopt;
    return RunFigure([ch = *channel, figure = *figure](const RunMetrics& m) -> std::optional<double> {
      if (m.primary.channel == ch) return figure(m.primary, m.weighting);
      if (m.other && m.other->channel == ch) return figure(*m.other, m.weighting);
      return std::nullopt;
    });
  }
  if (const auto figure = channel_figure_at(parts)) {
    return RunFigure([figure = *figure](const RunMetrics& m) { return figure(m.primary, m.weighting); });
  }
  return std::nullopt;
}

}  // namespace magnav
