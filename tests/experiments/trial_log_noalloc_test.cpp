// A trajectory.csv row costs no heap allocation (issue 22: cheap output), whatever the length of
// its numbers' text. Allocations are counted by tests/testing/malloc_counter.hpp.
#include <gtest/gtest.h>

#include "malloc_counter.hpp"
#include "testing.hpp"
#include "trial_log.hpp"

namespace teleassist::experiments::internal {
namespace {

TEST(TrialLogNoAlloc, RowsAfterTheFirstAllocateNothing) {
  const std::filesystem::path dir = testing::MakeTempDir("trial_log_noalloc");
  Eigen::VectorXd joints = Eigen::VectorXd::LinSpaced(7, 0.1, 0.7);
  Eigen::VectorXd occupancy = Eigen::VectorXd::Constant(14, 1.0 / 14);
  Eigen::VectorXd tasks = Eigen::VectorXd::Constant(2, 0.5);
  TrajectoryRow row;
  row.master_q = row.master_qd = row.master_tau = &joints;
  row.remote_q = row.remote_qd = row.remote_tau = &joints;
  row.occupancy = &occupancy;
  row.task_probability = &tasks;
  for (const std::vector<std::string>& columns :
       {std::vector<std::string>{"*"}, std::vector<std::string>{"ee_*", "p_state_*"}}) {
    TrialLog log(dir, 14, 2, columns);
    log.Row(row);  // the first row (the file stream's own buffer)
    const long allocations = testing::CountAllocations([&] {
      for (int k = 0; k < 1000; ++k) {
        row.t = 0.001 * k + 1e-9 / 3.0;
        joints(k % 7) = -1.0 / (k + 3.0);
        log.Row(row);
      }
    });
    EXPECT_EQ(allocations, 0) << columns.front();
    log.Commit();
  }
}

}  // namespace
}  // namespace teleassist::experiments::internal
