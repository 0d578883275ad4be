#include "firmware/route.hpp"

namespace magnav::fw {

void RouteFollower::configure(const RouteParams& p) {
  p_ = p;
  next_ = 0;
  branch_ = Branch::centre;
  stop_ = false;
}

void RouteFollower::act(int32_t entry) {
  switch (static_cast<RouteAction>(static_cast<int32_t>(p_.action[entry]))) {
    case RouteAction::centre:
      branch_ = Branch::centre;
      break;
    case RouteAction::left:
      branch_ = Branch::left;
      break;
    case RouteAction::right:
      branch_ = Branch::right;
      break;
    case RouteAction::stop:
      stop_ = true;
      break;
  }
  next_ = entry + 1;
}

RouteStep RouteFollower::update(uint32_t tag_read, float odometry_mm) {
  RouteStep step;
  if (tag_read != 0) {
    // The route's next tag, or a later one when those before it were missed; a tag the
    // route has passed or does not list changes nothing.
    for (int32_t k = next_; k < p_.entries; ++k) {
      if (static_cast<uint32_t>(p_.tag_id[k]) != tag_read) continue;
      act(k);
      step.set_odometry = true;
      step.odometry_mm = p_.tag_s_mm[k];
      break;
    }
  } else if (next_ < p_.entries && odometry_mm > p_.tag_s_mm[next_] + p_.miss_margin_mm) {
    act(next_);  // missed: on dead reckoning
  }
  step.branch = branch_;
  step.stop = stop_;
  return step;
}

}  // namespace magnav::fw
