// Accuracy of every stage against the virtual scanner's truth (DESIGN.md, "Measuring"). Pure
// functions, no file IO: `twin eval` reads the files and calls these. The figures are the ones the
// papers report:
//   - joint-angle and base-pose error of the articulated fit;
//   - point-wise Precision, Recall and F1 of the segmentation per class
//     (harness-reconstruction-from-tls, Sec. 7.1, Table 1);
//   - relative radius error, + meaning the model is thicker than the truth (Sec. 7.3, Table 3);
//   - mean and RMS of the shortest distance from each harness point to the reconstructed surface
//     (Sec. 7.3, Table 4);
//   - centerline distance to the truth, as a multiple of the local radius.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "twin/core/mesh.h"

namespace twin {

// ---------------------------------------------------------------------------------------------
// Summaries of a list of values.

struct SampleStats {
  std::size_t count = 0;
  double mean = 0.0;
  double rms = 0.0;  // sqrt(mean of squares)
  double min = 0.0;
  double max = 0.0;
  double median = 0.0;  // mean of the two middle values for an even count
};
// Empty input -> nullopt (a figure over nothing is absent, never zero).
std::optional<SampleStats> summarize(std::vector<double> values);

// ---------------------------------------------------------------------------------------------
// Articulated fit.

// Into (-180, 180]: 180 stays 180, -180 becomes 180, 190 becomes -170.
double wrapAngleDeg(double deg);

struct JointComparison {
  std::string joint;
  double truth_rad = 0.0;
  double found_rad = 0.0;  // ignored (may be NaN) for unobservable joints
};

struct JointErrorStats {
  // found - truth in degrees, wrapped into (-180, 180]; observable joints only, in input order.
  std::vector<std::pair<std::string, double>> per_joint_deg;
  // The joints of the input that were left out because they are unobservable, in input order.
  std::vector<std::string> unobservable;
  // Over |per_joint_deg|; absent when no joint was compared.
  std::optional<double> median_abs_deg;
  std::optional<double> max_abs_deg;
};

// A joint is observable unless its name is in `unobservable` (DESIGN.md: a bare round flange has no
// visible roll; the fit and the truth say so and the joint is left out, not scored).
JointErrorStats jointErrorStats(const std::vector<JointComparison>& joints,
                                const std::vector<std::string>& unobservable);

struct PoseError {
  double translation_m = 0.0;  // |t_found - t_truth|
  double rotation_rad = 0.0;   // angle of R_truth^T R_found, in [0, pi]
};
// Rotations must be orthonormal (the caller checks what it reads).
PoseError poseError(const Eigen::Isometry3d& truth, const Eigen::Isometry3d& found);

// ---------------------------------------------------------------------------------------------
// Segmentation: counts of (truth label, predicted label) pairs of the same scan point.

class LabelConfusion {
 public:
  void add(std::int32_t truth, std::int32_t predicted, std::int64_t count = 1);
  std::int64_t count(std::int32_t truth, std::int32_t predicted) const;
  std::int64_t truthTotal(std::int32_t label) const;      // points whose truth is `label`
  std::int64_t predictedTotal(std::int32_t label) const;  // points predicted as `label`
  std::int64_t total() const;

 private:
  std::map<std::pair<std::int32_t, std::int32_t>, std::int64_t> counts_;
};

// One-vs-rest scores of a class. The 0/0 cases:
//   - precision = tp / (tp + fp) is absent (nullopt) when nothing was predicted as the class;
//   - recall = tp / (tp + fn) is absent when the truth has no point of the class;
//   - f1 = 2 tp / (2 tp + fp + fn) is defined whenever the class occurs at all (it is 0 when only
//     one side has points, the harmonic mean of precision and recall otherwise).
// A class with neither truth nor predicted points is absent altogether (classScores -> nullopt).
struct ClassScores {
  std::int64_t tp = 0;
  std::int64_t fp = 0;
  std::int64_t fn = 0;
  std::optional<double> precision;
  std::optional<double> recall;
  double f1 = 0.0;
};
std::optional<ClassScores> classScores(const LabelConfusion& confusion, std::int32_t label);

// ---------------------------------------------------------------------------------------------
// Point to surface.

// Exact distance from p to triangle abc (twin/core/closest_point.h: Ericson, Real-Time Collision
// Detection, 5.1.5).
double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// A bounding-volume hierarchy of a mesh's triangles (axis-aligned boxes, median split along the
// longest axis, up to 4 triangles per leaf) for exact nearest-surface distances.
class TriangleBvh {
 public:
  // Throws std::invalid_argument for a mesh without triangles or with an index out of range.
  explicit TriangleBvh(const Mesh& mesh);

