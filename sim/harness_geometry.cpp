#include "sim/harness_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "twin/core/closest_point.h"
#include "twin/core/counter_rng.h"
#include "twin/core/mesh_primitives.h"

namespace twin::sim {

double polylineLength(const std::vector<Eigen::Vector3d>& path) {
  double len = 0;
  for (std::size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

std::vector<Eigen::Vector3d> resampleByLength(const std::vector<Eigen::Vector3d>& path, double spacing_m) {
  if (path.size() < 2) return path;
  const double total = polylineLength(path);
  const int n = std::max(1, int(std::lround(total / spacing_m)));
  const double step = total / n;
  std::vector<Eigen::Vector3d> out;
  out.reserve(std::size_t(n) + 1);
  out.push_back(path.front());
  std::size_t seg = 1;
  double seg_start = 0;  // arc length at path[seg - 1]
  for (int k = 1; k < n; ++k) {
    const double s = k * step;
    while (seg + 1 < path.size() && seg_start + (path[seg] - path[seg - 1]).norm() < s) {
      seg_start += (path[seg] - path[seg - 1]).norm();
      ++seg;
    }
    const double len = (path[seg] - path[seg - 1]).norm();
    const double t = len > 0 ? std::clamp((s - seg_start) / len, 0.0, 1.0) : 0.0;
    out.push_back(path[seg - 1] + t * (path[seg] - path[seg - 1]));
  }
  out.push_back(path.back());
  return out;
}

std::vector<Eigen::Vector3d> smoothRoute(const std::vector<Eigen::Vector3d>& waypoints, double spacing_m) {
  if (waypoints.size() < 3) return resampleByLength(waypoints, spacing_m);
  // Phantom end points mirror the neighbours so the curve starts and ends on the waypoints.
  std::vector<Eigen::Vector3d> p;
  p.push_back(2 * waypoints[0] - waypoints[1]);
  p.insert(p.end(), waypoints.begin(), waypoints.end());
  p.push_back(2 * waypoints.back() - waypoints[waypoints.size() - 2]);
  std::vector<Eigen::Vector3d> dense;
  for (std::size_t i = 1; i + 2 < p.size(); ++i) {
    // Centripetal parameterisation: knot spacing sqrt(chord length).
    const double t0 = 0;
    const double t1 = t0 + std::sqrt((p[i] - p[i - 1]).norm());
    const double t2 = t1 + std::sqrt((p[i + 1] - p[i]).norm());
    const double t3 = t2 + std::sqrt((p[i + 2] - p[i + 1]).norm());
    const int steps = std::max(4, int(std::ceil((p[i + 1] - p[i]).norm() / (spacing_m * 0.25))));
    for (int k = 0; k < steps; ++k) {
      const double t = t1 + (t2 - t1) * k / steps;
      // Barry-Goldman pyramid evaluation.
      auto lerp = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ta, double tb, double tt) {
        return Eigen::Vector3d(tb - ta > 0 ? ((tb - tt) * a + (tt - ta) * b) / (tb - ta) : a);
      };
      const Eigen::Vector3d a1 = lerp(p[i - 1], p[i], t0, t1, t);
      const Eigen::Vector3d a2 = lerp(p[i], p[i + 1], t1, t2, t);
      const Eigen::Vector3d a3 = lerp(p[i + 1], p[i + 2], t2, t3, t);
      const Eigen::Vector3d b1 = lerp(a1, a2, t0, t2, t);
      const Eigen::Vector3d b2 = lerp(a2, a3, t1, t3, t);
      dense.push_back(lerp(b1, b2, t1, t2, t));
    }
  }
  dense.push_back(waypoints.back());
  return resampleByLength(dense, spacing_m);
}

std::vector<Eigen::Vector3d> layOnSurface(const std::vector<Eigen::Vector3d>& path, double radius_m,
                                          const Mesh& surface, double gap_m) {
  auto snap = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    const MeshClosestPoint c = closestPointOnMesh(p, surface);
    if (c.triangle < 0) return p;
    Eigen::Vector3d dir = p - c.point;
    // Inside the link (or on it): leave along the face normal instead.
    if (dir.norm() < 1e-9 || dir.dot(c.normal) < 0) dir = c.normal;
    return c.point + (radius_m + gap_m) * dir.normalized();
  };
  std::vector<Eigen::Vector3d> out(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) out[i] = snap(path[i]);
  for (int round = 0; round < 3; ++round) {
    std::vector<Eigen::Vector3d> smooth = out;
    for (std::size_t i = 1; i + 1 < out.size(); ++i) smooth[i] = 0.25 * out[i - 1] + 0.5 * out[i] + 0.25 * out[i + 1];
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = snap(smooth[i]);
  }
  return out;
}

double polygonMeanRadius(int n) {
  if (n < 3) throw std::invalid_argument("polygonMeanRadius: a polygon needs at least 3 sides");
  // Along a side at distance a = cos(pi/n) from the centre, half length h = sin(pi/n):
  // (1 / 2h) integral_{-h}^{h} sqrt(a^2 + x^2) dx, with a^2 + h^2 = 1.
  const double h = std::sin(M_PI / n), a2 = 1.0 - h * h;
  return 0.5 + a2 / (4.0 * h) * std::log((1.0 + h) / (1.0 - h));
}

Mesh irregularTube(const std::vector<Eigen::Vector3d>& path, const std::vector<double>& radii,
                   double irregularity_m, std::uint64_t seed, int segments) {
  // Drop consecutive duplicates so that ring i belongs to path[i] (sweepTube skips them too).
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> rad;
  const double corner = 1.0 / polygonMeanRadius(segments);
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!pts.empty() && (path[i] - pts.back()).norm() < 1e-9) continue;
    pts.push_back(path[i]);
    rad.push_back(radii[i] * corner);
  }
  TubeSweepParams params;
  params.segments = segments;
  Mesh m = sweepTube(pts, rad, params);
  if (irregularity_m <= 0) return m;
  // Smooth bulges along the length (value noise over ~5 rings) plus ripple per vertex.
  const std::size_t rings = pts.size();
  std::vector<double> bulge(rings);
  for (std::size_t i = 0; i < rings; ++i) bulge[i] = CounterRng(seed, i).normal();
  std::vector<double> smooth(rings, 0.0);
  for (std::size_t i = 0; i < rings; ++i) {
    double sum = 0, w = 0;
    for (int d = -2; d <= 2; ++d) {
      const long j = long(i) + d;
      if (j < 0 || j >= long(rings)) continue;
      sum += bulge[std::size_t(j)];
      w += 1;
    }
    smooth[i] = sum / w;
  }
  for (std::size_t i = 0; i < rings; ++i) {
    for (int k = 0; k < segments; ++k) {
      const std::size_t v = i * std::size_t(segments) + std::size_t(k);
      if (v >= m.vertices.size()) break;
      CounterRng rng(seed ^ 0xA5A5A5A5ull, v);
      const double delta = irregularity_m * std::clamp(0.6 * smooth[i] + 0.4 * (2 * rng.uniform() - 1), -1.0, 1.0);
      const Eigen::Vector3d radial = m.vertices[v] - pts[i];
      const double r = radial.norm();
      if (r > 0) m.vertices[v] = pts[i] + radial * std::max(0.3, (r + delta) / r);
    }
  }
  return m;
}

