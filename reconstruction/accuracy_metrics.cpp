#include "reconstruction/accuracy_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <set>
#include <stdexcept>
#include <tuple>

#include "twin/core/closest_point.h"

namespace twin {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

// All samples of all branches, in order.
std::vector<Eigen::Vector3d> allSamples(const std::vector<CenterlineBranch>& branches) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& b : branches) out.insert(out.end(), b.centerline.begin(), b.centerline.end());
  return out;
}

std::vector<std::vector<Eigen::Vector3d>> polylinesOf(const std::vector<CenterlineBranch>& branches) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  out.reserve(branches.size());
  for (const auto& b : branches) out.push_back(b.centerline);
  return out;
}

void checkBranches(const std::vector<CenterlineBranch>& branches, const char* what) {
  bool any = false;
  for (const auto& b : branches) {
    if (b.radius.size() != b.centerline.size()) {
      throw std::invalid_argument(std::string(what) + ": a branch has " +
                                  std::to_string(b.centerline.size()) + " samples but " +
                                  std::to_string(b.radius.size()) + " radii");
    }
    any = any || !b.centerline.empty();
  }
  if (!any) throw std::invalid_argument(std::string(what) + ": the centerline has no sample");
}

double boxDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double d = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
    d += e * e;
  }
  return d;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::optional<SampleStats> summarize(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  SampleStats s;
  s.count = values.size();
  double sum = 0.0, sum_sq = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / double(s.count);
  s.rms = std::sqrt(sum_sq / double(s.count));
  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  const std::size_t h = s.count / 2;
  s.median = s.count % 2 ? values[h] : 0.5 * (values[h - 1] + values[h]);
  return s;
}

// ---------------------------------------------------------------------------------------------

double wrapAngleDeg(double deg) {
  double w = std::fmod(deg, 360.0);  // (-360, 360), sign of deg
  if (w > 180.0) w -= 360.0;
  if (w <= -180.0) w += 360.0;
  return w;
}

JointErrorStats jointErrorStats(const std::vector<JointComparison>& joints,
                                const std::vector<std::string>& unobservable) {
  const std::set<std::string> hidden(unobservable.begin(), unobservable.end());
  JointErrorStats out;
  std::vector<double> magnitudes;
  for (const JointComparison& j : joints) {
    if (hidden.count(j.joint)) {
      out.unobservable.push_back(j.joint);
      continue;
    }
    const double e = wrapAngleDeg((j.found_rad - j.truth_rad) * 180.0 / std::numbers::pi);
    out.per_joint_deg.emplace_back(j.joint, e);
    magnitudes.push_back(std::abs(e));
  }
  if (auto s = summarize(std::move(magnitudes))) {
    out.median_abs_deg = s->median;
    out.max_abs_deg = s->max;
  }
  return out;
}

PoseError poseError(const Eigen::Isometry3d& truth, const Eigen::Isometry3d& found) {
  PoseError e;
  e.translation_m = (found.translation() - truth.translation()).norm();
  // The angle of the relative rotation from its quaternion, 2 atan2(|v|, |w|): accurate near 0 and
  // near pi, where acos((trace - 1) / 2) loses half the digits.
  const Eigen::Quaterniond q(Eigen::Matrix3d(truth.linear().transpose() * found.linear()));
  e.rotation_rad = 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
  return e;
}

// ---------------------------------------------------------------------------------------------

void LabelConfusion::add(std::int32_t truth, std::int32_t predicted, std::int64_t count) {
  counts_[{truth, predicted}] += count;
}

std::int64_t LabelConfusion::count(std::int32_t truth, std::int32_t predicted) const {
  const auto it = counts_.find({truth, predicted});
  return it == counts_.end() ? 0 : it->second;
}

std::int64_t LabelConfusion::truthTotal(std::int32_t label) const {
  std::int64_t n = 0;
  for (const auto& [key, c] : counts_) n += key.first == label ? c : 0;
  return n;
}

std::int64_t LabelConfusion::predictedTotal(std::int32_t label) const {
  std::int64_t n = 0;
  for (const auto& [key, c] : counts_) n += key.second == label ? c : 0;
  return n;
}

std::int64_t LabelConfusion::total() const {
  std::int64_t n = 0;
  for (const auto& entry : counts_) n += entry.second;
  return n;
}

