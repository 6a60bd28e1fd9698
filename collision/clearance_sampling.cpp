#include "collision/clearance_sampling.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "twin/core/kinematics.h"

namespace twin {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Piecewise-constant closing-speed bounds of every pair over [t0, t1]: the breakpoints of the
// motion's spans cut it into intervals, each with one speed bound per pair: v_a + v_b, in the frame
// of the link both hang from when they are parts of one robot (CollisionScene::commonLink), so two
// wrist links close only as fast as the wrist joints move them.
class PairSpeeds {
 public:
  // With state_at, the bounds of each interval start from the configuration at its start
  // (CollisionScene::pointSpeedBound with a SpanStart); without, they hold for any configuration.
  PairSpeeds(const CollisionScene& scene, const SceneMotion& motion, double t0, double t1, const SceneStateAt* state_at) {
    edges_.push_back(t0);
    for (const MotionSpan& s : motion.spans) {
      for (double e : {s.t0_s, s.t1_s}) {
        if (e > t0 && e < t1) edges_.push_back(e);
      }
    }
    edges_.push_back(std::max(t0, t1));
    std::sort(edges_.begin(), edges_.end());
    edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
    if (edges_.size() == 1) edges_.push_back(edges_.front());
    const std::size_t objects = scene.objects().size();
    std::vector<int> common;
    for (const ObjectPair& p : scene.pairs()) common.push_back(scene.commonLink(p.a, p.b));
    for (std::size_t k = 0; k + 1 < edges_.size(); ++k) {
      const double mid = 0.5 * (edges_[k] + edges_[k + 1]);
      const MotionSpan* span = nullptr;
      const auto it = std::upper_bound(motion.spans.begin(), motion.spans.end(), mid,
                                       [](double t, const MotionSpan& s) { return t < s.t0_s; });
      if (it != motion.spans.begin() && mid <= std::prev(it)->t1_s) span = &*std::prev(it);
      const std::vector<Eigen::VectorXd>& joints =
          span && span->joint_speed_max.size() == motion.joint_speed_max.size() ? span->joint_speed_max : motion.joint_speed_max;
      auto ropeSpeed = [&](int o) {
        const int rope = scene.objects()[std::size_t(o)].rope;
        if (rope >= 0 && span && std::size_t(rope) < span->rope_node_speed_max.size()) return span->rope_node_speed_max[std::size_t(rope)];
        return motion.rope_node_speed_max;
      };
      SpanStart start;
      if (state_at) {
        const SceneState s = (*state_at)(edges_[k]);
        const auto& robots = scene.description().robots;
        for (std::size_t r = 0; r < robots.size() && r < s.q.size(); ++r) {
          start.T_world_link.push_back(forwardKinematics(robots[r].model, robots[r].T_world_base, s.q[r]));
        }
        start.duration_s = edges_[k + 1] - edges_[k];
        if (span && span->joint_velocity.size() == motion.joint_speed_max.size()) start.joint_velocity = span->joint_velocity;
      }
      const SpanStart* from = state_at ? &start : nullptr;
      std::vector<double> v(objects, 0.0);
      for (std::size_t o = 0; o < objects; ++o) v[o] = scene.pointSpeedBound(int(o), joints, ropeSpeed(int(o)), -1, from);
      std::vector<double> rate;
      for (std::size_t q = 0; q < scene.pairs().size(); ++q) {
        const ObjectPair& p = scene.pairs()[q];
        if (p.b == kEnvironmentObject) rate.push_back(v[std::size_t(p.a)]);
        else if (common[q] < 0) rate.push_back(v[std::size_t(p.a)] + v[std::size_t(p.b)]);
        else rate.push_back(scene.pointSpeedBound(p.a, joints, 0.0, common[q], from) + scene.pointSpeedBound(p.b, joints, 0.0, common[q], from));
      }
      rate_.push_back(std::move(rate));
    }
  }

