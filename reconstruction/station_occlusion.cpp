#include "reconstruction/station_occlusion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "twin/core/error.h"

namespace twin {

StationOcclusion::StationOcclusion(const std::vector<Eigen::Vector3f>& points, const std::vector<std::int32_t>& station,
                                   const std::vector<Eigen::Isometry3d>& T_world_scanner,
                                   const StationOcclusionParams& params) {
  if (points.size() != station.size()) throw InternalError("StationOcclusion: one station index per point");
  if (!(params.resolution_deg > 0.0) || !(params.margin_m >= 0.0))
    throw InternalError("StationOcclusion: resolution must be positive and margin >= 0");
  // A face spans tan in [-1, 1]; at its centre a cell of width w subtends w radians.
  n_ = std::max(1, int(std::ceil(2.0 / (params.resolution_deg * M_PI / 180.0))));
  margin_ = params.margin_m;
  const std::size_t cells = 6 * std::size_t(n_) * std::size_t(n_);
  for (const Eigen::Isometry3d& T : T_world_scanner) {
    Station s;
    s.R_scanner_world = T.linear().transpose();
    s.origin = T.translation();
    s.min_range.assign(cells, std::numeric_limits<float>::infinity());
    stations_.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::int32_t k = station[i];
    if (k < 0 || std::size_t(k) >= stations_.size() || !points[i].allFinite()) continue;
    Station& s = stations_[std::size_t(k)];
    const Eigen::Vector3d d = s.R_scanner_world * (points[i].cast<double>() - s.origin);
    const double r = d.norm();
    if (!(r > 0.0)) continue;
    float& m = s.min_range[cell(d)];
    m = std::min(m, float(r));
  }
}

std::size_t StationOcclusion::cell(const Eigen::Vector3d& d) const {
  const Eigen::Vector3d a = d.cwiseAbs();
  int axis = 0;
  if (a.y() > a[axis]) axis = 1;
  if (a.z() > a[axis]) axis = 2;
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  const int face = 2 * axis + (d[axis] < 0.0 ? 1 : 0);
  const double inv = 1.0 / a[axis];
  const auto index = [&](double t) { return std::clamp(int((t * inv + 1.0) * 0.5 * n_), 0, n_ - 1); };
  return (std::size_t(face) * std::size_t(n_) + std::size_t(index(d[b]))) * std::size_t(n_) + std::size_t(index(d[c]));
}

bool StationOcclusion::occluded(std::size_t s, const Eigen::Vector3d& x) const {
  if (s >= stations_.size()) return false;
  const Station& st = stations_[s];
  const Eigen::Vector3d d = st.R_scanner_world * (x - st.origin);
  const double r = d.norm();
  if (!(r > 0.0)) return false;
  return double(st.min_range[cell(d)]) < r - margin_;
}

}  // namespace twin
