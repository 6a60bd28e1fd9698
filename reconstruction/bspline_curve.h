// Cubic B-spline curves (cable-description-before-after eq. 5): S(t) = sum_k N_{k,3}(t) P_k on
// t in [0, 1], clamped (the curve starts at P_0 and ends at P_n), evaluated by de Boor's algorithm.
// A cable is described by the least-squares spline through its ordered centre points: the
// parameters by chord length and then corrected by projecting each point onto the curve (Hoschek
// 1988); a small penalty on the bending energy (the integral of |S''|^2, as a smoothing spline)
// keeps spans without data - where another cable hides this one - straight and the system regular.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace twin {

class BSplineCurve {
 public:
  BSplineCurve() = default;
  // Clamped knots: degree + 1 zeros, the interior knots, degree + 1 ones; control points =
  // knots - degree - 1. Throws std::invalid_argument otherwise or for non-decreasing knots.
  BSplineCurve(int degree, std::vector<double> knots, std::vector<Eigen::Vector3d> control_points);
  // Uniform interior knots for a curve of `spans` spans.
  static std::vector<double> clampedUniformKnots(int degree, int spans);

  int degree() const { return degree_; }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<Eigen::Vector3d>& controlPoints() const { return control_; }

  Eigen::Vector3d evaluate(double t) const;  // t clamped to [0, 1]
  // d^order S / dt^order (order 0..degree).
  Eigen::Vector3d derivative(double t, int order) const;
  // The basis values N_{k,degree}(t) of all control points (a partition of unity).
  std::vector<double> basis(double t) const;
  // `count` points at equal steps of t (count >= 2).
  std::vector<Eigen::Vector3d> sample(std::size_t count) const;

 private:
  std::size_t span(double t) const;
  int degree_ = 3;
  std::vector<double> knots_;
  std::vector<Eigen::Vector3d> control_;
};

struct BSplineFitParams {
  int spans = 0;              // 0: from the length and knot_spacing_m
  double knot_spacing_m = 0.012;
  double smoothing = 1e-4;    // weight of the bending-energy penalty relative to the data
  int parameter_iterations = 3;
};

// A knot spacing that balances the spline's approximation error against the noise it lets through
// (Hoschek and Lasser): a cubic over span h deviates from a curve of bend radius R by about
// h^4 / (384 R^3), and least squares over the n = h * density points of a span average their
// noise sigma down to about sigma * 2 / sqrt(n). Equal at h^4.5 = 768 R^3 sigma / sqrt(density).
// Clamped to [min_m, max_m].
double bsplineKnotSpacing(double noise_sigma_m, double bend_radius_m, double points_per_m, double min_m = 0.004,
                          double max_m = 0.05);

struct BSplineFit {
  BSplineCurve curve;
  std::vector<double> parameters;  // of the input points after correction
  double rms_m = 0.0;              // of the points to their curve points
};

// Least-squares cubic B-spline through ordered points (at least 2). Throws std::invalid_argument
// for fewer than 2 points.
BSplineFit fitCubicBSpline(const std::vector<Eigen::Vector3d>& points, const BSplineFitParams& params = {});

}  // namespace twin
