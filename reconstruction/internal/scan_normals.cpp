#include "reconstruction/internal/scan_normals.h"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>

#include "reconstruction/neighbour_search.h"

namespace twin::fit {

std::vector<Eigen::Vector3d> scanNormals(const std::vector<Eigen::Vector3d>& points, std::size_t k,
                                         double max_variance_ratio) {
  std::vector<Eigen::Vector3d> out(points.size(), Eigen::Vector3d::Zero());
  if (points.empty()) return out;
  std::vector<Eigen::Vector3f> pf;
  pf.reserve(points.size());
  for (const Eigen::Vector3d& p : points) pf.push_back(p.cast<float>());
  const NeighbourSearch search(pf);
  // Each normal from its own neighbours only: the same with any thread count.
  tbb::parallel_for(std::size_t(0), points.size(), [&](std::size_t i) {
    std::vector<Neighbour> nb;
    search.knn(pf[i], k, nb);
    if (nb.size() < 3) return;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Neighbour& n : nb) c += points[n.index];
    c /= double(nb.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Neighbour& n : nb) cov += (points[n.index] - c) * (points[n.index] - c).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
    if (!(ev[1] > 0.0) || ev[0] > max_variance_ratio * ev[1]) return;
    out[i] = eig.eigenvectors().col(0);
  });
  return out;
}

}  // namespace twin::fit
