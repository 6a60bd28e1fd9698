#include "reconstruction/radius_profile.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "reconstruction/bspline_curve.h"

namespace twin {

namespace {

struct PSpline {
  Eigen::MatrixXd basis;     // samples x coefficients
  Eigen::MatrixXd penalty;   // D^T D
};

double medianOf(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// A guessed (interpolated) sample is never narrower than the measured samples around it: between
// two fitted samples at least their linear interpolation, beyond the last one at least its value.
// The spline alone extrapolates a trend past the last section (the clamp ends, where the cutting
// planes meet the clamp) and its standard error holds only the noise, not that bias; a twin that
// guesses too thin a harness hides interferences, one slightly too thick only reports them early.
void holdGuessesAtMeasuredBounds(const std::vector<double>& s, RadiusProfile& out) {
  const std::size_t n = out.radius_m.size();
  std::size_t previous = n;  // last fitted sample before i
  for (std::size_t i = 0; i < n; ++i) {
    if (!out.interpolated[i]) {
      previous = i;
      continue;
    }
    std::size_t next = i + 1;
    while (next < n && out.interpolated[next]) ++next;
    double floor = 0.0;
    if (previous < n && next < n) {
      const double t = (s[i] - s[previous]) / std::max(s[next] - s[previous], 1e-12);
      floor = (1.0 - t) * out.radius_m[previous] + t * out.radius_m[next];
    } else if (previous < n) {
      floor = out.radius_m[previous];
    } else if (next < n) {
      floor = out.radius_m[next];
    }
    out.radius_m[i] = std::max(out.radius_m[i], floor);
  }
}

}  // namespace

RadiusProfile smoothRadiusProfile(const std::vector<double>& s, const std::vector<double>& radius,
                                  const std::vector<bool>& fitted, const RadiusProfileParams& params) {
  RadiusProfile out;
  const std::size_t n = s.size();
  out.radius_m.assign(n, params.fallback_radius_m);
  out.fit_m.assign(n, params.fallback_radius_m);
  out.interpolated.assign(n, true);
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < n; ++i) {
    if (fitted[i] && std::isfinite(radius[i])) {
      used.push_back(i);
      out.interpolated[i] = false;
    }
  }
  if (used.empty() || n == 0) return out;
  const double s0 = s.front(), s1 = std::max(s.back(), s.front() + 1e-9);
  const int spans = std::max(1, int(std::lround((s1 - s0) / std::max(params.knot_spacing_m, 1e-6))));
  const int coefficients = spans + 3;
  // The basis from a cubic clamped B-spline on [0, 1] (the control points are placeholders).
  const BSplineCurve shape(3, BSplineCurve::clampedUniformKnots(3, spans),
                           std::vector<Eigen::Vector3d>(std::size_t(coefficients), Eigen::Vector3d::Zero()));
  Eigen::MatrixXd B(n, coefficients);
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<double> b = shape.basis((s[i] - s0) / (s1 - s0));
    for (int k = 0; k < coefficients; ++k) B(Eigen::Index(i), k) = b[std::size_t(k)];
  }
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(std::max(coefficients - 2, 1), coefficients);
  // Second divided differences over the Greville abscissae (the coefficients of a straight line
  // lie on a line there, also near the clamped ends, where plain (1, -2, 1) differences would bend
  // a linear taper).
  const std::vector<double>& knots = shape.knots();
  std::vector<double> greville(static_cast<std::size_t>(coefficients), 0.0);
  for (int k = 0; k < coefficients; ++k) {
    greville[std::size_t(k)] = (knots[std::size_t(k) + 1] + knots[std::size_t(k) + 2] + knots[std::size_t(k) + 3]) / 3.0;
  }
  const double hbar = 1.0 / double(spans);
  for (int k = 0; k + 2 < coefficients; ++k) {
    const double h0 = greville[std::size_t(k) + 1] - greville[std::size_t(k)];
    const double h1 = greville[std::size_t(k) + 2] - greville[std::size_t(k) + 1];
    D(k, k) = hbar / h0;
    D(k, k + 1) = -hbar / h0 - hbar / h1;
    D(k, k + 2) = hbar / h1;
  }
  const Eigen::MatrixXd P = D.transpose() * D;
  std::vector<char> active(n, 0);
  for (std::size_t i : used) active[i] = 1;
  Eigen::VectorXd coef;
  Eigen::MatrixXd Ainv, BtB;
  double sigma = 0.0;
  for (int pass = 0; pass < 3; ++pass) {
    BtB = Eigen::MatrixXd::Zero(coefficients, coefficients);
    Eigen::VectorXd Btr = Eigen::VectorXd::Zero(coefficients);
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      const Eigen::RowVectorXd row = B.row(Eigen::Index(i));
      BtB.noalias() += row.transpose() * row;
      Btr += row.transpose() * radius[i];
      ++m;
    }
    const double lambda = params.smoothing * double(m) / double(spans);
    const Eigen::MatrixXd A = BtB + lambda * P + 1e-12 * Eigen::MatrixXd::Identity(coefficients, coefficients);
    Ainv = A.inverse();
    coef = Ainv * Btr;
    std::vector<double> abs_residuals;
    for (std::size_t i = 0; i < n; ++i) {
      if (active[i]) abs_residuals.push_back(std::abs(radius[i] - B.row(Eigen::Index(i)).dot(coef)));
    }
    sigma = 1.4826 * medianOf(abs_residuals);
    if (pass == 2) break;
    bool changed = false;
    for (std::size_t i : used) {
      const bool keep = std::abs(radius[i] - B.row(Eigen::Index(i)).dot(coef)) <= params.outlier_factor * sigma + 1e-9;
      if (bool(active[i]) != keep) changed = true;
      active[i] = keep ? 1 : 0;
    }
    if (!changed) break;
  }
  // Residual scatter of the kept sections (the RMS, not the MAD, for the confidence bound).
  double sq = 0.0;
  std::size_t m = 0;
  double lo = 1e300, hi = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!active[i]) continue;
    const double r = radius[i] - B.row(Eigen::Index(i)).dot(coef);
    sq += r * r;
    ++m;
    lo = std::min(lo, radius[i]);
    hi = std::max(hi, radius[i]);
  }
  for (std::size_t i : used) {
    if (!active[i]) ++out.rejected;
  }
  out.fitted = m;
  out.residual_sigma_m = m > 1 ? std::sqrt(sq / double(m - 1)) : sigma;
  // Var(fit(s)) = sigma^2 b^T A^-1 B^T B A^-1 b for the penalised estimator.
  const Eigen::MatrixXd cov = Ainv * BtB * Ainv;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::VectorXd b = B.row(Eigen::Index(i)).transpose();
    const double fit = std::clamp(b.dot(coef), lo, hi);
    const double se = out.residual_sigma_m * std::sqrt(std::max(0.0, b.dot(cov * b)));
    out.fit_m[i] = fit;
    out.radius_m[i] = (fit + params.confidence_z * se) * (1.0 + params.relative_margin);
  }
  holdGuessesAtMeasuredBounds(s, out);
  return out;
}

}  // namespace twin
