#include "sim/internal/rope_setup.h"

#include <algorithm>
#include <cmath>

#include "sim/catenary.h"
#include "sim/internal/number_text.h"
#include "twin/core/error.h"

namespace twin::sim::internal {
namespace {

void requirePositive(const RopeParams& p, const std::string& label, const char* field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) throw InputError(p.source, label, field, "a finite value > 0", numberText(v));
}

void requireNonNegative(const RopeParams& p, const std::string& label, const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0) throw InputError(p.source, label, field, "a finite value >= 0", numberText(v));
}

int linkCount(const RopeParams& p) {
  return std::max(8, static_cast<int>(std::ceil(p.length_m / p.segment_length_m - 1e-9)));
}

bool hasTangent(const RopeEnd& e) { return e.tangent.norm() > 0.0; }

}  // namespace

void validateRope(const RopeParams& p, const RopeEnd& a, const RopeEnd& b, int collider_count,
                  const std::string& label) {
  requirePositive(p, label, "length_m", p.length_m);
  requirePositive(p, label, "radius_m", p.radius_m);
  requirePositive(p, label, "mass_per_m", p.mass_per_m);
  requirePositive(p, label, "segment_length_m", p.segment_length_m);
  requireNonNegative(p, label, "bending_stiffness_Nm2", p.bending_stiffness_Nm2);
  requireNonNegative(p, label, "friction", p.friction);
  requireNonNegative(p, label, "damping_per_s", p.damping_per_s);
  requireNonNegative(p, label, "contact_free_end_m", p.contact_free_end_m);
  if (p.length_m / p.segment_length_m > 1e5) {
    throw InputError(p.source, label, "segment_length_m", "at most 100000 links per rope",
                     numberText(p.length_m / p.segment_length_m) + " links");
  }
  const RopeEnd* ends[2] = {&a, &b};
  for (int i = 0; i < 2; ++i) {
    const std::string where = label + ", end " + (i == 0 ? "a" : "b");
    const RopeEnd& e = *ends[i];
    if (!e.point.allFinite()) throw InputError(p.source, where, "point", "finite coordinates", pointText(e.point));
    if (!e.tangent.allFinite()) {
      throw InputError(p.source, where, "tangent", "a finite direction (or zero for a hinge)", pointText(e.tangent));
    }
    const double tn = e.tangent.norm();
    if (tn > 0.0 && std::abs(tn - 1.0) > 1e-3) {
      throw InputError(p.source, where, "tangent", "a unit vector (or zero for a hinge)",
                       "length " + numberText(tn));
    }
    if (e.collider < -1 || e.collider >= collider_count) {
      throw InputError(p.source, where, "collider",
                       "-1 (world) or a collider index below " + std::to_string(collider_count),
                       std::to_string(e.collider));
    }
  }
  const double chord = (b.point - a.point).norm();
  if (!(p.length_m > chord)) {
    throw InputError(p.source, label, "length_m",
                     "longer than the distance between the clamp points (" + numberText(chord) + " m)",
                     numberText(p.length_m) + " m");
  }
  // With tangents, the first and last links are fixed along them: the rest must span the gap.
  const double l = p.length_m / linkCount(p);
  const Eigen::Vector3d qa = hasTangent(a) ? Eigen::Vector3d(a.point + l * a.tangent.normalized()) : a.point;
  const Eigen::Vector3d qb = hasTangent(b) ? Eigen::Vector3d(b.point + l * b.tangent.normalized()) : b.point;
  const double inner = p.length_m - l * ((hasTangent(a) ? 1 : 0) + (hasTangent(b) ? 1 : 0));
  if (!(inner > (qb - qa).norm())) {
    throw InputError(p.source, label, "length_m",
                     "long enough to leave both clamps along their tangents (more than " +
                         numberText((qb - qa).norm() + (p.length_m - inner)) + " m)",
                     numberText(p.length_m) + " m");
  }
}

std::vector<Eigen::Vector3d> resampleByArcLength(const std::vector<Eigen::Vector3d>& poly, int segments) {
  std::vector<double> s(poly.size(), 0.0);
  for (std::size_t i = 1; i < poly.size(); ++i) s[i] = s[i - 1] + (poly[i] - poly[i - 1]).norm();
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(segments) + 1);
  std::size_t k = 0;
  for (int i = 0; i <= segments; ++i) {
    const double t = s.back() * i / segments;
    while (k + 2 < poly.size() && s[k + 1] < t) ++k;
    const double span = s[k + 1] - s[k];
    const double f = span > 0.0 ? std::clamp((t - s[k]) / span, 0.0, 1.0) : 0.0;
    out.push_back(poly[k] + f * (poly[k + 1] - poly[k]));
  }
  out.back() = poly.back();
  return out;
}

RopeLayout layoutRope(const RopeParams& p, const RopeEnd& a, const RopeEnd& b,
                      const std::vector<Eigen::Vector3d>& initial, const Eigen::Vector3d& gravity,
                      const std::string& label) {
  RopeLayout out;
  out.links = linkCount(p);
  out.rest_length_m = p.length_m / out.links;
  const double l = out.rest_length_m;
  out.clamped_a = hasTangent(a);
  out.clamped_b = hasTangent(b);
  const int n = out.links + 1;
  out.first_free = out.clamped_a ? 2 : 1;
  out.last_free = n - 1 - (out.clamped_b ? 2 : 1);
  const Eigen::Vector3d qa = out.clamped_a ? Eigen::Vector3d(a.point + l * a.tangent.normalized()) : a.point;
  const Eigen::Vector3d qb = out.clamped_b ? Eigen::Vector3d(b.point + l * b.tangent.normalized()) : b.point;
  const int k0 = out.clamped_a ? 1 : 0;           // node at qa
  const int k1 = n - 1 - (out.clamped_b ? 1 : 0);  // node at qb
  if (!initial.empty()) {
    if (initial.size() < 2) {
      throw InputError(p.source, label, "initial_centerline", "at least 2 points", std::to_string(initial.size()));
    }
    for (std::size_t i = 0; i < initial.size(); ++i) {
      if (!initial[i].allFinite()) {
        throw InputError(p.source, label + ", initial centerline point " + std::to_string(i), "point",
                         "finite coordinates", pointText(initial[i]));
      }
    }
    out.nodes = resampleByArcLength(initial, out.links);
  } else {
    // Catenary of the remaining length between the ends of the tangent links.
    const Catenary c = Catenary::between(qa, qb, p.length_m - l * (k0 + (n - 1 - k1)), gravity, p.source);
    const std::vector<Eigen::Vector3d> mid = c.sample(k1 - k0);
    out.nodes.assign(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
    for (int i = k0; i <= k1; ++i) out.nodes[i] = mid[i - k0];
  }
  out.nodes.front() = a.point;
  out.nodes[k0] = qa;
  out.nodes[k1] = qb;
  out.nodes.back() = b.point;
  return out;
}

}  // namespace twin::sim::internal
