// Alignment: each telemetry sample gets a place on the track, an arc length s and a
// lateral error.
//
// With a pose (sx_mm/sy_mm of the leading sensor, else x_mm/y_mm) the first sample is
// projected onto the whole track (near its start on an open one) and the rest by a
// progress-aware projection: each within a window either way of the last sample on the
// line, sized from the time step (or the pose's own step), widened until the closest point
// lies inside it, so s follows the robot forward, backward or standing, and counts on over
// laps on a closed track. A sample scored as lateral error is one whose offset is square
// to the line there (ProjectionCheck counts any that are not). A sample whose projection
// falls before the start or past the end of an open track, lies too far from the line,
// farther along it than the robot could have moved, or heads against it, is not on the
// track: it is kept (for the loss rule) but never scored. Without a pose (a robot's serial log) s comes
// from s_odom_mm. A cell a log leaves empty is missing (NaN) for that channel only. A log
// without a clock (sampled by distance) is aligned the same way, its window sized by the
// pose's own steps, and weighted by the distance travelled along the line.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "analysis/aligned_run.hpp"
#include "core/telemetry.hpp"
#include "core/track.hpp"

namespace magnav {

// The log columns the alignment reads (analyze parses only these).
std::span<const TelemetryColumn> aligned_telemetry_columns();
// Of those, the ones the alignment falls back on, skipped where the header has what it
// prefers (as it chooses among them: the sensor's pose over the axle's unless a heading is
// taken at the axle, the true pitch over the estimate, a pose over odometry and over a
// logged true error). A reader that skips them must read again whole should a preferred
// column hold no value at all.
std::vector<TelemetryReadOptions::Preference> aligned_telemetry_preferences();
// Whether the log has column c with at least one value in it (the alignment ignores a
// column of missing values and falls back as if it were absent).
bool column_has_values(const TelemetryTable& log, TelemetryColumn c);

// The log aligned onto the track: every sample placed (on the track, or left out and
// counted) and projected. Throws InputError naming `source` when the log cannot be aligned,
// with what to do: no usable error channel, time not in seconds, a pose in another unit, a
// start far from the track's, too few samples on the track, or a track that plainly is not
// the one the log was recorded on.
AlignedRun align_telemetry(const TelemetryTable& log, const Track& track, const AlignOptions& options,
                           const std::string& source);
// A log where it lies (TelemetryView): nothing of it copied but what the run keeps.
AlignedRun align_telemetry(const TelemetryView& log, const Track& track, const AlignOptions& options,
                           const std::string& source);
// A log the caller is done with: its time and pitch columns become the run's without a
// copy (when no rows are trimmed off); the table is left without them.
AlignedRun align_telemetry(TelemetryTable&& log, const Track& track, const AlignOptions& options,
                           const std::string& source);

}  // namespace magnav
