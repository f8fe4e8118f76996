// The engine's Step and the remote controller's Step allocate nothing, in every registered mode
// (assist::Policies(), the test-only `test_probe` of probe_policy.hpp included: a mode is covered
// by registering it), including the ticks that switch, re-plan and re-adapt; each of those is
// confirmed to have happened, and every Step's status is checked.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../testing/malloc_counter.hpp"
#include "engine_fixture.hpp"
#include "probe_policy.hpp"
#include "teleassist/assist/remote_controller.hpp"

namespace teleassist::assist {
namespace {

using ::teleassist::testing::CountAllocations;

class AssistNoAlloc : public ::testing::TestWithParam<int> {};

TEST_P(AssistNoAlloc, EngineAndControllerStepsAllocateNothing) {
  const std::string mode(Policies()[static_cast<std::size_t>(GetParam())].name);
  // out of the mode at 0.3 s and back at 0.6 s (through sc when the mode is dc)
  const std::string other = mode == "dc" ? "sc" : "dc";
  test::EngineFixture f("noalloc_" + mode);
  AssistOptions o = f.Options(mode, true);
  o.schedule = {ScheduledSwitch{0.3, other}, ScheduledSwitch{0.6, mode}};
  Engine engine(o, f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  RemoteController controller;
  RemoteControllerOptions co;
  controller.Reset(co);
  RemoteControllerOutput cout;
  f.Send(f.StatePose(0), 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk) << mode;  // may size its views
  ASSERT_EQ(controller.Step(out, f.arm, &cout), core::Status::kOk) << mode;
  const std::uint64_t generation = engine.task(0).adapted->generation();
  std::vector<double> switches;
  switches.reserve(4);  // no allocation while counting
  int plans = 0, bad_engine = 0, bad_controller = 0;
  const long allocations = CountAllocations([&] {
    for (int k = 1; k < 1200; ++k) {  // to 1.2 s: a periodic re-plan (0.5 s) after 0.6 s
      const double t = k * 1e-3;
      f.Send(f.StatePose(k < 500 ? 0 : 1), t);
      if (k == 700) f.objects.X_valve.p.x() += 0.01;  // the frames move: re-adaptation
      bad_engine += engine.Step(f.Input(t), &out) != core::Status::kOk;
      bad_controller += !core::IsUsable(controller.Step(out, f.arm, &cout));
      for (int e = 0; e < out.num_events; ++e) {
        if (out.events[static_cast<std::size_t>(e)].kind == EngineEvent::Kind::kModeSwitch &&
            switches.size() < switches.capacity()) {
          switches.push_back(t);
        }
      }
      plans += out.reference.kind == ReferenceKind::kPlan && out.reference.plan_new;
    }
  });
  EXPECT_EQ(allocations, 0) << mode;
  EXPECT_EQ(bad_engine, 0) << mode;
  EXPECT_EQ(bad_controller, 0) << mode;
  // what the test is for did happen: both switches, the re-adaptation, and (for a mode that
  // plans) a new plan at the switch back and a periodic re-plan
  ASSERT_EQ(switches.size(), 2u) << mode;
  EXPECT_NEAR(switches[0], 0.3, 1.5e-3) << mode;
  EXPECT_NEAR(switches[1], 0.6, 1.5e-3) << mode;
  EXPECT_GT(engine.task(0).adapted->generation(), generation) << mode;
  EXPECT_EQ(out.mode, GetParam()) << mode;
  if (out.reference.kind == ReferenceKind::kPlan) EXPECT_GE(plans, 2) << mode;
}

std::vector<int> AllPolicies() {
  std::vector<int> all;
  for (std::size_t i = 0; i < Policies().size(); ++i) all.push_back(static_cast<int>(i));
  return all;
}

INSTANTIATE_TEST_SUITE_P(Registry, AssistNoAlloc, ::testing::ValuesIn(AllPolicies()),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(
                               Policies()[static_cast<std::size_t>(info.param)].name);
                         });

}  // namespace
}  // namespace teleassist::assist
