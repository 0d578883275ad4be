// Vertical field of the magnetic strip under a sensor. The strip is magnetised through its
// thickness, so it acts as two sheets of magnetic charge (+Br on top, -Br at the bottom);
// a uniform sheet gives Bz = (Br / 4 pi) * (sum of corner solid-angle terms).
//  - Infinitely long strip (2-D): with a = w/2, u the lateral distance and h the height above
//    the top face, Bz = (Br / 2 pi) [F(h) - F(h + t)], F(z) = atan((u+a)/z) - atan((u-a)/z).
//    (Some notes print Br / pi; a wide strip's field must tend to Br / 2 above a charge sheet,
//    which fixes the factor.)
//  - Near a sharp vertex the two legs are superposed as semi-infinite strips, the incoming
//    one running w/2 past the vertex so that the corner square is covered once: a strip
//    butt-cut at the corner, its outgoing piece laid joint_gap_mm after the incoming one.
//  - A strip bent round the vertex instead (corner_radius_mm > 0) follows an arc tangent to
//    both legs; its field is the long strip's at the distance from that arc (the 2-D
//    formula, good while the radius is a few widths).
#pragma once

#include "core/track.hpp"

namespace magnav::sim {

struct StripParams {
  double remanence_t = 0.22;  // bonded ferrite (flexible magnetic tape)
  double width_mm = 15.0;
  double thickness_mm = 2.0;
  // How the strip is laid at a vertex of the track: bent on this radius (0: cut and butted).
  double corner_radius_mm = 0.0;
  double joint_gap_mm = 0.0;  // butted: the gap between the two pieces
};

// Distance from p to the path that runs along the incoming leg into `vertex`, round an arc
// of radius_mm tangent to both legs, and out along the outgoing leg. t_in, t_out: the legs'
// unit directions.
double distance_to_rounded_corner_mm(Vec2 p, Vec2 vertex, Vec2 t_in, Vec2 t_out, double radius_mm);

// Infinitely long strip, lateral distance u, height h above the top face.
double strip_bz_gauss(const StripParams& p, double lateral_mm, double height_above_top_mm);

// A strip starting at along = 0 and running to +infinity; `along` is the point's
// coordinate along it, `lateral` across it.
double semi_infinite_strip_bz_gauss(const StripParams& p, double along_mm, double lateral_mm,
                                    double height_above_top_mm);

// The field at floor point p, h above the strip's top face, for the strip laid along the
// track's centreline and the strips of its branches (superposed).
// main_hint, if given: the main line's nearest piece at the last call from this sensor
// (see distance_to_centreline_mm), kept up to date.
double track_strip_bz_gauss(const StripParams& p, const Track& track, Vec2 point, double height_above_top_mm,
                            int* main_hint = nullptr);

}  // namespace magnav::sim
