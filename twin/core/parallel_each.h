// Independent tasks in parallel whose failure is reported as if they had run in order: when
// several throw, the exception of the lowest index is rethrown, so the error a user sees does not
// depend on the thread count or on scheduling (DESIGN.md: same input -> same output, errors too).
#pragma once

#include <cstddef>
#include <functional>

namespace twin {

// Runs task(i) for every i in [0, count), in parallel (TBB); returns when all are done.
void parallelEach(std::size_t count, const std::function<void(std::size_t)>& task);

}  // namespace twin
