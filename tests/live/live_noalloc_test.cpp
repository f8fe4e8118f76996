// The live module's per-tick stages run without touching the heap: the predictor and the live
// operator, through whole trials in DC, SC, AC and VFC under delay. The one exception is the
// predictor's starting call (its catch-up): it runs the engine copy's first Step, and
// assist::Engine::Step sizes its filter inputs on its first call (Engine::Start: 2 allocations
// today, as on the remote engine's first tick). Allocations are counted by
// tests/testing/malloc_counter.hpp, only inside Step().
#include <gtest/gtest.h>

#include <memory>

#include "malloc_counter.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/live/live_operator.hpp"
#include "teleassist/live/predictor.hpp"
#include "testing.hpp"

namespace teleassist::live {
namespace {

using ::teleassist::testing::SetAllocationCounting;

class CountingOperator final : public operators::Operator {
 public:
  explicit CountingOperator(LiveOperator* op) : op_(op) {}
  core::Status Step(const operators::OperatorInput& in, operators::OperatorOutput* out) override {
    SetAllocationCounting(true);
    const core::Status s = op_->Step(in, out);
    SetAllocationCounting(false);
    return s;
  }
  const char* PhaseName(int i) const override { return op_->PhaseName(i); }
  int NumPhases() const override { return op_->NumPhases(); }

 private:
  LiveOperator* op_;
};

TEST(LiveNoAllocTest, PredictorAndLiveOperatorStepThroughWholeTrials) {
  for (const char* mode : {"dc", "sc", "ac", "vfc"}) {
    SCOPED_TRACE(mode);
    experiments::TrialOptions o = experiments::LoadTrialConfig(
        testing::SourceDir() / "configs" / "target_sc.yaml", testing::SourceDir());
    o.quiet = true;
    o.assistance.mode = mode;
    o.uplink.delay_s = o.downlink.delay_s = 0.2;
    o.time_limit_s = 2.0;
    LiveOperator op;
    std::unique_ptr<Predictor> predictor;
    PredictorOutput ghost;
    long steps = 0, valid = 0, start_allocations = -1, predictor_allocations = 0;
    experiments::TrialHooks hooks;
    hooks.make_operator = [&](const core::Pose& X_start) -> std::unique_ptr<operators::Operator> {
      LiveOperatorOptions lo;
      lo.capacity_s = o.time_limit_s + 1;
      op.Reset(lo, X_start, 1);
      return std::make_unique<CountingOperator>(&op);
    };
    hooks.on_tick = [&](const experiments::TrialTick& tick) {
      if (!predictor) {
        PredictorOptions po;
        po.uplink_delay_s = o.uplink.delay_s;
        predictor =
            std::make_unique<Predictor>(o.assistance, *tick.engine_setup, o.config_file, po);
      }
      // the person's hand target moves (as the window's input does, between ticks)
      op.command()->X_target.p =
          op.X_start().p + std::min(tick.t, 1.0) * Eigen::Vector3d(0.05, -0.1, -0.05);
      const PredictorInput in{tick.t, tick.sent, tick.downlink};
      const bool starting = !ghost.valid;
      const long before = ::teleassist::testing::CountedAllocations();
      SetAllocationCounting(true);
      EXPECT_EQ(predictor->Step(in, &ghost), core::Status::kOk);
      SetAllocationCounting(false);
      const long made = ::teleassist::testing::CountedAllocations() - before;
      if (starting && ghost.valid) start_allocations = made;  // set aside: see the file comment
      if (!(starting && ghost.valid)) predictor_allocations += made;
      ++steps;
      valid += ghost.valid ? 1 : 0;
      return true;
    };
    ::teleassist::testing::ResetAllocationCount();
    experiments::RunTrial(o, testing::MakeTempDir(std::string("live_noalloc_") + mode), hooks);
    EXPECT_GT(steps, 1900);
    EXPECT_GT(valid, 1700);           // the start (catch-up) and the ticks after it were counted
    EXPECT_GE(start_allocations, 0);  // the start happened (its count: the engine's business)
    EXPECT_EQ(predictor_allocations, 0);
    // the live operator's Step: everything else counted
    EXPECT_EQ(
        ::teleassist::testing::CountedAllocations() - start_allocations - predictor_allocations, 0);
  }
}

}  // namespace
}  // namespace teleassist::live
