// A line-following course by the tests' own arithmetic, written independently of
// core/track: straights, circular arcs and sharp vertices laid end to end, with the pose at
// any arc length, the same course moved rigidly or driven the other way, and its track
// file for the library. Logs generated from it know their true arc length and offset.
#pragma once

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace magnav::test {

struct CoursePose {
  double x, y, heading;  // mm, mm, rad
};

struct CoursePiece {
  enum Kind { straight, arc, vertex } kind = straight;
  double length = 0.0;  // mm (straight, arc)
  double turn = 0.0;    // rad, left positive (arc, vertex)
};

struct Course {
  CoursePose start{0.0, 0.0, 0.0};
  std::vector<CoursePiece> pieces;

  double length() const {
    double L = 0.0;
    for (const CoursePiece& p : pieces) L += p.kind == CoursePiece::vertex ? 0.0 : p.length;
    return L;
  }

  // The centreline at arc length s; at a vertex, the heading after it. Before 0 and past
  // the length the line runs on along its end tangents (where a robot rolls back behind
  // the start, or runs past the end).
  CoursePose at(double s) const {
    if (s < 0.0) return {start.x + s * std::cos(start.heading), start.y + s * std::sin(start.heading), start.heading};
    if (const double L = length(); s > L) {
      const CoursePose end = at(L);
      return {end.x + (s - L) * std::cos(end.heading), end.y + (s - L) * std::sin(end.heading), end.heading};
    }
    double x = start.x, y = start.y, h = start.heading, rest = s;
    for (const CoursePiece& p : pieces) {
      if (p.kind == CoursePiece::vertex) {
        h += p.turn;  // reached: rest >= 0
        continue;
      }
      const double d = std::max(0.0, std::min(rest, p.length));
      if (p.kind == CoursePiece::straight) {
        x += d * std::cos(h), y += d * std::sin(h);
      } else {
        // Left (sg = 1) or right: the centre on that side, the point swept about it.
        const double sg = p.turn >= 0.0 ? 1.0 : -1.0, r = p.length / std::abs(p.turn);
        const double cx = x - sg * r * std::sin(h), cy = y + sg * r * std::cos(h);
        h += sg * d / r;
        x = cx + sg * r * std::sin(h), y = cy - sg * r * std::cos(h);
      }
      rest -= p.length;
      if (rest < 0.0) break;
    }
    return {x, y, h};
  }

  // A point `e` mm to the left of the line at arc length s.
  void point_beside(double s, double e, double& x, double& y) const {
    const CoursePose c = at(s);
    x = c.x - e * std::sin(c.heading), y = c.y + e * std::cos(c.heading);
  }

  // The same line driven from its other end: pieces in reverse, each turning the other way.
  Course reversed() const {
    Course r;
    const CoursePose end = at(length());
    r.start = {end.x, end.y, end.heading + std::numbers::pi};
    for (auto it = pieces.rbegin(); it != pieces.rend(); ++it) r.pieces.push_back({it->kind, it->length, -it->turn});
    return r;
  }

  // The course rotated by `rad` about the origin, then shifted by (dx, dy).
  Course moved(double rad, double dx, double dy) const {
    Course m = *this;
    m.start = {std::cos(rad) * start.x - std::sin(rad) * start.y + dx,
               std::sin(rad) * start.x + std::cos(rad) * start.y + dy, start.heading + rad};
    return m;
  }

  // Its track file (no regions declared: the library segments it from its curvature).
  std::string json(const std::string& name) const {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  R"({"name": "%s", "start": {"x_mm": %.17g, "y_mm": %.17g, "heading_deg": %.17g}, "pieces": [)",
                  name.c_str(), start.x, start.y, start.heading * 180.0 / std::numbers::pi);
    std::string s = buf;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const CoursePiece& p = pieces[k];
      const char* dir = p.turn >= 0.0 ? "left" : "right";
      const double deg = std::abs(p.turn) * 180.0 / std::numbers::pi;
      if (p.kind == CoursePiece::straight)
        std::snprintf(buf, sizeof buf, R"({"kind": "straight", "length_mm": %.17g})", p.length);
      if (p.kind == CoursePiece::arc) {
        std::snprintf(buf, sizeof buf, R"({"kind": "arc", "direction": "%s", "angle_deg": %.17g, "length_mm": %.17g})",
                      dir, deg, p.length);
      }
      if (p.kind == CoursePiece::vertex)
        std::snprintf(buf, sizeof buf, R"({"kind": "vertex", "direction": "%s", "angle_deg": %.17g})", dir, deg);
      s += (k ? ", " : "") + std::string(buf);
    }
    return s + "]}";
  }

  // Where the vertices are (arc length).
  std::vector<double> vertices() const {
    std::vector<double> v;
    double s = 0.0;
    for (const CoursePiece& p : pieces) {
      if (p.kind == CoursePiece::vertex)
        v.push_back(s);
      else
        s += p.length;
    }
    return v;
  }
};

// A random course: straights of 200-600 mm between turns that are sharp vertices (30-120
// degrees) or arcs (radius 150-600 mm, 30-150 degrees), either way; `vertices` false: arcs only.
inline Course random_course(std::mt19937& rng, bool vertices = true) {
  std::uniform_real_distribution<double> straight(200, 600), radius(150, 600), deg(30, 120), arc_deg(30, 150),
      coin(0, 1);
  Course c;
  c.start = {0.0, 0.0, coin(rng) * 2 * std::numbers::pi};
  const int turns = 3 + static_cast<int>(coin(rng) * 4);
  c.pieces.push_back({CoursePiece::straight, straight(rng), 0.0});
  for (int k = 0; k < turns; ++k) {
    const double sign = coin(rng) < 0.5 ? 1.0 : -1.0;
    if (vertices && coin(rng) < 0.5) {
      c.pieces.push_back({CoursePiece::vertex, 0.0, sign * deg(rng) * std::numbers::pi / 180});
    } else {
      const double turn = arc_deg(rng) * std::numbers::pi / 180;
      c.pieces.push_back({CoursePiece::arc, radius(rng) * turn, sign * turn});
    }
    c.pieces.push_back({CoursePiece::straight, straight(rng), 0.0});
  }
  return c;
}

}  // namespace magnav::test