  double rate(std::size_t pair, std::size_t k) const { return rate_[k][pair]; }
  double maxRate(std::size_t pair) const {
    double m = 0.0;
    for (std::size_t k = 0; k < rate_.size(); ++k) m = std::max(m, rate(pair, k));
    return m;
  }
  std::size_t intervalOf(double t) const {
    const auto it = std::upper_bound(edges_.begin(), edges_.end(), t);
    const std::size_t k = it == edges_.begin() ? 0 : std::size_t(it - edges_.begin()) - 1;
    return std::min(k, rate_.size() - 1);
  }
  // How far the pair can close over [ta, tb].
  double closing(std::size_t pair, double ta, double tb) const {
    double sum = 0.0;
    for (std::size_t k = intervalOf(ta); k < rate_.size() && edges_[k] < tb; ++k) {
      const double lo = std::max(ta, edges_[k]), hi = std::min(tb, edges_[k + 1]);
      if (hi > lo) sum += rate(pair, k) * (hi - lo);
    }
    return sum;
  }
  // The largest s with closing(t, t + s) <= budget; infinity when it never closes that much.
  double advance(std::size_t pair, double t, double budget) const {
    double left = budget, at = t;
    for (std::size_t k = intervalOf(t); k < rate_.size(); ++k) {
      const double v = rate(pair, k), end = edges_[k + 1];
      if (end <= at) continue;
      if (v * (end - at) >= left) return at + left / v - t;
      left -= v * (end - at);
      at = end;
    }
    return kInf;
  }

 private:
  std::vector<double> edges_;
  std::vector<std::vector<double>> rate_;  // [interval][pair]
};

void record(ClearanceTimeline& out, std::size_t p, const PairClearance& c, double t) {
  out.clearance[p].push_back(c.clearance);
  out.exact[p].push_back(c.exact ? 1 : 0);
  if (c.clearance < out.at_min[p].clearance) {
    out.at_min[p] = c;
    out.time_of_min_s[p] = t;
  }
}

double pairMargin(const ClearanceSamplingParams& params, std::size_t pair) {
  return params.pair_margin_m.empty() ? params.safety_margin_m : params.pair_margin_m[pair];
}

// Samples taken so far over all blocks, against max_samples.
class SampleBudget {
 public:
  explicit SampleBudget(std::size_t max_samples) : max_(max_samples) {}
  void take(std::size_t count = 1) {
    const std::size_t total = used_.fetch_add(count) + count;
    if (total > max_) {
      throw std::invalid_argument("sampling needs more than " + std::to_string(max_) + " samples");
    }
  }

