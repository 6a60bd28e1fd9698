#include "collision/clearance_sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace twin {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<double> objectSpeeds(const CollisionScene& scene, const SceneMotion& motion) {
  std::vector<double> v;
  for (std::size_t o = 0; o < scene.objects().size(); ++o) {
    v.push_back(scene.pointSpeedBound(int(o), motion.joint_speed_max, motion.rope_node_speed_max));
  }
  return v;
}

double pairSpeed(const std::vector<double>& v, const ObjectPair& p) {
  return v[std::size_t(p.a)] + (p.b == kEnvironmentObject ? 0.0 : v[std::size_t(p.b)]);
}

}  // namespace

double clearanceSamplingStep(const CollisionScene& scene, const SceneMotion& motion, double tolerance,
                             double max_step_s, double* max_relative_speed) {
  const std::vector<double> v = objectSpeeds(scene, motion);
  double fastest = 0.0;
  for (const ObjectPair& p : scene.pairs()) fastest = std::max(fastest, pairSpeed(v, p));
  if (max_relative_speed) *max_relative_speed = fastest;
  if (!(tolerance > 0.0)) throw std::invalid_argument("sampling tolerance must be > 0");
  return fastest > 0.0 ? std::min(max_step_s, tolerance / fastest) : max_step_s;
}

ClearanceTimeline sampleClearance(CollisionScene& scene, const SceneStateAt& state_at, double t0, double t1,
                                  const SceneMotion& motion, const ClearanceSamplingParams& params) {
  ClearanceTimeline out;
  out.tolerance_m = params.tolerance_m;
  out.exhaustive = params.exhaustive;
  double step = clearanceSamplingStep(scene, motion, params.tolerance_m, params.max_step_s, &out.max_relative_speed_mps);
  if (params.exhaustive) step *= params.exhaustive_step_fraction;
  out.step_s = step;
  const double span = std::max(0.0, t1 - t0);
  const double count = std::ceil(span / step - 1e-9) + 1.0;
  if (count > double(params.max_samples)) {
    throw std::invalid_argument("sampling needs " + std::to_string(std::size_t(count)) + " samples, more than " +
                                std::to_string(params.max_samples));
  }
  const std::size_t n = std::size_t(count);
  for (std::size_t k = 0; k < n; ++k) out.times_s.push_back(k + 1 == n ? t1 : t0 + double(k) * step);
  if (n == 1) out.times_s[0] = t0;

  const std::vector<double> v = objectSpeeds(scene, motion);
  const std::size_t pairs = scene.pairs().size();
  out.clearance.assign(pairs, std::vector<double>(n, kInf));
  out.exact.assign(pairs, std::vector<std::uint8_t>(n, 0));
  out.at_min.assign(pairs, PairClearance{kInf, {}, {}, false, kInf});
  out.time_of_min_s.assign(pairs, t0);
  std::vector<double> last_bound(pairs, -kInf), last_time(pairs, t0), last_refresh(pairs, -kInf);
  const double exact_below = params.safety_margin_m + params.exact_band_m;
  const DistanceMethod method = params.exhaustive ? DistanceMethod::kExact : DistanceMethod::kFast;

  for (std::size_t k = 0; k < n; ++k) {
    const double t = out.times_s[k];
    scene.setState(state_at(t));
    for (std::size_t p = 0; p < pairs; ++p) {
      const ObjectPair& pair = scene.pairs()[p];
      const double bound = last_bound[p] - pairSpeed(v, pair) * (t - last_time[p]);
      const bool refresh = t - last_refresh[p] >= params.refresh_s - 1e-12;
      if (!params.exhaustive && bound > exact_below && !refresh) {
        out.clearance[p][k] = bound;
        ++out.skipped;
        continue;
      }
      // Refreshes measure mesh pairs exactly (cheap enough); environment pairs stay at the field.
      const double ask = params.exhaustive || pair.b == kEnvironmentObject || !refresh ? exact_below : kInf;
      const PairClearance c = scene.clearance(int(p), method, ask);
      ++out.measurements;
      out.clearance[p][k] = c.clearance;
      out.exact[p][k] = c.exact ? 1 : 0;
      last_bound[p] = c.lower_bound;
      last_time[p] = t;
      if (refresh) last_refresh[p] = t;
      if (c.clearance < out.at_min[p].clearance) {
        out.at_min[p] = c;
        out.time_of_min_s[p] = t;
      }
    }
  }
  return out;
}

}  // namespace twin
