#include <algorithm>
#include <cmath>

#include "core/format.hpp"
#include "paper/paper_figures.hpp"
#include "paper/wording.hpp"
#include "render/plot.hpp"

namespace magnav::paper {

using namespace render;

namespace {

// The light zone nearest to an arc length (its centre projected onto the track).
const LightZone* zone_near(const Track& t, double s_mm) {
  const LightZone* best = nullptr;
  double best_d = 1e300;
  for (const LightZone& z : t.light_zones) {
    const double d = std::abs(project_to_track(t, z.centre).s_mm - s_mm);
    if (d < best_d) best_d = d, best = &z;
  }
  return best;
}

// "12,000 lux at the second vertex": the first light zone and the vertex it lights.
std::string light_zone_phrase(const Track& t) {
  if (t.light_zones.empty()) return "";
  const LightZone& z = t.light_zones.front();
  std::string phrase = with_thousands(z.lux) + " lux";
  int k = 0;
  for (const TrackPiece& piece : t.pieces) {
    if (piece.kind != PieceKind::vertex) continue;
    ++k;
    if (norm(piece.start.position - z.centre) <= z.radius_mm) return phrase + " at the " + ordinal_word(k) + " vertex";
  }
  return phrase;
}

}  // namespace

void draw_run_figure(Canvas& c, const PaperRun& r, const Filmstrip& frames, bool ir, double ylim) {
  const Track& track = r.scenario.track;
  const RunMetrics& metrics = r.scored.metrics;
  const PlotStyle st = PlotStyle::for_width(c.width());
  const double W = c.width(), H = c.height(), m = st.font_px * 0.6;
  // Top: the physical sequence.
  const double n = static_cast<double>(frames.size());
  const double fw = (W - m * (n + 1)) / n, fh = fw * 0.75;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double x = m + static_cast<double>(i) * (fw + m);
    c.image({x, st.font_px * 1.8, fw, fh}, frames[i].first);
    c.rect_outline({x, st.font_px * 1.8, fw, fh}, palette::grey, st.axis_px * 0.6);
    // Captions are "t = ..., s = ...": one part a line, so neighbours never collide.
    const std::string& cap = frames[i].second;
    const auto comma = cap.find(", ");
    c.text({x + fw / 2, st.font_px * 1.8 + fh + st.small_px * 1.15}, cap.substr(0, comma), st.small_px, palette::black,
           Align::center);
    if (comma != std::string::npos) {
      c.text({x + fw / 2, st.font_px * 1.8 + fh + st.small_px * 2.35}, cap.substr(comma + 2), st.small_px,
             palette::black, Align::center);
    }
  }
  const std::string lit = light_zone_phrase(track);
  c.text({m, st.font_px * 1.25},
         ir ? "(a) Physical sequence: IR robot" + (lit.empty() ? "" : ", " + lit)
            : "(a) Physical sequence: magnetic robot through the light zone and the curve",
         st.font_px, palette::black, Align::left, false, true);
  const double top = st.font_px * 1.8 + fh + st.small_px * 3.8 + st.font_px * 1.4;
  const double left = st.font_px * 4.2;
  Plot p(c, {left, top, W - left - st.font_px * 1.5, H - top - st.font_px * 3.2}, st);
  const double xmax = ir ? std::max(1000.0, metrics.max_s_mm + 150) : track.length_mm;
  p.set_limits(0, xmax, -ylim, ylim);
  for (const TrackRegion& reg : track.regions) {
    if (reg.kind == RegionKind::light_zone && reg.s_start_mm < xmax) {
      const LightZone* z = zone_near(track, 0.5 * (reg.s_start_mm + reg.s_end_mm));
      p.shade_x(reg.s_start_mm, std::min(xmax, reg.s_end_mm), {255, 214, 60}, 0.35,
                z ? "light zone (" + with_thousands(z->lux) + " lux)" : std::string("light zone"));
    }
    if (reg.kind == RegionKind::curve && reg.s_start_mm < xmax)
      p.shade_x(reg.s_start_mm, std::min(xmax, reg.s_end_mm), palette::blue, 0.10, "continuous curve");
  }
  for (const TrackPiece& piece : track.pieces) {
    if (piece.kind == PieceKind::vertex && piece.s_start_mm < xmax) {
      p.vline(piece.s_start_mm, palette::grey,
              format("%.0f° at %.0f", std::abs(rad_to_deg(piece.turn_rad)), piece.s_start_mm));
    }
  }
  std::vector<double> s, e_true, e_est;
  const auto* est = r.run.telemetry.column(TelemetryColumn::e_est_mm);
  // Up to the run's end only: after a loss the robot wanders, s runs back, and joined
  // samples there would draw lines along stretches it never drove (the analysis scores none).
  const std::size_t used = std::min({r.aligned.s_mm.size(), est ? est->size() : 0, metrics.scored_end});
  const Column<double>& truth = r.aligned.e_true() ? *r.aligned.e_true() : r.aligned.e_mm;
  for (std::size_t i = 0; i < used; ++i) {
    s.push_back(r.aligned.s_mm[i]);
    e_true.push_back(truth[i]);
    e_est.push_back((*est)[i]);
  }
  if (ir) {
    p.step(s, e_est, palette::orange,
           format("IR state x %.0f mm (belief)", r.scenario.spec.robot.firmware.ir.error_step_mm));
    p.line(s, e_true, palette::black, "true error", 0.6);
  } else {
    p.line(s, e_true, palette::blue, "true lateral error");
    p.line(s, e_est, palette::orange, "estimated (weighted average)", 0.5);
  }
  // Landmarks from the data: the largest overshoot in the track's first corner window, and the loss.
  const auto first_turn = std::find_if(track.regions.begin(), track.regions.end(),
                                       [](const TrackRegion& g) { return g.kind == RegionKind::turn90; });
  double best = 0, best_s = 0, best_e = 0;
  for (std::size_t i = 0; first_turn != track.regions.end() && i < s.size(); ++i) {
    if (s[i] < first_turn->s_start_mm || s[i] > first_turn->s_end_mm) continue;
    if (std::abs(e_true[i]) > best) best = std::abs(e_true[i]), best_s = s[i], best_e = e_true[i];
  }
  if (best > 0)
    p.marker(best_s, std::clamp(best_e, -ylim, ylim), palette::red,
             format("overshoot %.1f mm", best) + format(" at %.0f mm", best_s));
  if (metrics.status != RunStatus::completed) {
    p.vline(metrics.distance_mm, palette::red, format("track lost at %.0f mm", metrics.distance_mm), false, 1.0);
  }
  p.axes("distance travelled along the track (mm)", "lateral error (mm)",
         ir ? "(b) Telemetry: discrete IR error state vs distance"
            : format("(b) Telemetry: error over the whole %.0f mm, same scale as Fig. 9", track.length_mm));
  // Short labels: the IR legend must end before the first turn's overshoot at ~440 mm.
  p.legend(ir ? Corner::bottom_left : Corner::top_right);
}

}  // namespace magnav::paper
