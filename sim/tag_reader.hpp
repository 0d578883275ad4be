// An RFID tag reader under the chassis (a 125 kHz or 13.56 MHz module reading floor tags):
// a tag is read when the reader passes within its read range, at most once per pass (the
// module reports a card once until it leaves the field), and a pass can miss it with a
// probability (a tag read on the move, detuned by the floor or the motors).
#pragma once

#include <cstdint>
#include <vector>

#include "core/track.hpp"
#include "sim/rng.hpp"

namespace magnav::sim {

struct TagReaderParams {
  double range_mm = 30.0;         // read range over the floor
  double miss_probability = 0.0;  // per pass
  double forward_mm = 0.0;        // the reader's place ahead of the axle
};

class TagReader {
 public:
  void init(const TagReaderParams& p, const Track& track, Rng rng);
  // The reader over floor point p (mm): the id of a tag read now, 0 for none.
  uint32_t poll(Vec2 p);
  // Passes so far, and of them the missed ones.
  int passes() const { return passes_; }
  int missed() const { return missed_; }

 private:
  TagReaderParams p_;
  std::vector<TrackTag> tags_;
  std::vector<uint8_t> in_field_;  // per tag: the reader is within range of it (this pass)
  Rng rng_;
  int passes_ = 0, missed_ = 0;
};

}  // namespace magnav::sim
