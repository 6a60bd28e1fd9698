#include "reconstruction/cable_centerline.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "reconstruction/internal/polyline_tools.h"

namespace twin {
namespace {

struct SectionFrame {
  Eigen::Vector3d origin, t, u, v;  // v: "up" (world z made normal to the cable), u = v x t
};

SectionFrame frameAt(const std::vector<Eigen::Vector3d>& line, const std::vector<double>& arc, double s) {
  SectionFrame f;
  f.origin = internal::pointAtArc(line, arc, s);
  Eigen::Vector3d t = internal::pointAtArc(line, arc, s + 0.002) - internal::pointAtArc(line, arc, s - 0.002);
  if (t.norm() < 1e-12) t = Eigen::Vector3d::UnitX();
  f.t = t.normalized();
  Eigen::Vector3d v = Eigen::Vector3d::UnitZ() - f.t.z() * f.t;
  if (v.norm() < 1e-6) v = Eigen::Vector3d::UnitX() - f.t.x() * f.t;
  f.v = v.normalized();
  f.u = f.v.cross(f.t);
  return f;
}

// A section's centre sits at the mean arc of its points, half a section inside the cable's end;
// the cable reaches as far as its outermost points (the third from each end, so that a stray
// point does not stretch it). The centres are continued straight out to there, along the
// direction of the last 3 mm.
void extendToEnds(CableCenterline& line, const std::vector<double>& point_arc, const std::vector<std::size_t>& kept) {
  if (line.centers.size() < 2 || kept.size() < 6) return;
  std::vector<double> arcs;
  arcs.reserve(kept.size());
  for (std::size_t i : kept) arcs.push_back(point_arc[i]);
  std::sort(arcs.begin(), arcs.end());
  const double lo = arcs[2], hi = arcs[arcs.size() - 3];
  auto direction = [&](bool front) {
    const std::size_t n = line.centers.size();
    std::size_t k = 1;
    while (k + 1 < n && std::abs(line.arc[front ? k : n - 1 - k] - line.arc[front ? 0 : n - 1]) < 0.003) ++k;
    const Eigen::Vector3d d = front ? Eigen::Vector3d(line.centers[0] - line.centers[k])
                                    : Eigen::Vector3d(line.centers[n - 1] - line.centers[n - 1 - k]);
    return Eigen::Vector3d(d.normalized());
  };
  if (line.arc.front() - lo > 1e-4) {
    const Eigen::Vector3d d = direction(true);
    line.centers.insert(line.centers.begin(), line.centers.front() + (line.arc.front() - lo) * d);
    line.arc.insert(line.arc.begin(), lo);
    line.section_points.insert(line.section_points.begin(), 0);
  }
  if (hi - line.arc.back() > 1e-4) {
    const Eigen::Vector3d d = direction(false);
    line.centers.push_back(line.centers.back() + (hi - line.arc.back()) * d);
    line.arc.push_back(hi);
    line.section_points.push_back(0);
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::optional<CircleFit2d> fitCircle2d(const std::vector<Eigen::Vector2d>& points) {
  if (points.size() < 3) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= double(points.size());
  // Kasa: x^2 + y^2 + D x + E y + F = 0 by linear least squares (centred for conditioning).
  Eigen::MatrixXd A(points.size(), 3);
  Eigen::VectorXd b(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d q = points[i] - mean;
    A.row(Eigen::Index(i)) << q.x(), q.y(), 1.0;
    b(Eigen::Index(i)) = -q.squaredNorm();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 3) return std::nullopt;  // collinear points
  const Eigen::Vector3d x = qr.solve(b);
  Eigen::Vector2d c(-x(0) / 2, -x(1) / 2);
  double r2 = c.squaredNorm() - x(2);
  if (!(r2 > 0) || !c.allFinite()) return std::nullopt;
  double r = std::sqrt(r2);
  // Geometric refinement (Gauss-Newton on | |p - c| - r |).
  for (int it = 0; it < 15; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (const auto& p : points) {
      const Eigen::Vector2d d = p - mean - c;
      const double len = d.norm();
      if (len < 1e-12) continue;
      const Eigen::Vector3d J(-d.x() / len, -d.y() / len, -1.0);
      const double res = len - r;
      JtJ += J * J.transpose();
      Jtr += J * res;
    }
    const Eigen::Vector3d step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite()) return std::nullopt;
    c += step.head<2>();
    r += step(2);
    if (step.norm() < 1e-12) break;
  }
  if (!(r > 0) || !c.allFinite()) return std::nullopt;
  CircleFit2d fit;
  fit.center = c + mean;
  fit.radius = r;
  double ss = 0.0;
  for (const auto& p : points) ss += std::pow((p - fit.center).norm() - r, 2);
  fit.rms = std::sqrt(ss / double(points.size()));
  return fit;
}

namespace {

// The residual of one point along its ray (and its gradient in centre and radius).
double rayResidual(const Eigen::Vector2d& p, const Eigen::Vector2d& d, const Eigen::Vector2d& c, double r,
                   Eigen::Vector3d* J) {
  const Eigen::Vector2d q = p - c;
  const double b = d.dot(q);
  const Eigen::Vector2d across = q - b * d;  // from the ray's closest approach to the centre
  const double h2 = across.squaredNorm();
  if (h2 <= r * r) {
    // Back along the ray to the circle's near side: e = b - sqrt(r^2 - h^2).
    const double S = std::sqrt(r * r - h2);
    if (J) {
      const double Sj = std::max(S, 1e-9 * r);  // the slope grows without bound at grazing rays
      *J << Eigen::Vector2d(-d - across / Sj), -r / Sj;
    }
    return b - S;
  }
  // The ray misses: its distance along to the closest approach, plus how far it misses.
  const double H = std::sqrt(h2);
  if (J) *J << Eigen::Vector2d(-d - across / H), -1.0;
  return b + H - r;
}

std::optional<CircleFit2d> fitCircleAlongRaysFree(const std::vector<Eigen::Vector2d>& points,
                                                  const std::vector<Eigen::Vector2d>& directions,
                                                  const CircleFit2d& start, double radius = 0.0);

}  // namespace

std::optional<CircleFit2d> fitCircleAlongRays2d(const std::vector<Eigen::Vector2d>& points,
                                                const std::vector<Eigen::Vector2d>& directions,
                                                const CircleFit2d& start, double radius) {
  if (points.size() < 3 || directions.size() != points.size()) return std::nullopt;
  if (!(radius > 0)) {
    // The centre first with the start's radius held, then both: a free radius from a poor centre
    // can shrink towards a tiny circle that every ray misses.
    const std::optional<CircleFit2d> centred = fitCircleAlongRays2d(points, directions, start, start.radius);
    if (!centred) return std::nullopt;
    CircleFit2d from = *centred;
    from.radius = start.radius;
    return fitCircleAlongRaysFree(points, directions, from);
  }
  return fitCircleAlongRaysFree(points, directions, start, radius);
}

namespace {

std::optional<CircleFit2d> fitCircleAlongRaysFree(const std::vector<Eigen::Vector2d>& points,
                                                  const std::vector<Eigen::Vector2d>& directions,
                                                  const CircleFit2d& start, double radius) {
  const bool free_radius = !(radius > 0);
  Eigen::Vector2d c = start.center;
  double r = free_radius ? start.radius : radius;
  if (!(r > 0)) return std::nullopt;
  auto cost = [&](const Eigen::Vector2d& cc, double rr) {
    double ss = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) ss += std::pow(rayResidual(points[i], directions[i], cc, rr, nullptr), 2);
    return ss;
  };
  double ss = cost(c, r);
  for (int it = 0; it < 50; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < points.size(); ++i) {
      Eigen::Vector3d J;
      const double e = rayResidual(points[i], directions[i], c, r, &J);
      if (!free_radius) J(2) = 0.0;
      JtJ += J * J.transpose();
      Jtr += e * J;
    }
    if (!free_radius) JtJ(2, 2) = 1.0;
    JtJ.diagonal() *= 1.0 + 1e-6;
    Eigen::Vector3d step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite()) return std::nullopt;
    // Gauss-Newton with step halving: a step that does not lower the cost is shortened.
    bool better = false;
    for (int k = 0; k < 12 && !better; ++k, step *= 0.5) {
      const double rr = free_radius ? r + step(2) : r;
      if (!(rr > 0)) continue;
      const double trial = cost(c + step.head<2>(), rr);
      if (trial <= ss) {
        c += step.head<2>();
        r = rr;
        better = trial < ss;
        ss = trial;
        if (!better) break;
      }
    }
    if (!better || step.norm() < 1e-12 * r) break;
  }
  if ((c - start.center).norm() > 10.0 * std::max(r, start.radius)) return std::nullopt;
  CircleFit2d fit;
  fit.center = c;
  fit.radius = r;
  fit.rms = std::sqrt(ss / double(points.size()));
  return fit;
}

}  // namespace