Mesh tubeObstacle(const std::vector<Eigen::Vector3d>& path, const std::vector<double>& radii, double piece_m) {
  Mesh out;
  if (path.size() < 2) return out;
  // Piece ends at equal arc length; the radius of a piece is the larger of its ends'.
  std::vector<double> s(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) s[i] = s[i - 1] + (path[i] - path[i - 1]).norm();
  const int pieces = std::max(1, int(std::ceil(s.back() / piece_m)));
  auto at = [&](double t, double& r) {
    const std::size_t j = std::size_t(std::upper_bound(s.begin(), s.end(), t) - s.begin());
    const std::size_t b = std::clamp<std::size_t>(j, 1, path.size() - 1), a = b - 1;
    const double w = s[b] > s[a] ? std::clamp((t - s[a]) / (s[b] - s[a]), 0.0, 1.0) : 0.0;
    r = (1 - w) * radii[a] + w * radii[b];
    return Eigen::Vector3d((1 - w) * path[a] + w * path[b]);
  };
  for (int k = 0; k < pieces; ++k) {
    double r0 = 0, r1 = 0;
    const Eigen::Vector3d p0 = at(s.back() * k / pieces, r0), p1 = at(s.back() * (k + 1) / pieces, r1);
    const Eigen::Vector3d axis = p1 - p0;
    const double length = axis.norm();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = 0.5 * (p0 + p1);
    if (length > 1e-9) T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length).toRotationMatrix();
    out.append(makeCapsule(std::max(r0, r1), std::max(length, 1e-6), 12, 3).transformed(T));
  }
  return out;
}

}  // namespace twin::sim