std::optional<ClassScores> classScores(const LabelConfusion& confusion, std::int32_t label) {
  ClassScores s;
  s.tp = confusion.count(label, label);
  s.fp = confusion.predictedTotal(label) - s.tp;
  s.fn = confusion.truthTotal(label) - s.tp;
  if (s.tp + s.fp + s.fn == 0) return std::nullopt;
  if (s.tp + s.fp > 0) s.precision = double(s.tp) / double(s.tp + s.fp);
  if (s.tp + s.fn > 0) s.recall = double(s.tp) / double(s.tp + s.fn);
  s.f1 = 2.0 * double(s.tp) / double(2 * s.tp + s.fp + s.fn);
  return s;
}

// ---------------------------------------------------------------------------------------------

double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len_sq = ab.squaredNorm();
  const double t = len_sq > 0.0 ? std::clamp((p - a).dot(ab) / len_sq, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (closestPointOnTriangle(p, a, b, c) - p).norm();
}

// ---------------------------------------------------------------------------------------------

TriangleBvh::TriangleBvh(const Mesh& mesh) {
  if (mesh.triangles.empty()) throw std::invalid_argument("TriangleBvh: the mesh has no triangle");
  const auto n_vertices = std::int64_t(mesh.vertices.size());
  triangles_.reserve(mesh.triangles.size());
  std::vector<Eigen::Vector3d> centroids;
  centroids.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= n_vertices) {
        throw std::invalid_argument("TriangleBvh: vertex index " + std::to_string(t[k]) + " out of range");
      }
    }
    Triangle tri{mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], Eigen::Vector3d::Zero()};
    const Eigen::Vector3d n = (tri.b - tri.a).cross(tri.c - tri.a);
    if (n.squaredNorm() > 0.0) tri.unit_normal = n.normalized();  // degenerate: 0, never prunes
    triangles_.push_back(tri);
    centroids.push_back((triangles_.back().a + triangles_.back().b + triangles_.back().c) / 3.0);
  }
  if (triangles_.size() > std::size_t(std::numeric_limits<std::int32_t>::max() / 2)) {
    throw std::invalid_argument("TriangleBvh: too many triangles");
  }
  nodes_.reserve(2 * triangles_.size() / 4 + 2);
  nodes_.emplace_back();
  build(centroids, 0, 0, std::int32_t(triangles_.size()));
}

// Builds node `self` over triangles [first, first + count). Triangles and centroids are reordered
// in place so that each leaf's triangles are contiguous; the children of an inner node are
// allocated side by side (right = left + 1).
void TriangleBvh::build(std::vector<Eigen::Vector3d>& centroids, std::int32_t self, std::int32_t first,
                        std::int32_t count) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = Eigen::Vector3d::Constant(-kInf);
  Eigen::Vector3d clo = lo, chi = hi;
  for (std::int32_t i = first; i < first + count; ++i) {
    const Triangle& t = triangles_[i];
    lo = lo.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
    hi = hi.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
    clo = clo.cwiseMin(centroids[i]);
    chi = chi.cwiseMax(centroids[i]);
  }
  nodes_[self].lo = lo;
  nodes_[self].hi = hi;
  constexpr std::int32_t kLeafSize = 4;
  if (count <= kLeafSize) {
    nodes_[self].first = first;
    nodes_[self].count = count;
    return;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  // Median split on centroids: balanced (depth log2(n / 4)) whatever the triangle sizes.
  std::vector<std::int32_t> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), first);
  const std::int32_t half = count / 2;
  std::nth_element(order.begin(), order.begin() + half, order.end(), [&](std::int32_t x, std::int32_t y) {
    return std::tie(centroids[x][axis], x) < std::tie(centroids[y][axis], y);
  });
  std::vector<Triangle> tris(static_cast<std::size_t>(count));
  std::vector<Eigen::Vector3d> cents(static_cast<std::size_t>(count));
  for (std::int32_t k = 0; k < count; ++k) {
    tris[k] = triangles_[order[k]];
    cents[k] = centroids[order[k]];
  }
  std::copy(tris.begin(), tris.end(), triangles_.begin() + first);
  std::copy(cents.begin(), cents.end(), centroids.begin() + first);

  const std::int32_t left = std::int32_t(nodes_.size());
  nodes_[self].first = left;
  nodes_[self].count = 0;
  nodes_.emplace_back();
  nodes_.emplace_back();
  build(centroids, left, first, half);
  build(centroids, left + 1, first + half, count - half);
}