CableCenterline cableCenterline(const std::vector<Eigen::Vector3d>& points, const CableOrdering& ordering,
                                const CableCenterlineParams& params, const std::vector<Eigen::Vector3d>& views) {
  if (!(params.section_length_m > 0) || params.passes < 1) {
    throw std::invalid_argument("cableCenterline: non-positive section length or passes");
  }
  if (!views.empty() && views.size() != points.size()) throw std::invalid_argument("cableCenterline: one view per point");
  std::vector<Eigen::Vector3d> line = ordering.backbone;
  std::vector<double> line_arc = ordering.backbone_arc;
  std::vector<double> point_arc = ordering.point_arc;
  std::vector<std::size_t> kept = ordering.order;  // sorted by arc along `line`
  CableCenterline out;
  std::optional<double> radius = params.radius_m;
  out.radius_estimated = !radius.has_value();
  out.along_rays = !views.empty();

  struct Section {
    SectionFrame frame;
    std::vector<Eigen::Vector2d> uv;
    std::vector<Eigen::Vector2d> rays;  // unit, towards the sensor, in the section plane
    double along = 0.0;
    double mid = 0.0;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    CircleFit2d start;                  // geometric fit (or a guess): where the fits start
    std::optional<CircleFit2d> free;    // along the rays, centre and radius
  };
  for (int pass = 0; pass < params.passes; ++pass) {
    if (pass > 0) {
      // Sections across the centres of the previous pass.
      if (out.centers.size() < 2) break;
      line = internal::smoothPolyline(out.centers, 0.001, 0.002);
      line_arc = internal::arcLengths(line);
      for (std::size_t i : kept) point_arc[i] = projectOntoPolyline(points[i], line, line_arc).arc;
      std::stable_sort(kept.begin(), kept.end(), [&](std::size_t a, std::size_t b) { return point_arc[a] < point_arc[b]; });
    }
    const double length = line_arc.back();
    const std::size_t count = std::max<std::size_t>(1, std::size_t(std::ceil(length / params.section_length_m)));
    const double step = length / double(count);
    std::vector<Section> sections;
    std::size_t k = 0;
    for (std::size_t s = 0; s < count; ++s) {
      const double lo = step * double(s), hi = s + 1 == count ? length + 1e-9 : step * double(s + 1);
      std::vector<std::size_t> members;
      while (k < kept.size() && point_arc[kept[k]] < lo) ++k;
      for (std::size_t j = k; j < kept.size() && point_arc[kept[j]] < hi; ++j) members.push_back(kept[j]);
      if (members.size() < params.min_section_points) continue;
      Section sec;
      sec.mid = 0.5 * (lo + std::min(hi, length));
      sec.frame = frameAt(line, line_arc, sec.mid);
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (std::size_t i : members) {
        const Eigen::Vector3d d = points[i] - sec.frame.origin;
        sec.uv.emplace_back(d.dot(sec.frame.u), d.dot(sec.frame.v));
        sec.along += d.dot(sec.frame.t);
        mean += sec.uv.back();
      }
      sec.along /= double(members.size());
      mean /= double(members.size());
      sec.mean = mean;
      const std::optional<CircleFit2d> geometric = fitCircle2d(sec.uv);
      // Without rays the points are taken as seen along the section's mean view: from the centre
      // towards the visible side.
      Eigen::Vector2d view = Eigen::Vector2d::UnitY();
      if (geometric && (mean - geometric->center).norm() > 0) view = (mean - geometric->center).normalized();
      for (std::size_t i : members) {
        Eigen::Vector2d ray = view;
        if (!views.empty()) {
          const Eigen::Vector2d r2(views[i].dot(sec.frame.u), views[i].dot(sec.frame.v));
          if (r2.norm() > 0.2) ray = r2.normalized();  // a ray along the cable says little across it
        }
        sec.rays.push_back(ray);
      }
      sec.start.radius = std::clamp(geometric ? geometric->radius : 0.001, params.min_radius_m, params.max_radius_m);
      sec.start.center = geometric ? geometric->center : Eigen::Vector2d(mean - 0.6 * sec.start.radius * view);
      sec.free = fitCircleAlongRays2d(sec.uv, sec.rays, sec.start);
      sections.push_back(std::move(sec));
    }
    out.sections = count;
    if (sections.empty()) throw std::invalid_argument("cableCenterline: no section holds enough points");
    if (!radius) {
      std::vector<double> radii;
      for (const Section& sec : sections) {
        if (sec.free && sec.free->radius >= params.min_radius_m && sec.free->radius <= params.max_radius_m &&
            (sec.free->center - sec.mean).norm() < 1.5 * sec.free->radius) {
          radii.push_back(sec.free->radius);
        }
      }
      if (radii.empty()) throw std::invalid_argument("cableCenterline: no section gives a plausible radius");
      radius = median(radii);
    }
    const double r = *radius;
    out.centers.clear();
    out.arc.clear();
    out.section_points.clear();
    double ss = 0.0;
    std::size_t n = 0;
    for (const Section& sec : sections) {
      CircleFit2d start = sec.start;
      if (sec.free && sec.free->radius > 0.5 * r && sec.free->radius < 2.0 * r) start = *sec.free;
      const std::optional<CircleFit2d> fit = fitCircleAlongRays2d(sec.uv, sec.rays, start, r);
      // Points on the surface lie within a radius of the centre, so does their mean: a centre
      // farther from it is a fit that ran off (a section of too few or too scattered points).
      if (!fit || (fit->center - sec.mean).norm() > 1.5 * r) continue;
      const SectionFrame& f = sec.frame;
      out.centers.push_back(f.origin + fit->center.x() * f.u + fit->center.y() * f.v + sec.along * f.t);
      out.arc.push_back(sec.mid);
      out.section_points.push_back(sec.uv.size());
      ss += fit->rms * fit->rms * double(sec.uv.size());
      n += sec.uv.size();
    }
    if (out.centers.empty()) throw std::invalid_argument("cableCenterline: no section could be fitted");
    out.radius_m = r;
    out.residual_rms_m = std::sqrt(ss / double(n));
    out.center_sigma_m = out.residual_rms_m / std::sqrt(double(n) / double(out.centers.size()));
  }
  extendToEnds(out, point_arc, kept);
  return out;
}

}  // namespace twin
