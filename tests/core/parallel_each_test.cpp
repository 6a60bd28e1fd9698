// parallelEach runs every task once and, when several throw, reports the lowest index's error
// whatever the scheduling (checked with one thread and with two).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "twin/core/parallel_each.h"

namespace twin {
namespace {

TEST(ParallelEach, RunsEveryTaskOnceAndReportsTheLowestIndexThatFailed) {
  for (std::size_t threads : {1u, 2u}) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    std::vector<std::atomic<int>> runs(200);
    parallelEach(runs.size(), [&](std::size_t i) { ++runs[i]; });
    for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
    for (int trial = 0; trial < 20; ++trial) {
      try {
        parallelEach(200, [&](std::size_t i) {
          if (i % 37 == 5) throw std::runtime_error("task " + std::to_string(i));  // 5, 42, 79, ...
        });
        ADD_FAILURE() << "nothing thrown";
      } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), "task 5") << threads << " threads";
      }
    }
  }
}

}  // namespace
}  // namespace twin
