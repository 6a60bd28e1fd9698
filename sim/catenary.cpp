#include "sim/catenary.h"

#include <algorithm>
#include <cmath>

#include "sim/internal/number_text.h"
#include "twin/core/error.h"

namespace twin::sim {
namespace {

using internal::numberText;
using internal::pointText;

// sinh(xi)/xi - 1 without cancellation for small xi (Taylor series to xi^10, error < 1e-17 there).
double sinhcMinusOne(double xi) {
  if (xi < 0.5) {
    const double x2 = xi * xi;
    return x2 * (1.0 / 6 + x2 * (1.0 / 120 + x2 * (1.0 / 5040 + x2 * (1.0 / 362880 +
                                                                    x2 * (1.0 / 39916800)))));
  }
  return std::sinh(xi) / xi - 1.0;
}

// d/dxi log(sinh(xi)/xi) = coth(xi) - 1/xi (series for small xi).
double dLogSinhc(double xi) {
  if (xi < 0.05) {
    const double x2 = xi * xi;
    return xi * (1.0 / 3 - x2 * (1.0 / 45 - x2 * (2.0 / 945)));
  }
  return 1.0 / std::tanh(xi) - 1.0 / xi;
}

// The xi > 0 with sinh(xi)/xi = 1 + excess (excess > 0): safeguarded Newton on the logarithm, which
// is smooth and increasing from xi^2/6 near 0 to xi - log(2 xi) for large xi.
double solveXi(double excess) {
  const double target = std::log1p(excess);
  auto f = [&](double xi) { return std::log1p(sinhcMinusOne(xi)) - target; };
  double lo = 0.0;
  double hi = excess < 1.0 ? std::sqrt(6.0 * excess) * 1.5 + 1e-300 : std::log(2.0 * (1.0 + excess)) + 2.0;
  while (f(hi) < 0.0) hi *= 2.0;
  double xi = excess < 1.0 ? std::sqrt(6.0 * excess) : std::log(2.0 * (1.0 + excess));
  xi = std::clamp(xi, lo, hi);
  for (int it = 0; it < 200; ++it) {
    const double fx = f(xi);
    if (fx > 0.0) hi = xi; else lo = xi;
    const double step = fx / std::max(dLogSinhc(xi), 1e-300);
    double next = xi - step;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - xi) <= 1e-15 * xi) return next;
    xi = next;
  }
  return xi;
}

}  // namespace