 private:
  std::size_t max_;
  std::atomic<std::size_t> used_{0};
};

// A block's timeline, shaped like the whole one.
ClearanceTimeline emptyLike(const ClearanceTimeline& whole, double t0) {
  ClearanceTimeline b;
  const std::size_t pairs = whole.clearance.size();
  b.clearance.assign(pairs, {});
  b.exact.assign(pairs, {});
  b.at_min.assign(pairs, PairClearance{kInf, {}, {}, false, kInf});
  b.time_of_min_s.assign(pairs, t0);
  return b;
}

// Appends block b (the next in time) to the whole timeline; the earlier block's minimum wins ties.
void append(ClearanceTimeline& whole, ClearanceTimeline&& b) {
  whole.times_s.insert(whole.times_s.end(), b.times_s.begin(), b.times_s.end());
  for (std::size_t p = 0; p < whole.clearance.size(); ++p) {
    whole.clearance[p].insert(whole.clearance[p].end(), b.clearance[p].begin(), b.clearance[p].end());
    whole.exact[p].insert(whole.exact[p].end(), b.exact[p].begin(), b.exact[p].end());
    if (b.at_min[p].clearance < whole.at_min[p].clearance) {
      whole.at_min[p] = b.at_min[p];
      whole.time_of_min_s[p] = b.time_of_min_s[p];
    }
  }
  whole.measurements += b.measurements;
  whole.skipped += b.skipped;
  whole.measure_seconds += b.measure_seconds;
  whole.state_seconds += b.state_seconds;
}

// Every pair at every sample of the fine fixed step (the reference), samples [k0, k1) of `times`.
void sampleExhaustive(CollisionScene& scene, const SceneStateAt& state_at, const std::vector<double>& times,
                      std::size_t k0, std::size_t k1, const ClearanceSamplingParams& params, ClearanceTimeline& out) {
  for (std::size_t k = k0; k < k1; ++k) {
    out.times_s.push_back(times[k]);
    auto t_state = std::chrono::steady_clock::now();
    scene.setState(state_at(times[k]));
    out.state_seconds += seconds(t_state);
    const auto t_measure = std::chrono::steady_clock::now();
    for (std::size_t p = 0; p < scene.pairs().size(); ++p) {
      record(out, p, scene.clearance(int(p), DistanceMethod::kExact, pairMargin(params, p) + params.exact_band_m), times[k]);
      ++out.measurements;
    }
    out.measure_seconds += seconds(t_measure);
  }
}

// Conservative advancement (see the header) over [t0, t1], from a measurement of every pair at t0;
// the sample at t1 only when `with_end` (else the next block takes it).
void sampleAdaptive(CollisionScene& scene, const SceneStateAt& state_at, double t0, double t1, bool with_end,
                    const PairSpeeds& speeds, const ClearanceSamplingParams& params, SampleBudget& budget_left,
                    ClearanceTimeline& out) {
  const std::size_t pairs = scene.pairs().size();
  const double tol = params.tolerance_m;
  std::vector<double> last_bound(pairs, -kInf), last_value(pairs, kInf), last_time(pairs, t0), last_refresh(pairs, -kInf),
      next_due(pairs, t0);
  std::vector<char> active(pairs, 1), measured(pairs, 0);
  double t = t0;
  while (true) {
    out.times_s.push_back(t);
    budget_left.take();
    const auto t_state = std::chrono::steady_clock::now();
    scene.setState(state_at(t));
    out.state_seconds += seconds(t_state);
    const auto t_measure = std::chrono::steady_clock::now();
    for (std::size_t p = 0; p < pairs; ++p) {
      const ObjectPair& pair = scene.pairs()[p];
      const double margin = pairMargin(params, p), exact_below = margin + params.exact_band_m;
      // Nothing of the pair moved since its last measurement: the same clearance (a cell's
      // standing parts cost one measurement).
      const double closed = measured[p] ? speeds.closing(p, last_time[p], t) : kInf;
      const bool refresh = t - last_refresh[p] >= params.refresh_s - 1e-12 && closed > 0.0;
      if (closed == 0.0 || (t < next_due[p] - 1e-12 && !refresh)) {
        // Far pairs hold the bound, >= margin until next_due (the budget was L - margin); active
        // ones their last measurement, which is within the tolerance of the truth until next_due.
        const double held = active[p] || closed == 0.0 ? last_value[p] : last_bound[p] - closed;
        out.clearance[p].push_back(held);
        out.exact[p].push_back(0);
        ++out.skipped;
        continue;
      }
      // Refreshes estimate mesh pairs (to a few per cent, CollisionScene::clearance); environment
      // pairs stay at the field.
      const PairClearance c = scene.clearance(int(p), DistanceMethod::kFast, exact_below, refresh && pair.b != kEnvironmentObject);
      ++out.measurements;
      record(out, p, c, t);
      last_bound[p] = c.lower_bound;
      last_value[p] = c.clearance;
      measured[p] = 1;
      last_time[p] = t;
      if (refresh) last_refresh[p] = t;
      const double budget = c.lower_bound - margin;
      active[p] = !(budget >= tol);
      next_due[p] = t + speeds.advance(p, t, active[p] ? tol : budget);
    }
    out.measure_seconds += seconds(t_measure);
    if (t >= t1) break;
    double next = std::min(t1, t + params.max_step_s);
    for (std::size_t p = 0; p < pairs; ++p) {
      next = std::min(next, next_due[p]);
      // A refresh only when the pair moves (a standing pair keeps its value).
      double refresh_due = last_refresh[p] + params.refresh_s;
      if (refresh_due <= t) refresh_due = t + params.refresh_s;  // it stood still since
      if (refresh_due < next && speeds.closing(p, t, refresh_due) > 0.0) next = refresh_due;
    }
    // A sample is always strictly later (float steps near t1 land on t1).
    if (!(next > t)) next = std::nextafter(t, kInf);
    if (t1 - next < 1e-9 * std::max(1.0, std::abs(t1))) next = t1;
    if (next >= t1 && !with_end) break;
    t = next;
  }
}

// [t0, t1] cut at t0 + k block_s: the cut depends on the motion alone, never on the thread count.
std::vector<double> blockEdges(double t0, double t1, double block_s) {
  std::vector<double> edges = {t0};
  if (block_s > 0.0) {
    const double count = std::ceil((t1 - t0) / block_s - 1e-9);
    if (count > 1e6) throw std::invalid_argument("sampling blocks: more than a million of " + std::to_string(block_s) + " s");
    for (double k = 1.0; k < count; k += 1.0) edges.push_back(t0 + k * block_s);
  }
  edges.push_back(t1);
  return edges;
}

// Runs block(scene, k) for every block k in parallel, each worker on its own copy of the scene.
void forEachBlock(const CollisionScene& scene, std::size_t blocks,
                  const std::function<void(CollisionScene&, std::size_t)>& block) {
  tbb::enumerable_thread_specific<std::unique_ptr<CollisionScene>> copies;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const tbb::blocked_range<std::size_t>& range) {
    std::unique_ptr<CollisionScene>& mine = copies.local();
    if (!mine) mine = std::make_unique<CollisionScene>(scene);
    for (std::size_t k = range.begin(); k < range.end(); ++k) block(*mine, k);
  });
}

}  // namespace

