#include "sim/tag_reader.hpp"

namespace magnav::sim {

namespace {
// A tag's field is left a little beyond where it was entered, so that a reader hovering
// on the edge does not read it again and again.
constexpr double kLeaveMarginMm = 5.0;
}  // namespace

void TagReader::init(const TagReaderParams& p, const Track& track, Rng rng) {
  p_ = p;
  tags_ = track.tags;  // the main line's and the branches' (track_json.hpp: world positions)
  in_field_.assign(tags_.size(), 0);
  rng_ = rng;
  passes_ = missed_ = 0;
}

uint32_t TagReader::poll(Vec2 p) {
  uint32_t read = 0;
  for (std::size_t k = 0; k < tags_.size(); ++k) {
    const double d = norm(p - tags_[k].position);
    if (in_field_[k]) {
      if (d > p_.range_mm + kLeaveMarginMm) in_field_[k] = 0;
      continue;
    }
    if (d > p_.range_mm) continue;
    in_field_[k] = 1;
    ++passes_;
    if (rng_.uniform() < p_.miss_probability) {
      ++missed_;
      continue;
    }
    if (read == 0) read = static_cast<uint32_t>(tags_[k].id);
  }
  return read;
}

}  // namespace magnav::sim
