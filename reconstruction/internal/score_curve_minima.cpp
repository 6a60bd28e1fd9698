#include "reconstruction/internal/score_curve_minima.h"

#include <algorithm>

namespace twin::fit {

// Local minima of a score curve, best first, at least `separation` samples apart; a flat curve gives
// evenly spaced samples instead.
std::vector<std::size_t> pickAngles(const std::vector<double>& s, bool circular, int count, int separation,
                                    double flat_range, bool& flat) {
  const auto [mn, mx] = std::minmax_element(s.begin(), s.end());
  flat = (*mx - *mn) < flat_range;
  std::vector<std::size_t> out;
  const std::size_t n = s.size();
  if (flat) {
    const std::size_t every = std::max<std::size_t>(1, n / 24);
    for (std::size_t i = 0; i < n; i += every) out.push_back(i);
    return out;
  }
  std::vector<std::size_t> minima;
  for (std::size_t i = 0; i < n; ++i) {
    const bool has_l = circular || i > 0, has_r = circular || i + 1 < n;
    const double l = has_l ? s[(i + n - 1) % n] : 1e300, r = has_r ? s[(i + 1) % n] : 1e300;
    if (s[i] <= l && s[i] <= r) minima.push_back(i);
  }
  std::stable_sort(minima.begin(), minima.end(), [&](std::size_t a, std::size_t b) { return s[a] < s[b]; });
  for (std::size_t m : minima) {
    if (int(out.size()) >= count) break;
    bool ok = true;
    for (std::size_t o : out) {
      std::size_t d = m > o ? m - o : o - m;
      if (circular) d = std::min(d, n - d);
      ok = ok && int(d) >= separation;
    }
    if (ok) out.push_back(m);
  }
  return out;
}

// The best local minimum of another basin than `best` (the curve's lowest minimum), or npos. Another
// basin is at least `separation` samples away and behind a barrier: the curve between the two (on a
// circular sweep the lower of the two arcs' highest points) rises above it by at least
// `barrier_fraction` of the best minimum's depth below the curve's median. The noisy floor of one
// broad basin (a forearm roll whose clamp and harness hide part of it) has dips 8 degrees apart with
// hardly a rise between them: one answer, not two that fit alike.
std::size_t otherBasin(const std::vector<double>& s, bool circular, std::size_t best, int separation,
                       double barrier_fraction) {
  const std::size_t n = s.size(), npos = std::size_t(-1);
  if (n < 3 || best >= n) return npos;
  std::vector<double> sorted = s;
  std::nth_element(sorted.begin(), sorted.begin() + long(n / 2), sorted.end());
  const double rise = barrier_fraction * std::max(0.0, sorted[n / 2] - s[best]);
  // Highest point walking from `best` to m by +1 steps (circular) or straight (linear).
  const auto highest = [&](std::size_t from, std::size_t to, bool forward) {
    double h = -1e300;
    for (std::size_t i = from;; i = forward ? (i + 1) % n : (i + n - 1) % n) {
      h = std::max(h, s[i]);
      if (i == to) break;
    }
    return h;
  };
  std::size_t out = npos;
  for (std::size_t m = 0; m < n; ++m) {
    const bool has_l = circular || m > 0, has_r = circular || m + 1 < n;
    if ((has_l && s[(m + n - 1) % n] < s[m]) || (has_r && s[(m + 1) % n] < s[m])) continue;  // not a minimum
    std::size_t d = m > best ? m - best : best - m;
    if (circular) d = std::min(d, n - d);
    if (int(d) < separation || (out != npos && !(s[m] < s[out]))) continue;
    double barrier = 0.0;
    if (circular) barrier = std::min(highest(best, m, true), highest(best, m, false));
    else barrier = highest(std::min(best, m), std::max(best, m), true);
    if (barrier - s[m] >= rise) out = m;
  }
  return out;
}

}  // namespace twin::fit
