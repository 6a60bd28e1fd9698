#include "reconstruction/bspline_curve.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace twin {

BSplineCurve::BSplineCurve(int degree, std::vector<double> knots, std::vector<Eigen::Vector3d> control_points)
    : degree_(degree), knots_(std::move(knots)), control_(std::move(control_points)) {
  if (degree_ < 1) throw std::invalid_argument("BSplineCurve: degree below 1");
  if (control_.size() < std::size_t(degree_) + 1 || knots_.size() != control_.size() + std::size_t(degree_) + 1) {
    throw std::invalid_argument("BSplineCurve: knots must number control points + degree + 1");
  }
  for (std::size_t i = 1; i < knots_.size(); ++i) {
    if (knots_[i] < knots_[i - 1]) throw std::invalid_argument("BSplineCurve: decreasing knots");
  }
}

std::vector<double> BSplineCurve::clampedUniformKnots(int degree, int spans) {
  if (spans < 1 || degree < 1) throw std::invalid_argument("clampedUniformKnots: spans and degree must be >= 1");
  std::vector<double> knots(std::size_t(degree), 0.0);
  for (int i = 0; i <= spans; ++i) knots.push_back(double(i) / double(spans));
  knots.insert(knots.end(), std::size_t(degree), 1.0);
  return knots;
}

std::size_t BSplineCurve::span(double t) const {
  const std::size_t n = control_.size() - 1;  // last control point index
  const std::size_t p = std::size_t(degree_);
  if (t >= knots_[n + 1]) return n;  // the end of the domain belongs to the last span
  std::size_t lo = p, hi = n + 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (t < knots_[mid]) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return lo;
}

Eigen::Vector3d BSplineCurve::evaluate(double t) const {
  t = std::clamp(t, knots_[std::size_t(degree_)], knots_[control_.size()]);
  const std::size_t k = span(t);
  const std::size_t p = std::size_t(degree_);
  // de Boor: repeated convex combinations of the p + 1 control points of the span.
  std::vector<Eigen::Vector3d> d(p + 1);
  for (std::size_t j = 0; j <= p; ++j) d[j] = control_[k - p + j];
  for (std::size_t r = 1; r <= p; ++r) {
    for (std::size_t j = p; j >= r; --j) {
      const std::size_t i = k - p + j;
      const double den = knots_[i + p + 1 - r] - knots_[i];
      const double a = den > 0 ? (t - knots_[i]) / den : 0.0;
      d[j] = (1.0 - a) * d[j - 1] + a * d[j];
    }
  }
  return d[p];
}

Eigen::Vector3d BSplineCurve::derivative(double t, int order) const {
  if (order <= 0) return evaluate(t);
  if (order > degree_) return Eigen::Vector3d::Zero();
  // The derivative is a spline of degree p - 1 on the inner knots with control points
  // p (P_{i+1} - P_i) / (u_{i+p+1} - u_{i+1}).
  std::vector<Eigen::Vector3d> q;
  for (std::size_t i = 0; i + 1 < control_.size(); ++i) {
    const double den = knots_[i + std::size_t(degree_) + 1] - knots_[i + 1];
    q.push_back(den > 0 ? Eigen::Vector3d(degree_ * (control_[i + 1] - control_[i]) / den) : Eigen::Vector3d::Zero());
  }
  const std::vector<double> inner(knots_.begin() + 1, knots_.end() - 1);
  if (degree_ == 1) {
    // Piecewise constant: the control point of the span.
    const std::size_t k = span(std::clamp(t, knots_[1], knots_[control_.size()]));
    return q[std::min(k - 1, q.size() - 1)];
  }
  return BSplineCurve(degree_ - 1, inner, q).derivative(t, order - 1);
}

