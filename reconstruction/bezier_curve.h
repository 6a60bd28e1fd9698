// Bezier curves of any degree (cable-description-before-after eq. 6):
//   B(t) = sum_{i=0}^{n} C(n, i) (1 - t)^(n - i) t^i P_i,   t in [0, 1].
// Evaluated by de Casteljau's algorithm: only convex combinations of the control points, so it
// stays exact for a degree of hundreds, where the binomials and powers of the Bernstein form
// overflow, underflow and cancel. The Bernstein form is kept as the oracle of the tests.
// A cable is described by one Bezier curve whose control points are fitted by least squares to
// its ordered centre points (chord-length parameters, corrected by projection), the degree growing
// with the cable's length, with a small penalty on the control polygon's second differences
// (the control points of B'') that keeps a high degree from oscillating.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace twin {

class BezierCurve {
 public:
  BezierCurve() = default;
  // At least one control point (degree = points - 1). Throws std::invalid_argument for none.
  explicit BezierCurve(std::vector<Eigen::Vector3d> control_points);

  int degree() const { return int(control_.size()) - 1; }
  const std::vector<Eigen::Vector3d>& controlPoints() const { return control_; }

  Eigen::Vector3d evaluate(double t) const;           // de Casteljau
  Eigen::Vector3d evaluateBernstein(double t) const;  // eq. 6 term by term (the oracle)
  // The hodograph: degree n - 1 with control points n (P_{i+1} - P_i). A point's derivative is
  // the zero curve.
  BezierCurve derivative() const;
  // `count` points at equal steps of t (count >= 2).
  std::vector<Eigen::Vector3d> sample(std::size_t count) const;

 private:
  std::vector<Eigen::Vector3d> control_;
};

// The Bernstein basis values of degree n at t, by the recurrence B_{i,n} = (1 - t) B_{i,n-1} +
// t B_{i-1,n-1} (stable; used by the least-squares fit).
std::vector<double> bernsteinBasis(int degree, double t);

struct BezierFitParams {
  int degree = 0;              // 0: from the length and length_per_degree_m
  double length_per_degree_m = 0.004;
  int min_degree = 3;
  int max_degree = 150;
  double smoothing = 1e-6;     // weight of the second-difference penalty relative to the data
  int parameter_iterations = 3;
};

struct BezierFit {
  BezierCurve curve;
  std::vector<double> parameters;
  double rms_m = 0.0;
};

// Least-squares Bezier curve through ordered points (at least 2). Throws std::invalid_argument for
// fewer than 2 points.
BezierFit fitBezier(const std::vector<Eigen::Vector3d>& points, const BezierFitParams& params = {});

}  // namespace twin
