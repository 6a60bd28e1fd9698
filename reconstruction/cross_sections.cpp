#include "reconstruction/cross_sections.h"

#include <algorithm>
#include <cmath>

#include "reconstruction/neighbour_search.h"

namespace twin {

std::vector<CuttingPlaneAt> cuttingPlanes(const std::vector<Eigen::Vector3d>& points,
                                          const std::vector<Eigen::Vector3d>& tangents,
                                          const std::vector<double>& arc_length_m) {
  std::vector<CuttingPlaneAt> planes(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    planes[i].point = points[i];
    planes[i].normal = tangents[i].normalized();
    planes[i].arc_length_m = i < arc_length_m.size() ? arc_length_m[i] : 0.0;
  }
  return planes;
}

std::vector<CrossSection> crossSections(const Wireframe& wireframe, const std::vector<CuttingPlaneAt>& planes,
                                        const CrossSectionParams& params) {
  std::vector<CrossSection> sections(planes.size());
  for (std::size_t k = 0; k < planes.size(); ++k) sections[k].plane = planes[k];
  if (planes.empty() || wireframe.edges.empty()) return sections;
  std::vector<Eigen::Vector3f> centres;
  centres.reserve(planes.size());
  for (const auto& p : planes) centres.push_back(p.point.cast<float>());
  const NeighbourSearch search(std::move(centres));
  double step = 0.0;
  for (std::size_t k = 1; k < planes.size(); ++k) step += (planes[k].point - planes[k - 1].point).norm();
  step = planes.size() > 1 ? step / double(planes.size() - 1) : 1.0;
  const double r2 = params.max_radius_m * params.max_radius_m;
  Neighbour nearest;
  for (const auto& e : wireframe.edges) {
    const Eigen::Vector3d& a = wireframe.vertices[e[0]];
    const Eigen::Vector3d& b = wireframe.vertices[e[1]];
    const Eigen::Vector3d mid = 0.5 * (a + b);
    if (!search.nearest(mid.cast<float>(), nearest)) continue;
    const int window = params.index_window + int(std::ceil((a - b).norm() / std::max(step, 1e-9)));
    const int lo = std::max(0, int(nearest.index) - window);
    const int hi = std::min(int(planes.size()) - 1, int(nearest.index) + window);
    for (int k = lo; k <= hi; ++k) {
      const CuttingPlaneAt& plane = planes[std::size_t(k)];
      const double da = (a - plane.point).dot(plane.normal);
      const double db = (b - plane.point).dot(plane.normal);
      if ((da > 0.0) == (db > 0.0) || da == db) continue;
      const double t = da / (da - db);
      const Eigen::Vector3d q = a + t * (b - a);
      if ((q - plane.point).squaredNorm() > r2) continue;
      const Eigen::Vector3d chord = (b - a) - (b - a).dot(plane.normal) * plane.normal;
      sections[std::size_t(k)].points.push_back(q);
      sections[std::size_t(k)].chord_terms.push_back(t * (1.0 - t) * chord.squaredNorm());
    }
  }
  return sections;
}

}  // namespace twin
