// What each scanner station could not see: for every station, the nearest return in every
// direction (a cube map of minimum ranges around the station), so that a point of a posed link
// model can be asked "did the station measure something in front of you?".
//
// The coarse score of the articulated fit (chain_coarse_search.h) charges a link sample that has
// no scan near it the full truncation cost. Back-face culling alone counts a sample hidden behind
// another link (or a harness, or a clamp) as visible, so the true pose of a partly hidden link
// pays for surface no scanner could reach, while a wrong pose that lays the same link over other
// scanned surface pays less: on the Franka Panda, with one station, that bias moved the elbow
// 10 degrees and the forearm roll 60-90 degrees. A sample the station saw past (a return more
// than `margin_m` nearer along its ray) is occluded: it says little either way.
//
// Cube map: the direction d in the scanner frame goes to the face of its largest |component| and
// to (d_b / |d_a|, d_c / |d_a|) on it, which costs two divisions (no trigonometry): the coarse
// search asks this for hundreds of millions of samples.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace twin {

struct StationOcclusionParams {
  double resolution_deg = 0.25;  // cube-map cell at the face centre (larger towards the edges)
  double margin_m = 0.03;        // a return this much nearer than the point occludes it
};

class StationOcclusion {
 public:
  // points[i] was measured by station station[i] (-1: unknown, ignored); T_world_scanner: one
  // pose per station. Throws InternalError on mismatched sizes or a non-positive resolution.
  StationOcclusion(const std::vector<Eigen::Vector3f>& points, const std::vector<std::int32_t>& station,
                   const std::vector<Eigen::Isometry3d>& T_world_scanner, const StationOcclusionParams& params = {});

  // True when station s measured a return in the direction of x more than margin_m nearer than x.
  bool occluded(std::size_t s, const Eigen::Vector3d& x) const;

  std::size_t stations() const { return stations_.size(); }

 private:
  struct Station {
    Eigen::Matrix3d R_scanner_world;
    Eigen::Vector3d origin;
    std::vector<float> min_range;  // 6 faces x n x n, +inf where nothing was measured
  };
  std::size_t cell(const Eigen::Vector3d& d) const;  // d in the scanner frame, non-zero
  std::vector<Station> stations_;
  int n_ = 1;  // cells per face side
  double margin_ = 0.03;
};

}  // namespace twin