std::vector<double> BSplineCurve::basis(double t) const {
  t = std::clamp(t, knots_[std::size_t(degree_)], knots_[control_.size()]);
  const std::size_t k = span(t);
  const std::size_t p = std::size_t(degree_);
  // Cox-de Boor for the p + 1 functions that do not vanish on the span (Piegl and Tiller A2.2).
  std::vector<double> N(p + 1, 0.0), left(p + 1, 0.0), right(p + 1, 0.0);
  N[0] = 1.0;
  for (std::size_t j = 1; j <= p; ++j) {
    left[j] = t - knots_[k + 1 - j];
    right[j] = knots_[k + j] - t;
    double saved = 0.0;
    for (std::size_t r = 0; r < j; ++r) {
      const double den = right[r + 1] + left[j - r];
      const double temp = den > 0 ? N[r] / den : 0.0;
      N[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    N[j] = saved;
  }
  std::vector<double> all(control_.size(), 0.0);
  for (std::size_t j = 0; j <= p; ++j) all[k - p + j] = N[j];
  return all;
}

std::vector<Eigen::Vector3d> BSplineCurve::sample(std::size_t count) const {
  count = std::max<std::size_t>(count, 2);
  std::vector<Eigen::Vector3d> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = evaluate(double(i) / double(count - 1));
  return out;
}

double bsplineKnotSpacing(double noise_sigma_m, double bend_radius_m, double points_per_m, double min_m, double max_m) {
  if (!(noise_sigma_m > 0 && bend_radius_m > 0 && points_per_m > 0)) return max_m;
  const double h = std::pow(768.0 * std::pow(bend_radius_m, 3) * noise_sigma_m / std::sqrt(points_per_m), 1.0 / 4.5);
  return std::clamp(h, min_m, max_m);
}

namespace {

std::vector<double> chordParameters(const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> u(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) u[i] = u[i - 1] + (points[i] - points[i - 1]).norm();
  const double total = u.back();
  for (double& v : u) v = total > 0 ? v / total : 0.0;
  if (total <= 0) {
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = double(i) / double(u.size() - 1);
  }
  return u;
}

}  // namespace

BSplineFit fitCubicBSpline(const std::vector<Eigen::Vector3d>& points, const BSplineFitParams& params) {
  if (points.size() < 2) throw std::invalid_argument("fitCubicBSpline: fewer than 2 points");
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  const int spans = params.spans > 0 ? params.spans
                                     : std::max(1, int(std::lround(length / std::max(params.knot_spacing_m, 1e-9))));
  const int degree = 3;
  const std::vector<double> knots = BSplineCurve::clampedUniformKnots(degree, spans);
  const std::size_t nc = std::size_t(spans + degree);
  const std::size_t m = points.size();
  BSplineFit fit;
  fit.parameters = chordParameters(points);
  // The bending energy integral |S''(t)|^2 dt as a quadratic form in the control points: zero for
  // a straight line, so the penalty never bends what the data say is straight. B''_k is linear
  // on each span, so 2-point Gauss quadrature per span is exact.
  Eigen::MatrixXd DtD = Eigen::MatrixXd::Zero(Eigen::Index(nc), Eigen::Index(nc));
  {
    std::vector<BSplineCurve> unit;
    for (std::size_t k = 0; k < nc; ++k) {
      std::vector<Eigen::Vector3d> e(nc, Eigen::Vector3d::Zero());
      e[k].x() = 1.0;
      unit.emplace_back(degree, knots, e);
    }
    const double g = 0.5 / std::sqrt(3.0);
    for (int j = 0; j < spans; ++j) {
      const double lo = knots[std::size_t(degree + j)], hi = knots[std::size_t(degree + j + 1)];
      for (double x : {0.5 - g, 0.5 + g}) {
        const double t = lo + x * (hi - lo);
        Eigen::VectorXd v = Eigen::VectorXd::Zero(Eigen::Index(nc));
        for (std::size_t k = 0; k < nc; ++k) v(Eigen::Index(k)) = unit[k].derivative(t, 2).x();
        DtD += 0.5 * (hi - lo) * v * v.transpose();
      }
    }
  }
  Eigen::MatrixXd X(Eigen::Index(m), 3);
  for (std::size_t i = 0; i < m; ++i) X.row(Eigen::Index(i)) = points[i].transpose();
  const std::vector<Eigen::Vector3d> dummy(nc, Eigen::Vector3d::Zero());
  BSplineCurve basis_curve(degree, knots, dummy);
  for (int iter = 0; iter <= params.parameter_iterations; ++iter) {
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(Eigen::Index(m), Eigen::Index(nc));
    for (std::size_t i = 0; i < m; ++i) {
      const std::vector<double> N = basis_curve.basis(fit.parameters[i]);
      for (std::size_t k = 0; k < nc; ++k) B(Eigen::Index(i), Eigen::Index(k)) = N[k];
    }
    Eigen::MatrixXd A = B.transpose() * B;
    const double scale = A.trace() / std::max(DtD.trace(), 1e-300);
    A += params.smoothing * scale * DtD;
    A.diagonal().array() += 1e-12 * scale;
    const Eigen::MatrixXd P = A.ldlt().solve(B.transpose() * X);
    std::vector<Eigen::Vector3d> control(nc);
    for (std::size_t k = 0; k < nc; ++k) control[k] = P.row(Eigen::Index(k)).transpose();
    fit.curve = BSplineCurve(degree, knots, control);
    if (iter == params.parameter_iterations) break;
    // Parameter correction: a few Newton steps towards the foot point of each data point.
    for (std::size_t i = 0; i < m; ++i) {
      double t = fit.parameters[i];
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d d = fit.curve.evaluate(t) - points[i];
        const Eigen::Vector3d d1 = fit.curve.derivative(t, 1), d2 = fit.curve.derivative(t, 2);
        const double den = d1.squaredNorm() + d.dot(d2);
        if (!(den > 0)) break;
        t = std::clamp(t - d.dot(d1) / den, 0.0, 1.0);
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
