// Virtual scanner speed: our Embree ray caster against a CGAL AABB-tree ray caster on the same
// scene and the same rays, side by side in one run (issue: >= 5M rays/s on 2 cores).
// Usage: ray_cast_bench [step_deg]   (default 0.05 deg over a 360 x 140 deg sweep)
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench/bench_scene.h"
#include "sim/virtual_scanner.h"

namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const double step_deg = argc > 1 ? std::atof(argv[1]) : 0.05;
  std::vector<twin::sim::ScanSurface> surfaces = twin::bench::makeCellScene();
  std::size_t tris = 0;
  for (const auto& s : surfaces) tris += s.mesh.triangles.size();

  twin::sim::ScannerStation station;
  station.name = "bench";
  station.T_world_scanner = Eigen::Translation3d(4.0, -3.0, 1.6) * Eigen::Isometry3d::Identity();
  station.azimuth_min_deg = -180;
  station.azimuth_max_deg = 180;
  station.elevation_min_deg = -60;
  station.elevation_max_deg = 80;
  station.step_deg = step_deg;
  const std::int64_t rays = std::int64_t(station.rows()) * station.cols();
  std::printf("scene: %zu objects, %zu triangles; %d x %d = %lld rays\n", surfaces.size(), tris,
              station.rows(), station.cols(), static_cast<long long>(rays));

  auto t0 = std::chrono::steady_clock::now();
  twin::sim::VirtualScanner scanner(surfaces);
  const double embree_build = seconds(t0);
  twin::sim::VirtualScanParams params;
  params.noise_free = true;  // the peer casts exact rays; noise is measured on its own below
  t0 = std::chrono::steady_clock::now();
  const twin::sim::VirtualScanResult ours = scanner.scan(station, params);
  const double embree_scan = seconds(t0);

  t0 = std::chrono::steady_clock::now();
  std::vector<Triangle> soup;
  soup.reserve(tris);
  for (const auto& s : surfaces) {
    for (const auto& t : s.mesh.triangles) {
      const auto& a = s.mesh.vertices[t.x()];
      const auto& b = s.mesh.vertices[t.y()];
      const auto& c = s.mesh.vertices[t.z()];
      const Triangle tri(K::Point_3(a.x(), a.y(), a.z()), K::Point_3(b.x(), b.y(), b.z()),
                         K::Point_3(c.x(), c.y(), c.z()));
      if (!tri.is_degenerate()) soup.push_back(tri);
    }
  }
  Tree tree(soup.begin(), soup.end());
  tree.build();
  const double cgal_build = seconds(t0);

  const Eigen::Vector3d o = station.T_world_scanner.translation();
  const int rows = station.rows(), cols = station.cols();
  t0 = std::chrono::steady_clock::now();
  const std::int64_t cgal_hits = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, cols, 4), std::int64_t(0),
      [&](const tbb::blocked_range<int>& range, std::int64_t acc) {
        for (int c = range.begin(); c != range.end(); ++c) {
          const double az = (station.azimuth_min_deg + c * step_deg) * M_PI / 180;
          for (int r = 0; r < rows; ++r) {
            const double el = (station.elevation_min_deg + r * step_deg) * M_PI / 180;
            const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
            const K::Ray_3 ray(K::Point_3(o.x(), o.y(), o.z()), K::Vector_3(d.x(), d.y(), d.z()));
            auto hit = tree.first_intersection(ray);
            acc += hit ? 1 : 0;
          }
        }
        return acc;
      },
      std::plus<>());
  const double cgal_scan = seconds(t0);

  params.noise_free = false;
  const twin::sim::VirtualScanResult noisy = scanner.scan(station, params);
  std::printf("ours: casting %.3f s of the %.3f s scan; with range noise and mixed pixels the scan takes %.3f s\n",
              ours.cast_seconds, ours.seconds, noisy.seconds);
  const double ours_rate = double(rays) / embree_scan;
  const double cgal_rate = double(rays) / cgal_scan;
  std::printf("%-22s %10s %12s %14s %10s\n", "caster", "build s", "cast s", "rays/s", "hits");
  std::printf("%-22s %10.3f %12.3f %14.3e %10lld\n", "ours (Embree 3)", embree_build, embree_scan,
              ours_rate, static_cast<long long>(ours.hits));
  std::printf("%-22s %10.3f %12.3f %14.3e %10lld\n", "CGAL AABB_tree", cgal_build, cgal_scan,
              cgal_rate, static_cast<long long>(cgal_hits));
  std::printf("speed ratio ours/CGAL: %.1fx (goal: >= 5e6 rays/s: %s)\n", ours_rate / cgal_rate,
              ours_rate >= 5e6 ? "met" : "NOT met");
  return 0;
}