double TriangleBvh::nearestSquared(const Eigen::Vector3d& p, double best_sq) const {
  // Depth-first, nearer child first; each entry keeps its box distance so that a subtree is dropped
  // without touching its node once the bound has shrunk below it. Depth is log2(n / 4) + 1 (median
  // splits), far below the stack size.
  struct Entry {
    std::int32_t node;
    double box_sq;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, boxDistanceSquared(p, nodes_[0].lo, nodes_[0].hi)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.box_sq >= best_sq) continue;
    const Node& node = nodes_[e.node];
    if (node.count > 0) {
      for (std::int32_t i = node.first; i < node.first + node.count; ++i) {
        const Triangle& t = triangles_[i];
        // The distance to the triangle's plane is a lower bound of the distance to the triangle.
        const double plane = t.unit_normal.dot(p - t.a);
        if (plane * plane >= best_sq) continue;
        const double d = (closestPointOnTriangle(p, t.a, t.b, t.c) - p).squaredNorm();
        if (d < best_sq) best_sq = d;
      }
      continue;
    }
    const std::int32_t l = node.first, r = node.first + 1;
    const double dl = boxDistanceSquared(p, nodes_[l].lo, nodes_[l].hi);
    const double dr = boxDistanceSquared(p, nodes_[r].lo, nodes_[r].hi);
    if (dl <= dr) {
      if (dr < best_sq) stack[top++] = {r, dr};
      if (dl < best_sq) stack[top++] = {l, dl};
    } else {
      if (dl < best_sq) stack[top++] = {l, dl};
      if (dr < best_sq) stack[top++] = {r, dr};
    }
  }
  return best_sq;
}

double TriangleBvh::distance(const Eigen::Vector3d& p) const { return std::sqrt(nearestSquared(p, kInf)); }

double TriangleBvh::distance(const Eigen::Vector3d& p, double upper_bound) const {
  if (!(upper_bound < kInf)) return distance(p);
  // Slightly above the bound so that a triangle exactly at it (or one rounding away) is found.
  const double bound = upper_bound * (1.0 + 1e-9) + 1e-12;
  const double bound_sq = bound * bound;
  const double d = nearestSquared(p, bound_sq);
  return d < bound_sq ? std::sqrt(d) : distance(p);
}

std::vector<double> pointToMeshDistances(const std::vector<Eigen::Vector3f>& points, const Mesh& mesh) {
  const TriangleBvh bvh(mesh);
  std::vector<double> out(points.size());
  // Scan points come in grid order, neighbours close together: the previous answer plus the step is
  // an upper bound (triangle inequality) that prunes most of the tree from the start.
  Eigen::Vector3d prev_p = Eigen::Vector3d::Zero();
  double prev_d = kInf;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = points[i].cast<double>();
    const double d = prev_d < kInf ? bvh.distance(p, prev_d + (p - prev_p).norm()) : bvh.distance(p);
    out[i] = d;
    prev_p = p;
    prev_d = d;
  }
  return out;
}

