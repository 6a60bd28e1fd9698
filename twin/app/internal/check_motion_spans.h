// Speed bounds of a `twin check` motion span by span (collision/clearance_sampling.h, MotionSpan):
// the sampler's step then follows the actual motion instead of one global bound, waits cost
// nothing and slow moves get large steps.
#pragma once

#include <vector>

#include "collision/clearance_sampling.h"
#include "twin/app/internal/check_inputs.h"

namespace twin::app {

// Per interval of the program (collision/joint_speed_spans.h: PTP phases cut into pieces of at most
// max_piece_s, or the segments of a CSV trajectory) and of the rope states: the joint speed bounds
// of the program's robot (the others stand still) and the fastest node of each rope (rope states
// are linear between their times, so the differences over the gaps bound them exactly).
std::vector<MotionSpan> checkMotionSpans(const CheckInputs& in, double max_piece_s = 0.05);

}  // namespace twin::app