Catenary Catenary::between(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double length_m,
                           const Eigen::Vector3d& gravity, const std::string& source) {
  if (!a.allFinite()) throw InputError(source, "catenary", "start point", "finite coordinates", pointText(a));
  if (!b.allFinite()) throw InputError(source, "catenary", "end point", "finite coordinates", pointText(b));
  if (!gravity.allFinite() || gravity.norm() == 0.0) {
    throw InputError(source, "catenary", "gravity", "a finite non-zero vector", pointText(gravity));
  }
  const double chord = (b - a).norm();
  if (!std::isfinite(length_m) || !(length_m > chord)) {
    throw InputError(source, "catenary", "length_m",
                     "longer than the distance between the ends (" + numberText(chord) + " m)",
                     numberText(length_m) + " m");
  }
  Catenary c;
  c.start_ = a;
  c.length_ = length_m;
  c.up_ = -gravity.normalized();
  const Eigen::Vector3d d = b - a;
  c.rise_ = d.dot(c.up_);
  const Eigen::Vector3d dh = d - c.rise_ * c.up_;
  c.span_ = dh.norm();
  if (c.span_ <= 1e-9 * length_m) {
    // Plumb line: the rope hangs straight down from a and comes straight up to b.
    c.vertical_ = true;
    c.span_ = 0.0;
    const Eigen::Vector3d any = std::abs(c.up_.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    c.horizontal_ = (any - any.dot(c.up_) * c.up_).normalized();
    c.drop_a_ = 0.5 * (length_m - c.rise_);
    return c;
  }
  c.horizontal_ = dh / c.span_;
  // sqrt(L^2 - v^2) / h - 1, written without cancellation for near-taut ropes.
  const double lv = std::sqrt((length_m - c.rise_) * (length_m + c.rise_));
  const double excess = ((lv - c.span_) * (lv + c.span_)) / (c.span_ * (lv + c.span_));
  c.xi_ = solveXi(std::max(excess, 1e-300));
  c.a_ = c.span_ / (2.0 * c.xi_);
  c.beta_ = std::atanh(c.rise_ / length_m);
  return c;
}

Eigen::Vector3d Catenary::end() const { return start_ + horizontal_ * span_ + up_ * rise_; }

double Catenary::heightAt(double x) const {
  if (vertical_) return 0.0;
  // z(x) - z_a = 2 a sinh((x - 2 x0) / (2a)) sinh(x / (2a)), x0 / a = xi - beta.
  return 2.0 * a_ * std::sinh(x / (2.0 * a_) - xi_ + beta_) * std::sinh(x / (2.0 * a_));
}

double Catenary::arcLengthAt(double x) const {
  if (vertical_) return 0.0;
  return 2.0 * a_ * std::cosh(x / (2.0 * a_) - xi_ + beta_) * std::sinh(x / (2.0 * a_));
}

double Catenary::horizontalAt(double s) const {
  if (vertical_) return 0.0;
  s = std::clamp(s, 0.0, length_);
  const double c = xi_ - beta_;  // x0 / a
  double x = a_ * (c + std::asinh(s / a_ - std::sinh(c)));
  double lo = 0.0, hi = span_;
  x = std::clamp(x, lo, hi);
  // Newton refinement on the product form of s(x) (the closed-form inverse cancels for huge a).
  for (int it = 0; it < 50; ++it) {
    const double r = arcLengthAt(x) - s;
    if (r > 0.0) hi = x; else lo = x;
    const double slope = std::cosh(x / a_ - c);
    double next = x - r / slope;
    if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-15 * std::max(span_, 1e-300)) return next;
    x = next;
  }
  return x;
}

Eigen::Vector3d Catenary::pointAt(double s) const {
  s = std::clamp(s, 0.0, length_);
  if (vertical_) {
    if (s <= drop_a_) return start_ - up_ * s;
    return start_ - up_ * drop_a_ + up_ * (s - drop_a_);
  }
  const double x = horizontalAt(s);
  return start_ + horizontal_ * x + up_ * heightAt(x);
}

Eigen::Vector3d Catenary::tangentAt(double s) const {
  s = std::clamp(s, 0.0, length_);
  if (vertical_) return s < drop_a_ ? Eigen::Vector3d(-up_) : up_;
  const double u = horizontalAt(s) / a_ - (xi_ - beta_);
  // dx/ds = 1 / cosh u, dz/ds = tanh u.
  return (horizontal_ / std::cosh(u) + up_ * std::tanh(u)).normalized();
}

Eigen::Vector3d Catenary::lowestPoint() const {
  if (vertical_) return start_ - up_ * drop_a_;
  const double x0 = a_ * (xi_ - beta_);
  if (x0 <= 0.0) return start_;
  if (x0 >= span_) return end();
  return start_ + horizontal_ * x0 + up_ * heightAt(x0);
}

double Catenary::sagBelowChord() const {
  if (vertical_) return drop_a_ + std::min(0.0, rise_);  // depth of the loop below the lower end
  // The chord slope v / h equals z'(x) = sinh((x - x0) / a) at the point of largest sag.
  const double x = std::clamp(a_ * (std::asinh(rise_ / span_) + xi_ - beta_), 0.0, span_);
  return rise_ * x / span_ - heightAt(x);
}

std::vector<Eigen::Vector3d> Catenary::sample(int segments) const {
  segments = std::max(segments, 1);
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(segments) + 1);
  for (int i = 0; i <= segments; ++i) out.push_back(pointAt(length_ * i / segments));
  out.back() = end();  // exactly b
  return out;
}

}  // namespace twin::sim
