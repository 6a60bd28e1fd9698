// Binary PLY reading, ours against PCL's, side by side on the same file.
//
// Writes a binary little-endian PLY of N points (default 10M: x y z float, red green blue uchar,
// intensity float = 19 bytes per point) to /tmp, reads it with twin::readPointCloud (whole cloud),
// with a PointReader that only streams chunks (decode speed without the growing cloud), and with
// pcl::io::loadPLYFile into pcl::PointCloud<pcl::PointXYZRGB>; checks that all agree on the points,
// and prints points/s, GB/s and the ratio. Each reader runs `repeats` times from a warm page
// cache; the best run counts (the one least disturbed by other load on the machine).
//
//   ply_read_bench [points=10000000] [repeats=3] [file=/tmp/twin_ply_read_bench.ply] [--keep]
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "twin/core/point_io.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

twin::PointCloud makeCloud(std::size_t n) {
  twin::PointCloud c;
  c.positions.resize(n);
  c.colors.resize(n);
  c.intensity.resize(n);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<float> pos(-50.0f, 50.0f), inten(0.0f, 1.0f);
  for (std::size_t i = 0; i < n; ++i) {
    c.positions[i] = Eigen::Vector3f(pos(rng), pos(rng), pos(rng) * 0.1f);
    const std::uint64_t r = rng();
    c.colors[i] = twin::Rgb8{std::uint8_t(r), std::uint8_t(r >> 8), std::uint8_t(r >> 16)};
    c.intensity[i] = inten(rng);
  }
  return c;
}

struct Timing {
  double best = 1e30;
  void add(double s) { best = std::min(best, s); }
};

void report(const char* name, const Timing& t, std::size_t points, std::uint64_t bytes) {
  std::printf("%-34s %8.3f s  %7.2f Mpoints/s  %6.3f GB/s\n", name, t.best, double(points) / t.best / 1e6,
              double(bytes) / t.best / 1e9);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 10'000'000;
  int repeats = 3;
  std::filesystem::path file = "/tmp/twin_ply_read_bench.ply";
  bool keep = false;
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--keep") {
      keep = true;
    } else if (positional == 0) {
      n = std::stoull(a), ++positional;
    } else if (positional == 1) {
      repeats = std::stoi(a), ++positional;
    } else {
      file = a;
    }
  }

  std::printf("writing %zu points to %s ...\n", n, file.c_str());
  const twin::PointCloud cloud = makeCloud(n);
  auto t0 = Clock::now();
  twin::writePointCloud(file, cloud);  // binary little endian by default
  auto t1 = Clock::now();
  const std::uint64_t bytes = std::filesystem::file_size(file);
  std::printf("wrote %.1f MB in %.2f s\n\n", double(bytes) / 1e6, seconds(t0, t1));

  Timing ours_whole, ours_stream, pcl_time;
  twin::PointCloud got;
  for (int r = 0; r < repeats; ++r) {
    t0 = Clock::now();
    got = twin::readPointCloud(file);
    t1 = Clock::now();
    ours_whole.add(seconds(t0, t1));

    t0 = Clock::now();
    auto reader = twin::openPointReader(file);
    twin::PointCloud chunk;
    std::size_t streamed = 0;
    double checksum = 0;
    while (reader->next(chunk)) {
      streamed += chunk.size();
      checksum += chunk.positions.back().x();  // keep the decode observable
    }
    t1 = Clock::now();
    ours_stream.add(seconds(t0, t1));
    if (streamed != n) std::printf("stream read %zu points (checksum %g)\n", streamed, checksum);
  }

  pcl::PointCloud<pcl::PointXYZRGB> pcl_cloud;
  for (int r = 0; r < repeats; ++r) {
    pcl_cloud.clear();
    t0 = Clock::now();
    const int rc = pcl::io::loadPLYFile(file.string(), pcl_cloud);
    t1 = Clock::now();
    if (rc != 0) {
      std::printf("PCL failed to read the file (%d)\n", rc);
      return 3;
    }
    pcl_time.add(seconds(t0, t1));
  }

  // Same points from both readers (all of them, bit for bit).
  std::size_t mismatches = got.size() == n && pcl_cloud.size() == n ? 0 : 1;
  for (std::size_t i = 0; i < std::min(got.size(), pcl_cloud.size()); ++i) {
    const auto& p = pcl_cloud[i];
    const bool same = p.x == got.positions[i].x() && p.y == got.positions[i].y() &&
                      p.z == got.positions[i].z() && p.r == got.colors[i][0] &&
                      p.g == got.colors[i][1] && p.b == got.colors[i][2] &&
                      got.positions[i] == cloud.positions[i] && got.intensity[i] == cloud.intensity[i];
    mismatches += !same;
  }

  std::printf("%zu points, %.1f MB, best of %d runs:\n", n, double(bytes) / 1e6, repeats);
  report("twin readPointCloud (whole cloud)", ours_whole, n, bytes);
  report("twin PointReader (chunks only)", ours_stream, n, bytes);
  report("pcl::io::loadPLYFile<PointXYZRGB>", pcl_time, n, bytes);
  std::printf("ratio PCL time / twin time: %.1fx (whole cloud), %.1fx (streaming)\n",
              pcl_time.best / ours_whole.best, pcl_time.best / ours_stream.best);
  std::printf("points that differ between the readers: %zu\n", mismatches);
  if (!keep) std::filesystem::remove(file);
  return mismatches == 0 ? 0 : 1;
}
