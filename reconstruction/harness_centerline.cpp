#include "reconstruction/harness_centerline.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

#include "reconstruction/neighbour_search.h"

namespace twin {

namespace {

std::vector<Eigen::Vector3f> toFloat(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(p.cast<float>());
  return out;
}

double chordLength(const std::vector<Eigen::Vector3d>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

}  // namespace

double medianPointSpacing(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 2) return 0.0;
  const NeighbourSearch search(toFloat(points));
  std::vector<double> nearest;
  nearest.reserve(points.size());
  std::vector<Neighbour> found;
  for (const auto& p : search.points()) {
    search.knn(p, 2, found);
    if (found.size() == 2) nearest.push_back(std::sqrt(double(found[1].squared_distance)));
  }
  if (nearest.empty()) return 0.0;
  const auto mid = nearest.begin() + std::ptrdiff_t(nearest.size() / 2);
  std::nth_element(nearest.begin(), mid, nearest.end());
  return *mid;
}

ComponentFilterResult keepLargestComponents(const std::vector<Eigen::Vector3d>& points, double radius_m,
                                            double min_share) {
  ComponentFilterResult result;
  result.radius_m = radius_m;
  if (points.empty()) return result;
  const NeighbourSearch search(toFloat(points));
  std::vector<int> component(points.size(), -1);
  std::vector<std::size_t> sizes;
  std::vector<Neighbour> found;
  std::deque<std::size_t> queue;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (component[seed] >= 0) continue;
    const int id = int(sizes.size());
    std::size_t count = 0;
    component[seed] = id;
    queue.push_back(seed);
    while (!queue.empty()) {
      const std::size_t i = queue.front();
      queue.pop_front();
      ++count;
      search.radius(search.points()[i], float(radius_m), found);
      for (const Neighbour& n : found) {
        if (component[n.index] < 0) {
          component[n.index] = id;
          queue.push_back(n.index);
        }
      }
    }
    sizes.push_back(count);
  }
  result.components = sizes.size();
  const std::size_t largest = std::size_t(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  result.largest = sizes[largest];
  const double min_count = min_share * double(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t c = std::size_t(component[i]);
    if (c == largest || double(sizes[c]) >= min_count) result.kept.push_back(i);
  }
  return result;
}

namespace {

// Grows from `start` along `direction` (Algorithm 1 lines 22-28), skipping used centres.
void growOneWay(const std::vector<Eigen::Vector3d>& centres, std::size_t start, Eigen::Vector3d direction,
                const PolylineGrowthParams& params, std::vector<char>& used, std::vector<std::size_t>& out,
                std::size_t max_steps = std::numeric_limits<std::size_t>::max()) {
  const double cos_max = std::cos(params.angle_deg * M_PI / 180.0);
  std::size_t current = start;
  for (std::size_t steps = 0; steps < max_steps; ++steps) {
    std::size_t best = centres.size();
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < centres.size(); ++j) {
      if (used[j]) continue;
      const Eigen::Vector3d step = centres[j] - centres[current];
      const double distance = step.norm();
      if (distance >= params.distance_m || distance <= 0.0) continue;
      if (direction.dot(step) < cos_max * distance * direction.norm()) continue;  // phi >= theta_th
      if (distance < best_distance) {
        best_distance = distance;
        best = j;
      }
    }
    if (best == centres.size()) return;
    used[best] = 1;
    out.push_back(best);
    direction = centres[best] - centres[current];
    current = best;
  }
}

// Carries the polyline across occlusion gaps: at each end, one step of up to bridge_distance_m
// within theta_th of the end's direction, then ordinary growth (D_th) from there; repeated while
// a gap is crossed. The front end is handled as the back end of the reversed line.
void bridgeGaps(const std::vector<Eigen::Vector3d>& centres, const std::vector<Eigen::Vector3d>& tangents,
                const PolylineGrowthParams& params, std::vector<char>& used, std::vector<std::size_t>& line) {
  PolylineGrowthParams bridge = params;
  bridge.distance_m = params.bridge_distance_m;
  for (int side = 0; side < 2; ++side) {
    for (;;) {
      const std::size_t end = line.back();
      Eigen::Vector3d direction = line.size() >= 2 ? Eigen::Vector3d(centres[end] - centres[line[line.size() - 2]])
                                                   : Eigen::Vector3d(tangents[end] * (side == 0 ? 1.0 : -1.0));
      if (!(direction.norm() > 0.0)) break;
      std::vector<std::size_t> step;
      growOneWay(centres, end, direction, bridge, used, step, /*max_steps=*/1);
      if (step.empty()) break;
      line.push_back(step.front());
      growOneWay(centres, step.front(), centres[step.front()] - centres[end], params, used, line);
    }
    std::reverse(line.begin(), line.end());
  }
}

}  // namespace

