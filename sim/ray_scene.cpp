#include "sim/ray_scene.h"

#include <embree3/rtcore.h>

#include <limits>
#include <string>

#include "twin/core/error.h"
#include "twin/core/mesh_io.h"

namespace twin::sim {

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  int objects = 0;
  std::size_t triangles = 0;
  // Embree geometry id -> our object index (empty meshes get no geometry).
  std::vector<int> geometry_to_object;
  // Outward normals (right-hand rule on our CCW triangles) per geometry id and triangle; computed
  // by us so that front/back faces do not depend on Embree's winding convention.
  std::vector<std::vector<Eigen::Vector3f>> normals;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayScene::RayScene(const std::vector<Mesh>& objects) : impl_(std::make_unique<Impl>()) {
  // "threads=0" lets Embree use TBB's arena; the build is deterministic, which is all we need.
  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw InternalError("Embree: rtcNewDevice failed");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  impl_->objects = int(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Mesh& mesh = objects[i];
    if (mesh.triangles.empty()) continue;
    validateMesh(mesh, "scene object " + std::to_string(i));
    RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          mesh.vertices.size()));
    for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
      v[3 * k + 0] = float(mesh.vertices[k].x());
      v[3 * k + 1] = float(mesh.vertices[k].y());
      v[3 * k + 2] = float(mesh.vertices[k].z());
    }
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh.triangles.size()));
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
      t[3 * k + 0] = unsigned(mesh.triangles[k].x());
      t[3 * k + 1] = unsigned(mesh.triangles[k].y());
      t[3 * k + 2] = unsigned(mesh.triangles[k].z());
    }
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(impl_->scene, geom);
    rtcReleaseGeometry(geom);
    if (impl_->geometry_to_object.size() <= id) impl_->geometry_to_object.resize(id + 1, -1);
    impl_->geometry_to_object[id] = int(i);
    if (impl_->normals.size() <= id) impl_->normals.resize(id + 1);
    auto& normals = impl_->normals[id];
    normals.resize(mesh.triangles.size());
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
      const auto& tri = mesh.triangles[k];
      const Eigen::Vector3d n = (mesh.vertices[tri.y()] - mesh.vertices[tri.x()])
                                    .cross(mesh.vertices[tri.z()] - mesh.vertices[tri.x()]);
      const double len = n.norm();
      normals[k] = len > 0 ? Eigen::Vector3f((n / len).cast<float>()) : Eigen::Vector3f::Zero();
    }
    impl_->triangles += mesh.triangles.size();
  }
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) {
    throw InternalError("Embree: building the ray scene failed");
  }
}

RayScene::~RayScene() = default;
RayScene::RayScene(RayScene&&) noexcept = default;
RayScene& RayScene::operator=(RayScene&&) noexcept = default;

int RayScene::objectCount() const { return impl_->objects; }
std::size_t RayScene::triangleCount() const { return impl_->triangles; }

RayHit RayScene::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                      double min_distance, double max_distance) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = float(origin.x());
  rh.ray.org_y = float(origin.y());
  rh.ray.org_z = float(origin.z());
  rh.ray.dir_x = float(direction.x());
  rh.ray.dir_y = float(direction.y());
  rh.ray.dir_z = float(direction.z());
  rh.ray.tnear = float(min_distance);
  rh.ray.tfar = float(max_distance);
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);

  RayHit out;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.distance = rh.ray.tfar;
  out.object = impl_->geometry_to_object[rh.hit.geomID];
  out.triangle = int(rh.hit.primID);
  Eigen::Vector3d n = impl_->normals[rh.hit.geomID][rh.hit.primID].cast<double>();
  out.back_face = n.dot(direction) > 0;
  if (out.back_face) n = -n;
  out.normal = n;
  return out;
}

void RayScene::castBatch(const Eigen::Vector3d& origin, const Eigen::Vector3d* directions, std::size_t count,
                         double min_distance, double max_distance, RayHit* hits) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (std::size_t base = 0; base < count; base += 16) {
    const std::size_t n = std::min<std::size_t>(16, count - base);
    alignas(64) int valid[16];
    alignas(64) RTCRayHit16 rh;
    for (std::size_t k = 0; k < 16; ++k) {
      const bool on = k < n;
      valid[k] = on ? -1 : 0;
      const Eigen::Vector3d& d = directions[base + (on ? k : 0)];
      rh.ray.org_x[k] = float(origin.x());
      rh.ray.org_y[k] = float(origin.y());
      rh.ray.org_z[k] = float(origin.z());
      rh.ray.dir_x[k] = float(d.x());
      rh.ray.dir_y[k] = float(d.y());
      rh.ray.dir_z[k] = float(d.z());
      rh.ray.tnear[k] = float(min_distance);
      rh.ray.tfar[k] = float(max_distance);
      rh.ray.time[k] = 0.0f;
      rh.ray.mask[k] = 0xFFFFFFFFu;
      rh.ray.id[k] = unsigned(k);
      rh.ray.flags[k] = 0;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &context, &rh);
    for (std::size_t k = 0; k < n; ++k) {
      RayHit& out = hits[base + k];
      out = RayHit{};
      if (rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
      out.hit = true;
      out.distance = rh.ray.tfar[k];
      out.object = impl_->geometry_to_object[rh.hit.geomID[k]];
      out.triangle = int(rh.hit.primID[k]);
      Eigen::Vector3d nrm = impl_->normals[rh.hit.geomID[k]][rh.hit.primID[k]].cast<double>();
      out.back_face = nrm.dot(directions[base + k]) > 0;
      out.normal = out.back_face ? Eigen::Vector3d(-nrm) : nrm;
    }
  }
}

}  // namespace twin::sim
