#include "collision/interference_events.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace twin {

const char* toString(InterferenceKind kind) {
  return kind == InterferenceKind::kCollision ? "collision" : "near_miss";
}

namespace {

double crossing(double t0, double c0, double t1, double c1, double level) {
  if (!(std::isfinite(c0) && std::isfinite(c1)) || c0 == c1) return 0.5 * (t0 + t1);
  return t0 + (t1 - t0) * std::clamp((level - c0) / (c1 - c0), 0.0, 1.0);
}

}  // namespace

std::vector<InterferenceEvent> findInterferenceEvents(const ClearanceTimeline& timeline, const CollisionScene& scene,
                                                      const ExactClearanceAt& exact_at,
                                                      const InterferenceParams& params) {
  std::vector<InterferenceEvent> events;
  const std::vector<double>& t = timeline.times_s;
  const std::size_t n = t.size();
  if (!params.pair_margin_m.empty() && params.pair_margin_m.size() != scene.pairs().size()) {
    throw std::invalid_argument("findInterferenceEvents: pair_margin_m needs one margin per pair of the scene");
  }
  for (std::size_t p = 0; p < timeline.clearance.size(); ++p) {
    const double margin = params.pair_margin_m.empty() ? params.safety_margin_m : params.pair_margin_m[p];
    const std::vector<double>& c = timeline.clearance[p];
    std::size_t k = 0;
    while (k < n) {
      if (!(c[k] < margin)) {
        ++k;
        continue;
      }
      const std::size_t first = k;
      std::size_t best = k;
      while (k < n && c[k] < margin) {
        if (c[k] < c[best]) best = k;
        ++k;
      }
      const std::size_t last = k - 1;
      InterferenceEvent e;
      e.pair = int(p);
      const ObjectPair& pair = scene.pairs()[p];
      e.a = scene.ref(pair.a);
      e.b = scene.ref(pair.b);
      e.start_s = first == 0 ? t[0] : crossing(t[first - 1], c[first - 1], t[first], c[first], margin);
      e.end_s = last + 1 >= n ? t[n - 1] : crossing(t[last], c[last], t[last + 1], c[last + 1], margin);
      // Golden-section search for the minimum around the lowest sample.
      double lo = best == 0 ? t[0] : t[best - 1];
      double hi = best + 1 >= n ? t[n - 1] : t[best + 1];
      PairClearance best_c = exact_at(int(p), t[best]);
      double best_t = t[best];
      const double g = (std::sqrt(5.0) - 1.0) / 2.0;
      double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      PairClearance f1 = exact_at(int(p), x1), f2 = exact_at(int(p), x2);
      auto keep = [&](const PairClearance& f, double x) {
        if (f.clearance < best_c.clearance) {
          best_c = f;
          best_t = x;
        }
      };
      keep(f1, x1);
      keep(f2, x2);
      for (int it = 0; it < params.refine_iterations && hi - lo > 1e-6; ++it) {
        if (f1.clearance < f2.clearance) {
          hi = x2;
          x2 = x1;
          f2 = f1;
          x1 = hi - g * (hi - lo);
          f1 = exact_at(int(p), x1);
          keep(f1, x1);
        } else {
          lo = x1;
          x1 = x2;
          f1 = f2;
          x2 = lo + g * (hi - lo);
          f2 = exact_at(int(p), x2);
          keep(f2, x2);
        }
      }
      e.min_clearance_m = best_c.clearance;
      e.time_of_min_s = best_t;
      e.witness_a = best_c.witness_a;
      e.witness_b = best_c.witness_b;
      e.kind = e.min_clearance_m <= 0.0 ? InterferenceKind::kCollision : InterferenceKind::kNearMiss;
      events.push_back(e);
    }
  }
  std::sort(events.begin(), events.end(), [](const InterferenceEvent& l, const InterferenceEvent& r) {
    return l.start_s != r.start_s ? l.start_s < r.start_s : l.pair < r.pair;
  });
  return events;
}

}  // namespace twin