std::vector<std::size_t> growLongestPolyline(const std::vector<Eigen::Vector3d>& centres,
                                             const std::vector<Eigen::Vector3d>& tangents,
                                             const PolylineGrowthParams& params) {
  std::vector<std::size_t> best;
  double best_length = -1.0;
  std::vector<char> used(centres.size());
  for (std::size_t start = 0; start < centres.size(); ++start) {
    std::fill(used.begin(), used.end(), 0);
    used[start] = 1;
    std::vector<std::size_t> forward, backward;
    Eigen::Vector3d t = tangents[start].norm() > 0.0 ? tangents[start] : Eigen::Vector3d::UnitX();
    growOneWay(centres, start, t, params, used, forward);
    growOneWay(centres, start, -t, params, used, backward);
    if (forward.empty() && backward.empty()) {
      // A leaf about as long as the harness is thick has an ambiguous e1 (it may lie across the
      // harness): start towards the nearest centre within D_th instead.
      double nearest = params.distance_m;
      for (std::size_t j = 0; j < centres.size(); ++j) {
        const double d = (centres[j] - centres[start]).norm();
        if (j != start && d > 0.0 && d < nearest) {
          nearest = d;
          t = (centres[j] - centres[start]) / d;
        }
      }
      growOneWay(centres, start, t, params, used, forward);
      growOneWay(centres, start, -t, params, used, backward);
    }
    std::vector<std::size_t> line(backward.rbegin(), backward.rend());
    line.push_back(start);
    line.insert(line.end(), forward.begin(), forward.end());
    double length = 0.0;
    for (std::size_t i = 1; i < line.size(); ++i) length += (centres[line[i]] - centres[line[i - 1]]).norm();
    if (line.size() > best.size() || (line.size() == best.size() && length > best_length + 1e-12)) {
      best = std::move(line);
      best_length = length;
    }
  }
  if (best.empty() || !(params.bridge_distance_m > params.distance_m)) return best;
  std::fill(used.begin(), used.end(), 0);
  for (std::size_t i : best) used[i] = 1;
  bridgeGaps(centres, tangents, params, used, best);
  return best;
}

BSplineCurve smoothPolyline(const std::vector<Eigen::Vector3d>& points, double knot_spacing_m, double smoothing) {
  BSplineFitParams fit;
  const double length = chordLength(points);
  fit.spans = std::max(1, int(std::lround(length / std::max(knot_spacing_m, 1e-6))));
  // A cubic least-squares fit needs more points than control points; keep it regular.
  fit.spans = std::min(fit.spans, std::max(1, int(points.size()) - 3));
  fit.smoothing = smoothing;
  return fitCubicBSpline(points, fit).curve;
}