  // Exact unsigned distance from p to the nearest triangle.
  double distance(const Eigen::Vector3d& p) const;
  // The same, given any upper bound of the answer (e.g. the previous point's distance plus the
  // step to this one): subtrees farther than the bound are never opened.
  double distance(const Eigen::Vector3d& p, double upper_bound) const;

  std::size_t triangleCount() const { return triangles_.size(); }
  std::size_t nodeCount() const { return nodes_.size(); }

 private:
  struct Triangle {
    Eigen::Vector3d a, b, c;
    Eigen::Vector3d unit_normal;  // zero for a triangle without area
  };
  struct Node {
    Eigen::Vector3d lo, hi;
    std::int32_t first = 0;  // leaf: first triangle; inner: index of the left child
    std::int32_t count = 0;  // leaf: triangles (> 0); inner: 0 (right child = first + 1)
  };
  void build(std::vector<Eigen::Vector3d>& centroids, std::int32_t self, std::int32_t first,
             std::int32_t count);
  // Squared distance, or `best_sq` if nothing nearer than sqrt(best_sq) exists.
  double nearestSquared(const Eigen::Vector3d& p, double best_sq) const;

  std::vector<Triangle> triangles_;
  std::vector<Node> nodes_;
};

// Distance from every point to the mesh surface, through a TriangleBvh; consecutive points (scan
// order) warm-start each other. Throws std::invalid_argument for a mesh without triangles.
std::vector<double> pointToMeshDistances(const std::vector<Eigen::Vector3f>& points, const Mesh& mesh);
// The same by testing every triangle: the oracle of the tests and benchmarks.
std::vector<double> pointToMeshDistancesBruteForce(const std::vector<Eigen::Vector3f>& points,
                                                   const Mesh& mesh);

// ---------------------------------------------------------------------------------------------
// Centerlines.

double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// For each sample, the distance to the nearest point on the segments of the polylines (a polyline
// of one vertex is that point). Throws std::invalid_argument when the polylines have no vertex.
std::vector<double> pointToPolylineDistances(const std::vector<Eigen::Vector3d>& samples,
                                             const std::vector<std::vector<Eigen::Vector3d>>& polylines);

// One piece of a harness's centerline with the radius at each sample (harness.json, twin.json:
// radius[i] belongs to centerline[i]). A branched harness is a list of these, one per tree edge.
struct CenterlineBranch {
  std::vector<Eigen::Vector3d> centerline;
  std::vector<double> radius;  // m
};

// Mean distance from the truth's samples to the found centerline's segments (the cost of matching
// a truth harness to a found one).
double meanCenterlineDistance(const std::vector<CenterlineBranch>& truth,
                              const std::vector<CenterlineBranch>& found);

// Per truth sample: (r_found - r_truth) / r_truth with r_found the radius of the nearest sample of
// the found branch that follows the truth branch (the branch nearest to most of its samples; near a
// junction another branch can be nearer, with another radius, and a junction point is every
// branch's). + means the model is thicker (paper Table 3). Throws
// std::invalid_argument for a non-positive truth radius or empty found centerline.
std::vector<double> radiusErrorsRelative(const std::vector<CenterlineBranch>& truth,
                                         const std::vector<CenterlineBranch>& found);

// Per truth sample: distance to the found centerline's segments divided by the truth radius there.
std::vector<double> centerlineErrorsOverRadius(const std::vector<CenterlineBranch>& truth,
                                               const std::vector<CenterlineBranch>& found);

// Per truth sample (branch by branch, in the order of centerlineErrorsOverRadius): whether the scan
// saw its cross-section, i.e. some of the harness's scanned points are nearer to this sample than
// to any other of the harness's samples. A harness seen over part of its length (the rest hidden
// behind the robot or another harness) can be reconstructed there only; its errors over the seen
// samples tell the method's accuracy, the fraction seen tells how much of it the scan showed.
std::vector<bool> seenCenterlineSamples(const std::vector<CenterlineBranch>& truth,
                                        const std::vector<Eigen::Vector3f>& points);

// Truth <-> found harness pairs: every pair whose meanCenterlineDistance is at most
// `max_mean_distance_m` is a candidate; candidates are taken greedily from the smallest distance
// up (ties: lower truth index, then lower found index), each harness used at most once.
struct HarnessMatch {
  std::size_t truth = 0;
  std::optional<std::size_t> found;  // nullopt: no found harness close enough
  double mean_distance_m = 0.0;      // of the matched pair
};
// One entry per truth harness, in truth order.
std::vector<HarnessMatch> matchHarnesses(const std::vector<std::vector<CenterlineBranch>>& truth,
                                         const std::vector<std::vector<CenterlineBranch>>& found,
                                         double max_mean_distance_m);

}  // namespace twin
