#include "core/nelder_mead.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace magnav {

namespace {

using Point = std::vector<double>;

struct Vertex {
  Point u;  // in the unit cube
  double f;
};

Point clamp_unit(Point u) {
  for (double& v : u) v = std::clamp(v, 0.0, 1.0);
  return u;
}

// a + t (b - a), projected into the cube.
Point along(const Point& a, const Point& b, double t) {
  Point p(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) p[i] = a[i] + t * (b[i] - a[i]);
  return clamp_unit(p);
}

// Evaluates on the box's scale, counts distinct points, and refuses once the budget is spent.
class Evaluator {
 public:
  Evaluator(const Objective& f, const Point& lo, const Point& hi, int budget, NelderMeadResult& out)
      : f_(f), lo_(lo), hi_(hi), budget_(budget), out_(out) {}

  bool operator()(const Point& u, double& fu) {
    if (const auto it = cache_.find(u); it != cache_.end()) {
      fu = it->second;
      return true;
    }
    if (out_.evaluations >= budget_) return false;
    Point x(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) x[i] = lo_[i] + u[i] * (hi_[i] - lo_[i]);
    fu = f_(x);
    if (!std::isfinite(fu)) fu = std::numeric_limits<double>::infinity();
    ++out_.evaluations;
    out_.history.push_back({x, fu});
    cache_.emplace(u, fu);
    if (out_.x.empty() || fu < out_.f) out_.x = x, out_.f = fu;
    return true;
  }

 private:
  const Objective& f_;
  const Point &lo_, &hi_;
  int budget_;
  NelderMeadResult& out_;
  std::map<Point, double> cache_;
};

double largest_edge(const std::vector<Vertex>& s) {
  double d = 0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    for (std::size_t i = 0; i < s[0].u.size(); ++i) d = std::max(d, std::abs(s[k].u[i] - s[0].u[i]));
  }
  return d;
}

}  // namespace

NelderMeadResult minimize_nelder_mead(const Objective& f, Point x0, const Point& lo, const Point& hi,
                                      const NelderMeadOptions& o) {
  NelderMeadResult out;
  out.stop_reason = "max_evaluations";
  const std::size_t n = x0.size();
  Evaluator eval(f, lo, hi, o.max_evaluations, out);

  // The first simplex: x0 and one step along each axis, stepping inward at an upper bound.
  std::vector<Vertex> s(n + 1);
  Point u0(n);
  for (std::size_t i = 0; i < n; ++i) u0[i] = std::clamp((x0[i] - lo[i]) / (hi[i] - lo[i]), 0.0, 1.0);
  s[0].u = u0;
  for (std::size_t k = 0; k < n; ++k) {
    s[k + 1].u = u0;
    s[k + 1].u[k] += (u0[k] + o.initial_step <= 1.0) ? o.initial_step : -o.initial_step;
  }
  for (Vertex& v : s) {
    if (!eval(v.u, v.f)) return out;
  }

  const auto by_f = [](const Vertex& a, const Vertex& b) { return a.f < b.f; };
  for (;;) {
    std::stable_sort(s.begin(), s.end(), by_f);
    if (std::abs(s[n].f - s[0].f) < o.f_tolerance) {
      out.stop_reason = "f_tolerance";
      return out;
    }
    if (largest_edge(s) < o.x_tolerance) {
      out.stop_reason = "x_tolerance";
      return out;
    }
    Point c(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t i = 0; i < n; ++i) c[i] += s[k].u[i] / static_cast<double>(n);
    }
    Vertex& worst = s[n];
    Vertex r{along(c, worst.u, -1.0), 0};
    if (!eval(r.u, r.f)) return out;
    if (r.f < s[0].f) {
      Vertex e{along(c, worst.u, -2.0), 0};
      if (!eval(e.u, e.f)) return out;
      worst = e.f < r.f ? e : r;
      continue;
    }
    if (r.f < s[n - 1].f) {
      worst = r;
      continue;
    }
    // Contract toward the better of the reflected and the worst point.
    const bool outside = r.f < worst.f;
    Vertex k{along(c, outside ? r.u : worst.u, 0.5), 0};
    if (!eval(k.u, k.f)) return out;
    if (k.f < (outside ? r.f : worst.f)) {
      worst = k;
      continue;
    }
    for (std::size_t j = 1; j <= n; ++j) {
      s[j].u = along(s[0].u, s[j].u, 0.5);
      if (!eval(s[j].u, s[j].f)) return out;
    }
  }
}

}  // namespace magnav
