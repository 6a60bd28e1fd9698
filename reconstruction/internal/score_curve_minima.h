// The minima of a coarse score curve (one joint swept over its range, chain_coarse_search.cpp):
// which angles the beam keeps, and how far the best stands out from another basin (the joint's
// margin). Internal to reconstruction/.
#pragma once

#include <cstddef>
#include <vector>

namespace twin::fit {

// Local minima of a score curve, best first, at least `separation` samples apart; a flat curve gives
// evenly spaced samples instead.
std::vector<std::size_t> pickAngles(const std::vector<double>& s, bool circular, int count, int separation,
                                    double flat_range, bool& flat);

// The best local minimum of another basin than `best` (the curve's lowest minimum), or npos. Another
// basin is at least `separation` samples away and behind a barrier: the curve between the two (on a
// circular sweep the lower of the two arcs' highest points) rises above it by at least
// `barrier_fraction` of the best minimum's depth below the curve's median. The noisy floor of one
// broad basin (a forearm roll whose clamp and harness hide part of it) has dips 8 degrees apart with
// hardly a rise between them: one answer, not two that fit alike.
std::size_t otherBasin(const std::vector<double>& s, bool circular, std::size_t best, int separation,
                       double barrier_fraction);

}  // namespace twin::fit
