#include "reconstruction/link_surface_samples.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "twin/core/error.h"

namespace twin {
namespace {

// Uniform double in [0, 1) from the top 53 bits: std::uniform_real_distribution is
// implementation-defined, this is the same on every standard library.
double unit(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

// Independent stream per link (splitmix64 finalizer of seed and index).
std::uint64_t linkSeed(std::uint64_t seed, std::size_t link) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (std::uint64_t(link) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::size_t LinkSurfaceSamples::totalCount() const {
  std::size_t n = 0;
  for (const auto& l : links) n += l.size();
  return n;
}

const Mesh& linkSurfaceMesh(const Link& link) {
  return link.visual.mesh.empty() ? link.collision.mesh : link.visual.mesh;
}

const Mesh& linkSurfaceMesh(const RobotModel& robot, std::size_t link) {
  static const Mesh kNone;  // immutable, shared: no global state that changes
  bool any_visual = false;
  for (const Link& l : robot.links) any_visual = any_visual || !l.visual.mesh.triangles.empty();
  const Link& l = robot.links.at(link);
  if (any_visual) return l.visual.mesh.triangles.empty() ? kNone : l.visual.mesh;
  return l.collision.mesh;
}

LinkSamples sampleMeshSurface(const Mesh& mesh, std::size_t count, std::uint64_t seed) {
  LinkSamples out;
  const std::size_t nt = mesh.triangles.size();
  // Cumulative areas for inverse-CDF triangle selection (area weighting).
  std::vector<double> cumulative(nt);
  std::vector<Eigen::Vector3d> normals(nt, Eigen::Vector3d::Zero());
  double total = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(tri[0])];
    const Eigen::Vector3d& b = mesh.vertices[std::size_t(tri[1])];
    const Eigen::Vector3d& c = mesh.vertices[std::size_t(tri[2])];
    const Eigen::Vector3d cr = (b - a).cross(c - a);
    const double len = cr.norm();
    if (std::isfinite(len) && len > 0.0) {
      total += 0.5 * len;
      normals[t] = cr / len;
    }
    cumulative[t] = total;
  }
  out.area_m2 = total;
  if (count == 0 || !(total > 0.0)) return out;
  out.points.reserve(count);
  out.normals.reserve(count);
  out.triangle.reserve(count);
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < count; ++i) {
    const double u = unit(rng) * total;
    // First triangle whose cumulative area exceeds u: never a zero-area triangle.
    std::size_t t =
        std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    if (t >= nt) t = nt - 1;
    while (normals[t].isZero() && t > 0) --t;  // u == total after rounding: last real triangle
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[std::size_t(tri[0])];
    const Eigen::Vector3d& b = mesh.vertices[std::size_t(tri[1])];
    const Eigen::Vector3d& c = mesh.vertices[std::size_t(tri[2])];
    // Uniform point in a triangle (Osada et al. 2002, shape distributions, eq. 1).
    const double s = std::sqrt(unit(rng));
    const double r = unit(rng);
    out.points.push_back((1.0 - s) * a + s * (1.0 - r) * b + s * r * c);
    out.normals.push_back(normals[t]);
    out.triangle.push_back(std::int32_t(t));
  }
  return out;
}

LinkSurfaceSamples sampleLinkSurfaces(const RobotModel& robot,
                                      const LinkSurfaceSampleParams& params) {
  if (!(params.spacing_m > 0.0) || !std::isfinite(params.spacing_m))
    throw InternalError("sampleLinkSurfaces: spacing_m must be positive and finite");
  LinkSurfaceSamples out;
  out.links.resize(robot.links.size());
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    const Mesh& mesh = linkSurfaceMesh(robot, l);
    const double area = mesh.area();
    const double wanted = std::round(area / (params.spacing_m * params.spacing_m));
    std::size_t count = std::isfinite(wanted) && wanted > 0.0 ? std::size_t(wanted) : 0;
    const bool capped = count > params.max_samples_per_link;
    count = std::min(count, params.max_samples_per_link);
    out.links[l] = sampleMeshSurface(mesh, count, linkSeed(params.seed, l));
    out.links[l].capped = capped;
  }
  return out;
}

std::vector<std::vector<std::uint8_t>> frontFacingSamples(
    const LinkSurfaceSamples& samples, const std::vector<Eigen::Isometry3d>& T_world_links,
    const std::vector<Eigen::Vector3d>& station_positions) {
  if (T_world_links.size() != samples.links.size())
    throw InternalError("frontFacingSamples: one pose per link expected");
  std::vector<std::vector<std::uint8_t>> visible(samples.links.size());
  for (std::size_t l = 0; l < samples.links.size(); ++l) {
    const LinkSamples& ls = samples.links[l];
    const Eigen::Isometry3d& T = T_world_links[l];
    visible[l].assign(ls.size(), 0);
    for (std::size_t i = 0; i < ls.size(); ++i) {
      const Eigen::Vector3d p = T * ls.points[i];
      const Eigen::Vector3d n = T.linear() * ls.normals[i];
      for (const Eigen::Vector3d& s : station_positions) {
        if (n.dot(s - p) > 0.0) {
          visible[l][i] = 1;
          break;
        }
      }
    }
  }
  return visible;
}

}  // namespace twin
