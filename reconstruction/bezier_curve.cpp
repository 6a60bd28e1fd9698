#include "reconstruction/bezier_curve.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace twin {

BezierCurve::BezierCurve(std::vector<Eigen::Vector3d> control_points) : control_(std::move(control_points)) {
  if (control_.empty()) throw std::invalid_argument("BezierCurve: no control point");
}

Eigen::Vector3d BezierCurve::evaluate(double t) const {
  std::vector<Eigen::Vector3d> b = control_;
  const double s = 1.0 - t;
  for (std::size_t r = 1; r < b.size(); ++r) {
    for (std::size_t i = 0; i + r < b.size(); ++i) b[i] = s * b[i] + t * b[i + 1];
  }
  return b.front();
}

Eigen::Vector3d BezierCurve::evaluateBernstein(double t) const {
  const int n = degree();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i <= n; ++i) {
    // C(n, i) by lgamma: finite for any n, as the formula is - the loss of digits is the point.
    const double binom = std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0));
    sum += binom * std::pow(1.0 - t, n - i) * std::pow(t, i) * control_[std::size_t(i)];
  }
  return sum;
}

BezierCurve BezierCurve::derivative() const {
  if (control_.size() == 1) return BezierCurve({Eigen::Vector3d::Zero()});
  std::vector<Eigen::Vector3d> q(control_.size() - 1);
  const double n = double(degree());
  for (std::size_t i = 0; i + 1 < control_.size(); ++i) q[i] = n * (control_[i + 1] - control_[i]);
  return BezierCurve(std::move(q));
}

std::vector<Eigen::Vector3d> BezierCurve::sample(std::size_t count) const {
  count = std::max<std::size_t>(count, 2);
  std::vector<Eigen::Vector3d> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = evaluate(double(i) / double(count - 1));
  return out;
}

std::vector<double> bernsteinBasis(int degree, double t) {
  std::vector<double> b(std::size_t(degree) + 1, 0.0);
  b[0] = 1.0;
  const double s = 1.0 - t;
  for (int n = 1; n <= degree; ++n) {
    for (int i = n; i >= 1; --i) b[std::size_t(i)] = s * b[std::size_t(i)] + t * b[std::size_t(i - 1)];
    b[0] *= s;
  }
  return b;
}

BezierFit fitBezier(const std::vector<Eigen::Vector3d>& points, const BezierFitParams& params) {
  if (points.size() < 2) throw std::invalid_argument("fitBezier: fewer than 2 points");
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  int degree = params.degree > 0 ? params.degree
                                 : int(std::lround(length / std::max(params.length_per_degree_m, 1e-9)));
  degree = std::clamp(degree, std::max(1, params.min_degree), std::max(1, params.max_degree));
  degree = std::min(degree, std::max(1, int(points.size()) - 1));  // no more unknowns than points
  const std::size_t nc = std::size_t(degree) + 1, m = points.size();

  BezierFit fit;
  fit.parameters.assign(m, 0.0);
  {
    double s = 0.0;
    for (std::size_t i = 1; i < m; ++i) {
      s += (points[i] - points[i - 1]).norm();
      fit.parameters[i] = s;
    }
    for (double& u : fit.parameters) u = s > 0 ? u / s : 0.0;
  }
  Eigen::MatrixXd X(Eigen::Index(m), 3);
  for (std::size_t i = 0; i < m; ++i) X.row(Eigen::Index(i)) = points[i].transpose();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(Eigen::Index(nc > 2 ? nc - 2 : 0), Eigen::Index(nc));
  for (Eigen::Index i = 0; i < D.rows(); ++i) D.row(i).segment(i, 3) << 1.0, -2.0, 1.0;

  for (int iter = 0; iter <= params.parameter_iterations; ++iter) {
    // Stacked [B; sqrt(w) D] solved by QR: the Bernstein collocation matrix of a high degree is
    // too ill-conditioned for the normal equations.
    Eigen::MatrixXd A(Eigen::Index(m) + D.rows(), Eigen::Index(nc));
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(A.rows(), 3);
    for (std::size_t i = 0; i < m; ++i) {
      const std::vector<double> b = bernsteinBasis(degree, fit.parameters[i]);
      for (std::size_t k = 0; k < nc; ++k) A(Eigen::Index(i), Eigen::Index(k)) = b[k];
    }
    rhs.topRows(Eigen::Index(m)) = X;
    // The penalty is relative to the data: the mean squared column norm of B.
    const double scale = A.topRows(Eigen::Index(m)).squaredNorm() / double(nc);
    A.bottomRows(D.rows()) = std::sqrt(params.smoothing * scale) * D;
    const Eigen::MatrixXd P = A.colPivHouseholderQr().solve(rhs);
    std::vector<Eigen::Vector3d> control(nc);
    for (std::size_t k = 0; k < nc; ++k) control[k] = P.row(Eigen::Index(k)).transpose();
    fit.curve = BezierCurve(control);
    if (iter == params.parameter_iterations) break;
    const BezierCurve d1 = fit.curve.derivative(), d2 = d1.derivative();
    for (std::size_t i = 0; i < m; ++i) {
      double t = fit.parameters[i];
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d d = fit.curve.evaluate(t) - points[i];
        const Eigen::Vector3d v1 = d1.evaluate(t), v2 = d2.evaluate(t);
        const double den = v1.squaredNorm() + d.dot(v2);
        if (!(den > 0)) break;
        t = std::clamp(t - d.dot(v1) / den, 0.0, 1.0);
      }
      fit.parameters[i] = t;
    }
  }
  double ss = 0.0;
  for (std::size_t i = 0; i < m; ++i) ss += (fit.curve.evaluate(fit.parameters[i]) - points[i]).squaredNorm();
  fit.rms_m = std::sqrt(ss / double(m));
  return fit;
}

}  // namespace twin
