// A static triangle scene for ray casting (Embree 3 behind ray_scene.cpp). Objects keep the index
// they were added with, so a hit tells which object (robot link, harness, clamp, fixture) it struck.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "twin/core/mesh.h"

namespace twin::sim {

struct RayHit {
  bool hit = false;
  double distance = 0.0;  // along the unit direction, metres
  int object = -1;        // index given by RaySceneBuilder order
  int triangle = -1;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit geometric normal, facing the ray origin
  bool back_face = false;  // the ray struck the inside of a closed mesh (origin inside an object?)
};

class RayScene {
 public:
  // Meshes in the world frame; every mesh is validated (finite, indices in range). Empty meshes are
  // kept as objects with no triangles (never hit).
  explicit RayScene(const std::vector<Mesh>& objects);
  ~RayScene();
  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // `direction` must be unit length. Thread-safe.
  RayHit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double min_distance,
              double max_distance) const;

  // Casts `count` rays from one origin (a scanner column): Embree packets of 16 with the coherent
  // flag, several times faster than single rays for the neighbouring beams of a scan.
  void castBatch(const Eigen::Vector3d& origin, const Eigen::Vector3d* directions, std::size_t count,
                 double min_distance, double max_distance, RayHit* hits) const;

  int objectCount() const;
  std::size_t triangleCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twin::sim
