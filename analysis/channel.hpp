// The two lateral errors a log may carry: the physical one (from a pose or e_true_mm) and
// the robot's own estimate (e_est_mm). Named "true" and "estimated" in files and options.
#pragma once

#include <optional>
#include <string_view>

namespace magnav {

enum class Channel { truth, estimated };

inline const char* channel_name(Channel c) { return c == Channel::truth ? "true" : "estimated"; }

inline std::optional<Channel> channel_from_name(std::string_view name) {
  if (name == "true") return Channel::truth;
  if (name == "estimated") return Channel::estimated;
  return std::nullopt;
}

inline Channel other_channel_of(Channel c) { return c == Channel::truth ? Channel::estimated : Channel::truth; }

}  // namespace magnav
