// Following a planned route through junctions by RFID tags: the route table says what to do
// after each tag (take the left or right branch, follow the line as it comes, stop), in the
// order the route meets them. A tag read sets the odometry to the tag's place on the route
// (absolute localisation); a tag the reader missed is noticed when the odometry has gone
// past its place by a margin, and its action is taken on dead reckoning. Fixed memory.
#pragma once

#include <cstdint>

#include "firmware/hall_estimator.hpp"
#include "firmware/params.hpp"

namespace magnav::fw {

struct RouteStep {
  Branch branch = Branch::centre;  // the strip to follow from now on
  bool stop = false;               // the route is done: come to a standstill
  bool set_odometry = false;       // a tag was read: the odometry is now odometry_mm
  float odometry_mm = 0.0f;
};

class RouteFollower {
 public:
  void configure(const RouteParams& p);
  // tag_read: the id the reader reported this tick (0: none); odometry_mm: distance
  // driven, as the odometry has it (set by the last tag read).
  RouteStep update(uint32_t tag_read, float odometry_mm);
  bool active() const { return p_.entries > 0; }
  int32_t next_entry() const { return next_; }

 private:
  void act(int32_t entry);
  RouteParams p_;
  int32_t next_ = 0;
  Branch branch_ = Branch::centre;
  bool stop_ = false;
};

}  // namespace magnav::fw
