// Any figure of a run's metrics.json by its dotted path, read from RunMetrics itself: what
// validation cells and other consumers declare as a path ("by_kind.turn90.max_abs_mm",
// "by_channel.estimated.overall.rmse_mm", "pitch.std_deg") resolved once to a typed
// reading, so that no run has to be written as JSON to be read back. A test holds every
// reading equal to the document metrics_to_json writes, path for path.
#pragma once

#include <functional>
#include <optional>
#include <string_view>

#include "analysis/metrics.hpp"

namespace magnav {

// None where metrics.json has null or no such key for this run.
using RunFigure = std::function<std::optional<double>(const RunMetrics& m)>;

// The reading at `path`, or none when metrics.json has no numeric figure there. Covered:
// distance_mm, max_s_mm, duration_s, pitch.std_deg, pitch.max_abs_deg,
// heading_error.rms_deg, .max_abs_deg and .samples; a channel's overall.STAT (and
// overall.iae_mm_s, overall.abs_area_mm2) and by_kind.KIND.STAT (and
// by_kind.curve.steady_state_mm), the primary channel's at the top level and either one's
// under by_channel.CHANNEL. STAT: max_abs_mm, rmse_mm, mean_abs_mm, mean_signed_mm,
// median_abs_mm, std_mm, sample_mean_abs_mm, samples, peak_at_mm, rebound_mm, settle_mm,
// time_s, travel_mm. (Segments and laps are lists: not addressed by a path here.)
std::optional<RunFigure> run_figure_at(std::string_view path);

}  // namespace magnav
