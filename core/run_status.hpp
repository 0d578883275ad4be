// How a run ended, and the rule that decides it. The rule lives here, below both the
// analysis (which applies it to a log) and the simulator (which applies it while a run is
// in progress, to know when to stop), so that the two cannot disagree.
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string_view>

namespace magnav {

enum class RunStatus { completed, track_lost, fell };

// "completed", "track_lost", "fell": the names metrics.json uses.
const char* run_status_name(RunStatus s);
std::optional<RunStatus> run_status_from_name(std::string_view name);

// When the line counts as lost and the robot as fallen.
struct EndRule {
  double lost_threshold_mm = 40.0;  // |true lateral error| beyond the sensor's reach
  double lost_time_s = 0.5;         // ... held at least this long ends the run
  double fall_deg = 45.0;           // |pitch| beyond this: the robot fell
};

// Is the line lost at one sample? The robot's own flag, or the true error beyond reach.
inline bool line_lost_at(const EndRule& rule, bool lost_flag, std::optional<double> e_true_mm) {
  return lost_flag || (e_true_mm && std::abs(*e_true_mm) > rule.lost_threshold_mm);
}

inline bool fallen_at(const EndRule& rule, double pitch_deg) { return std::abs(pitch_deg) > rule.fall_deg; }

// Follows line_lost_at sample by sample: the loss ends the run once it has lasted
// `lost_for` without a break. It lasts along whatever the samples are placed on: time
// (t_s, lost_for in seconds: EndRule::lost_time_s), or for a log without a clock the
// distance travelled (mm, lost_for in mm).
class LineLossDetector {
 public:
  explicit LineLossDetector(double lost_for) : lost_for_(lost_for) {}
  // Feeds sample number `sample` at `at` (s or mm); true when the line has been lost from
  // the onset up to this sample for at least lost_for.
  bool update(std::size_t sample, double at, bool lost_now) {
    if (!lost_now) {
      lost_ = false;
      return false;
    }
    if (!lost_) lost_ = true, onset_sample_ = sample, onset_at_ = at;
    return at - onset_at_ >= lost_for_;
  }
  // Where the current loss began (valid while the line is lost): its sample and when
  // (or how far along).
  std::size_t onset_sample() const { return onset_sample_; }
  double onset_at() const { return onset_at_; }

 private:
  double lost_for_;
  bool lost_ = false;
  std::size_t onset_sample_ = 0;
  double onset_at_ = 0.0;
};

}  // namespace magnav