double clearanceSamplingStep(const CollisionScene& scene, const SceneMotion& motion, double tolerance,
                             double max_step_s, double* max_relative_speed) {
  if (!(tolerance > 0.0)) throw std::invalid_argument("sampling tolerance must be > 0");
  double t0 = 0.0, t1 = 1.0;
  if (!motion.spans.empty()) t0 = motion.spans.front().t0_s, t1 = std::max(t0, motion.spans.back().t1_s);
  const PairSpeeds speeds(scene, motion, t0 - 1.0, t1 + 1.0, nullptr);  // with the whole-motion bounds outside the spans
  double fastest = 0.0;
  for (std::size_t p = 0; p < scene.pairs().size(); ++p) fastest = std::max(fastest, speeds.maxRate(p));
  if (max_relative_speed) *max_relative_speed = fastest;
  return fastest > 0.0 ? std::min(max_step_s, tolerance / fastest) : max_step_s;
}

ClearanceTimeline sampleClearance(CollisionScene& scene, const SceneStateAt& state_at, double t0, double t1,
                                  const SceneMotion& motion, const ClearanceSamplingParams& params) {
  if (!(params.tolerance_m > 0.0)) throw std::invalid_argument("sampling tolerance must be > 0");
  ClearanceTimeline out;
  out.tolerance_m = params.tolerance_m;
  out.exhaustive = params.exhaustive;
  out.adaptive = !params.exhaustive;
  if (!params.pair_margin_m.empty() && params.pair_margin_m.size() != scene.pairs().size()) {
    throw std::invalid_argument("sampleClearance: pair_margin_m needs one margin per pair of the scene");
  }
  t1 = std::max(t0, t1);
  const PairSpeeds speeds(scene, motion, t0, t1, &state_at);
  double fastest = 0.0;
  for (std::size_t p = 0; p < scene.pairs().size(); ++p) fastest = std::max(fastest, speeds.maxRate(p));
  out.max_relative_speed_mps = fastest;
  out.step_s = fastest > 0.0 ? std::min(params.max_step_s, params.tolerance_m / fastest) : params.max_step_s;
  if (params.exhaustive) out.step_s *= params.exhaustive_step_fraction;
  const std::size_t pairs = scene.pairs().size();
  out.clearance.assign(pairs, {});
  out.exact.assign(pairs, {});
  out.at_min.assign(pairs, PairClearance{kInf, {}, {}, false, kInf});
  out.time_of_min_s.assign(pairs, t0);
  // Blocks of time sampled in parallel and joined in order. The exhaustive samples are the fixed
  // steps whatever the blocks; the adaptive ones start each block with a measurement of every pair.
  std::vector<double> times;
  if (params.exhaustive) {
    const double count = std::ceil((t1 - t0) / out.step_s - 1e-9) + 1.0;
    if (count > double(params.max_samples)) {
      throw std::invalid_argument("sampling needs " + std::to_string(std::size_t(count)) + " samples, more than " +
                                  std::to_string(params.max_samples));
    }
    const std::size_t n = std::size_t(count);
    for (std::size_t k = 0; k < n; ++k) times.push_back(k + 1 == n ? t1 : t0 + double(k) * out.step_s);
    if (n == 1) times[0] = t0;
  }
  const std::vector<double> edges = blockEdges(t0, t1, params.block_s);
  const std::size_t blocks = edges.size() - 1;
  std::vector<ClearanceTimeline> parts(blocks, emptyLike(out, t0));
  SampleBudget budget(params.max_samples);
  forEachBlock(scene, blocks, [&](CollisionScene& mine, std::size_t k) {
    const bool last = k + 1 == blocks;
    if (params.exhaustive) {
      auto firstAtOrAfter = [&](double t) { return std::size_t(std::lower_bound(times.begin(), times.end(), t) - times.begin()); };
      sampleExhaustive(mine, state_at, times, firstAtOrAfter(edges[k]), last ? times.size() : firstAtOrAfter(edges[k + 1]), params, parts[k]);
    } else {
      sampleAdaptive(mine, state_at, edges[k], edges[k + 1], last, speeds, params, budget, parts[k]);
    }
  });
  for (ClearanceTimeline& part : parts) append(out, std::move(part));
  scene.setState(state_at(t1));
  return out;
}

}  // namespace twin