CenterlineEstimate estimateCenterline(const std::vector<Eigen::Vector3d>& points,
                                      const std::vector<CenterlineEnd>& ends, const CenterlineParams& params) {
  CenterlineEstimate out;
  // Step 1.
  double radius = params.neighbour_radius_m;
  if (!(radius > 0.0)) radius = 3.0 * medianPointSpacing(points);
  if (!(radius > 0.0)) radius = 0.01;
  out.neighbour_radius_m = radius;
  ComponentFilterResult filtered = keepLargestComponents(points, radius, params.min_component_share);
  out.component = std::move(filtered.kept);
  out.components = filtered.components;
  // Step 2.
  out.tree = buildObbTree(points, out.component, params.obb);
  std::vector<Eigen::Vector3d> centres, tangents;
  std::vector<double> widths;
  for (const OrientedBox& box : out.tree.leaves) {
    // A box of one or two points carries no direction and sits on the surface: not a node.
    if (box.point_indices.size() < 3) continue;
    centres.push_back(box.centre);
    tangents.push_back(box.axis(0));
    widths.push_back(box.half_extents.y());
  }
  if (!widths.empty()) {
    const auto mid = widths.begin() + std::ptrdiff_t(widths.size() / 2);
    std::nth_element(widths.begin(), mid, widths.end());
    out.rough_radius_m = *mid;
  }
  // Step 3.
  const std::vector<std::size_t> order = growLongestPolyline(centres, tangents, params.growth);
  std::vector<Eigen::Vector3d> line;
  for (std::size_t i : order) line.push_back(centres[i]);
  // Orient from the first end; drop nodes behind a clamp (inside or beyond it).
  if (!ends.empty() && line.size() >= 2 &&
      (line.back() - ends[0].point).squaredNorm() < (line.front() - ends[0].point).squaredNorm()) {
    std::reverse(line.begin(), line.end());
  }
  for (const CenterlineEnd& end : ends) {
    const double n = end.direction.norm();
    if (!(n > 0.0)) continue;
    const Eigen::Vector3d d = end.direction / n;
    line.erase(std::remove_if(line.begin(), line.end(),
                              [&](const Eigen::Vector3d& c) { return (c - end.point).dot(d) <= 0.0; }),
               line.end());
  }
  out.polyline_centres = line.size();
  // A free end (no clamp) is extended to the last points beyond its node: a leaf centre sits up to
  // half a box (L_max / 2) inside the harness's end.
  auto extend = [&](bool front) {
    if (line.size() < 2) return;
    const Eigen::Vector3d end = front ? line.front() : line.back();
    const Eigen::Vector3d inner = front ? line[std::min<std::size_t>(2, line.size() - 1)]
                                        : line[line.size() - 1 - std::min<std::size_t>(2, line.size() - 1)];
    const Eigen::Vector3d dir = (end - inner).normalized();
    const double lateral = 3.0 * std::max(out.rough_radius_m, 0.005);
    double reach = 0.0;
    for (std::size_t k : out.component) {
      const Eigen::Vector3d d = points[k] - end;
      const double s = d.dot(dir);
      if (s > reach && (d - s * dir).norm() < lateral) reach = s;
    }
    reach = std::min(reach, params.obb.max_length_m);
    if (reach > 1e-4) {
      if (front) {
        line.insert(line.begin(), end + reach * dir);
      } else {
        line.push_back(end + reach * dir);
      }
    }
  };
  if (ends.empty()) extend(true);
  if (ends.size() < 2) extend(false);
  if (!ends.empty()) line.insert(line.begin(), ends[0].point);
  if (ends.size() >= 2) line.push_back(ends[1].point);
  // Remove coincident consecutive nodes (a clamp end on top of a centre).
  line.erase(std::unique(line.begin(), line.end(),
                         [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() < 1e-6; }),
             line.end());
  out.polyline = line;
  if (out.polyline_centres == 0 || line.size() < 2) {
    out.failure = "no polyline of OBB centres could be grown (too few points or boxes)";
    return out;
  }
  const double spacing = params.knot_spacing_m > 0.0 ? params.knot_spacing_m : params.obb.max_length_m;
  if (line.size() < 4) {
    // Too few nodes for a least-squares cubic: the polyline's straight chord.
    out.curve = BSplineCurve(3, BSplineCurve::clampedUniformKnots(3, 1),
                             {line.front(), (2.0 * line.front() + line.back()) / 3.0,
                              (line.front() + 2.0 * line.back()) / 3.0, line.back()});
  } else {
    out.curve = smoothPolyline(line, spacing, params.smoothing);
  }
  out.ok = true;
  return out;
}

CurveSamples sampleByArcLength(const BSplineCurve& curve, double step_m) {
  CurveSamples out;
  // A dense table of the arc length against the parameter, inverted by linear interpolation.
  const int dense = 4096;
  std::vector<double> t(dense + 1), s(dense + 1, 0.0);
  Eigen::Vector3d previous = curve.evaluate(0.0);
  for (int i = 0; i <= dense; ++i) {
    t[i] = double(i) / dense;
    const Eigen::Vector3d p = curve.evaluate(t[i]);
    if (i > 0) s[i] = s[i - 1] + (p - previous).norm();
    previous = p;
  }
  out.length_m = s.back();
  const std::size_t count = std::size_t(std::max(1.0, std::ceil(out.length_m / step_m - 1e-9))) + 1;
  std::size_t k = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double target = std::min(out.length_m, double(i) * step_m);
    while (k + 1 < s.size() - 1 && s[k + 1] < target) ++k;
    const double span = s[k + 1] - s[k];
    const double f = span > 0.0 ? std::clamp((target - s[k]) / span, 0.0, 1.0) : 0.0;
    const double param = t[k] + f * (t[k + 1] - t[k]);
    out.parameters.push_back(param);
    out.points.push_back(curve.evaluate(param));
    Eigen::Vector3d d = curve.derivative(param, 1);
    if (!(d.norm() > 1e-12)) d = curve.evaluate(std::min(1.0, param + 1e-4)) - curve.evaluate(std::max(0.0, param - 1e-4));
    out.tangents.push_back(d.normalized());
    out.arc_length_m.push_back(target);
  }
  return out;
}

}  // namespace twin
