// Every operator Step() runs without touching the heap, through whole trials in the test loop
// (strokes, corrections, failed grasps, turns, mode switches, tremor and scatter). Allocations are
// counted by tests/testing/malloc_counter.hpp, only inside Step().

#include <gtest/gtest.h>

#include <cstddef>

#include "malloc_counter.hpp"
#include "remote_loop.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "teleassist/operators/scripted_operator.hpp"

namespace teleassist::operators {
namespace {

// Wraps an operator and counts the heap allocations of its Step() calls only.
class CountingOperator final : public Operator {
 public:
  explicit CountingOperator(Operator* inner) : inner_(inner) {}
  core::Status Step(const OperatorInput& input, OperatorOutput* output) override {
    ::teleassist::testing::SetAllocationCounting(true);
    const core::Status s = inner_->Step(input, output);
    ::teleassist::testing::SetAllocationCounting(false);
    ++steps_;
    return s;
  }
  const char* PhaseName(int index) const override { return inner_->PhaseName(index); }
  int NumPhases() const override { return inner_->NumPhases(); }
  long steps() const { return steps_; }

 private:
  Operator* inner_;
  long steps_ = 0;
};

TEST(OperatorsNoAllocTest, ScriptedStepThroughWholeTrials) {
  for (const teleop::TaskKind task : {teleop::TaskKind::kTarget, teleop::TaskKind::kValve}) {
    ScriptedOptions o;
    o.task = task;
    o.perception.valve_angle_rad = 0.5;                          // failed grasps and re-approaches
    o.perception.target_position = Eigen::Vector3d(0.03, 0, 0);  // failed inserts
    o.imprecision.endpoint_scatter_m = 0.005;                    // corrections
    o.imprecision.endpoint_scatter_rad = 0.02;
    o.imprecision.tremor_rms_m = 0.001;
    o.imprecision.speed_variation = 0.2;
    ModeSwitch a, b;
    a.time_s = 1.0;
    b.after_phase = "approach";
    o.schedule = {a, b};
    ScriptedOperator op;
    op.Reset(o, testloop::StartPose(), 3);
    CountingOperator counting(&op);
    testloop::LoopOptions loop;
    loop.task = task;
    loop.delay_s = 0.3;
    ::teleassist::testing::ResetAllocationCount();
    const testloop::LoopResult r = testloop::RunLoop(&counting, loop);
    EXPECT_EQ(::teleassist::testing::CountedAllocations(), 0)
        << "over " << counting.steps() << " steps";
    EXPECT_TRUE(r.success);
    EXPECT_GT(op.failed_attempts(), 0);
  }
}

// the behaviours of issue 20: Fitts timing, acceptance on the view, adaptation (a remote that
// ignores the operator) and the failed state's retries and give-up
TEST(OperatorsNoAllocTest, ScriptedBehavioursStepWithoutAllocating) {
  for (const bool frozen : {false, true}) {
    for (const teleop::TaskKind task : {teleop::TaskKind::kTarget, teleop::TaskKind::kValve}) {
      ScriptedOptions o;
      o.task = task;
      o.timing = Timing::kFitts;
      o.acceptance = Acceptance::kView;
      o.perception.valve_angle_rad = -0.5;
      o.perception.target_position = Eigen::Vector3d(0.0, 0.05, 0);
      o.adaptation.unfollowed_strokes = 2;
      o.failed_state.enabled = true;
      o.imprecision.tremor_rms_m = 1e-4;
      ScriptedOperator op;
      op.Reset(o, testloop::StartPose(), 4);
      CountingOperator counting(&op);
      testloop::LoopOptions loop;
      loop.task = task;
      loop.delay_s = 0.3;
      loop.frozen_remote = frozen;
      ::teleassist::testing::ResetAllocationCount();
      const testloop::LoopResult r = testloop::RunLoop(&counting, loop);
      EXPECT_EQ(::teleassist::testing::CountedAllocations(), 0)
          << "over " << counting.steps() << " steps";
      EXPECT_EQ(r.success, !frozen);
      EXPECT_EQ(r.gave_up, frozen);
    }
  }
}

TEST(OperatorsNoAllocTest, RecordedStep) {
  Recording rec;
  for (int i = 0; i < 50; ++i) {
    rec.t.push_back(0.1 * i);
    core::Pose X;
    X.p = Eigen::Vector3d(0.5 + 0.01 * i, -0.6, 0.1);
    X.q = core::QuatExp(Eigen::Vector3d(0.0, 0.02 * i, 0.0));
    rec.pose.push_back(X);
    rec.gripper.push_back(i > 20);
    rec.mode.push_back(i > 30 ? 1 : 0);
  }
  RecordedOptions o;
  ModeSwitch s;
  s.time_s = 2.0;
  o.schedule = {s};
  RecordedOperator op;
  op.Reset(rec, o);
  CountingOperator counting(&op);
  testloop::LoopOptions loop;
  loop.time_limit_s = 6.0;
  ::teleassist::testing::ResetAllocationCount();
  const testloop::LoopResult r = testloop::RunLoop(&counting, loop);
  EXPECT_EQ(::teleassist::testing::CountedAllocations(), 0)
      << "over " << counting.steps() << " steps";
  EXPECT_TRUE(r.done);
}

}  // namespace
}  // namespace teleassist::operators
