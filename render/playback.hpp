// A run as the renderer replays it, in plain data: poses, the leading sensor's path and
// progress along the track, from a simulation or from a robot's log alike.
#pragma once

#include <string>
#include <vector>

#include "core/track.hpp"
#include "render/scene.hpp"

namespace magnav::render {

struct RunPlayback {
  std::string name;            // shown in a video's heads-up display
  Track track;                 // what the run follows (on a track with junctions, its route)
  Track floor;                 // what the floor shows, every strip; empty: the track
  bool magnetic_strip = true;  // the line on the floor: the strip, or black tape
  RobotLook look;
  std::vector<double> t_s;       // per sample
  std::vector<RobotPose> poses;  // per sample
  std::vector<Vec2> sensor_mm;   // the leading sensor per sample (the path drawn behind it)
  std::vector<double> s_mm;      // arc length along the track per sample (0 past its end)
  std::vector<double> error_mm;  // lateral error per sample for the display (empty: none)
  // The firmware's own view per sample (empty: not logged): line_state (Hall: 1 the strip
  // seen, 0 not; IR: +1 / 0 / -1, the line left of, under, right of the sensors) and its
  // line_lost flag.
  std::vector<double> line_state, line_lost;
};

}  // namespace magnav::render