std::vector<double> pointToMeshDistancesBruteForce(const std::vector<Eigen::Vector3f>& points,
                                                   const Mesh& mesh) {
  if (mesh.triangles.empty()) throw std::invalid_argument("pointToMeshDistancesBruteForce: the mesh has no triangle");
  std::vector<double> out(points.size(), kInf);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = points[i].cast<double>();
    for (const Eigen::Vector3i& t : mesh.triangles) {
      out[i] = std::min(out[i], pointTriangleDistance(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                      mesh.vertices[t[2]]));
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

std::vector<double> pointToPolylineDistances(const std::vector<Eigen::Vector3d>& samples,
                                             const std::vector<std::vector<Eigen::Vector3d>>& polylines) {
  bool any = false;
  for (const auto& line : polylines) any = any || !line.empty();
  if (!any) throw std::invalid_argument("pointToPolylineDistances: the polylines have no vertex");
  std::vector<double> out(samples.size(), kInf);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    for (const auto& line : polylines) {
      if (line.size() == 1) out[i] = std::min(out[i], (samples[i] - line[0]).norm());
      for (std::size_t k = 1; k < line.size(); ++k) {
        out[i] = std::min(out[i], pointSegmentDistance(samples[i], line[k - 1], line[k]));
      }
    }
  }
  return out;
}

double meanCenterlineDistance(const std::vector<CenterlineBranch>& truth,
                              const std::vector<CenterlineBranch>& found) {
  checkBranches(truth, "truth");
  checkBranches(found, "found");
  return mean(pointToPolylineDistances(allSamples(truth), polylinesOf(found)));
}

std::vector<double> radiusErrorsRelative(const std::vector<CenterlineBranch>& truth,
                                         const std::vector<CenterlineBranch>& found) {
  checkBranches(truth, "truth");
  checkBranches(found, "found");
  std::vector<double> out;
  for (const auto& tb : truth) {
    // The found branch that follows this truth branch: the one holding the nearest found sample of
    // most of its samples (lowest index on a tie). Near a junction the nearest sample may lie on a
    // neighbouring branch (a thicker trunk passes within millimetres of a thin branch's first
    // samples); its radius is not this branch's.
    std::vector<std::size_t> votes(found.size(), 0);
    for (const Eigen::Vector3d& p : tb.centerline) {
      double best = kInf;
      std::size_t owner = 0;
      for (std::size_t f = 0; f < found.size(); ++f) {
        for (const Eigen::Vector3d& q : found[f].centerline) {
          const double d = (q - p).squaredNorm();
          if (d < best) best = d, owner = f;
        }
      }
      ++votes[owner];
    }
    const CenterlineBranch& fb = found[std::size_t(std::max_element(votes.begin(), votes.end()) - votes.begin())];
    for (std::size_t i = 0; i < tb.centerline.size(); ++i) {
      const double r_truth = tb.radius[i];
      if (!(r_truth > 0.0)) throw std::invalid_argument("radiusErrorsRelative: a truth radius is not positive");
      double best = kInf, r_found = 0.0;
      for (std::size_t k = 0; k < fb.centerline.size(); ++k) {
        const double d = (fb.centerline[k] - tb.centerline[i]).squaredNorm();
        if (d < best) best = d, r_found = fb.radius[k];
      }
      out.push_back((r_found - r_truth) / r_truth);
    }
  }
  return out;
}

std::vector<bool> seenCenterlineSamples(const std::vector<CenterlineBranch>& truth,
                                        const std::vector<Eigen::Vector3f>& points) {
  checkBranches(truth, "truth");
  std::vector<Eigen::Vector3d> samples;
  for (const CenterlineBranch& b : truth) samples.insert(samples.end(), b.centerline.begin(), b.centerline.end());
  std::vector<bool> seen(samples.size(), false);
  for (const Eigen::Vector3f& pf : points) {
    const Eigen::Vector3d p = pf.cast<double>();
    std::size_t best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double d2 = (samples[i] - p).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    if (!samples.empty()) seen[best] = true;
  }
  return seen;
}

std::vector<double> centerlineErrorsOverRadius(const std::vector<CenterlineBranch>& truth,
                                               const std::vector<CenterlineBranch>& found) {
  checkBranches(truth, "truth");
  checkBranches(found, "found");
  const auto polylines = polylinesOf(found);
  std::vector<double> out;
  for (const auto& tb : truth) {
    const std::vector<double> d = pointToPolylineDistances(tb.centerline, polylines);
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!(tb.radius[i] > 0.0)) {
        throw std::invalid_argument("centerlineErrorsOverRadius: a truth radius is not positive");
      }
      out.push_back(d[i] / tb.radius[i]);
    }
  }
  return out;
}

std::vector<HarnessMatch> matchHarnesses(const std::vector<std::vector<CenterlineBranch>>& truth,
                                         const std::vector<std::vector<CenterlineBranch>>& found,
                                         double max_mean_distance_m) {
  struct Candidate {
    double cost;
    std::size_t t, f;
  };
  std::vector<Candidate> candidates;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    for (std::size_t f = 0; f < found.size(); ++f) {
      const double cost = meanCenterlineDistance(truth[t], found[f]);
      if (cost <= max_mean_distance_m) candidates.push_back({cost, t, f});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return std::tie(x.cost, x.t, x.f) < std::tie(y.cost, y.t, y.f);
  });
  std::vector<HarnessMatch> out(truth.size());
  for (std::size_t t = 0; t < truth.size(); ++t) out[t].truth = t;
  std::vector<bool> found_used(found.size(), false);
  for (const Candidate& c : candidates) {
    if (out[c.t].found || found_used[c.f]) continue;
    out[c.t].found = c.f;
    out[c.t].mean_distance_m = c.cost;
    found_used[c.f] = true;
  }
  return out;
}

}  // namespace twin
