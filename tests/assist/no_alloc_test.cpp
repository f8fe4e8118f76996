// The engine's Step and the remote controller's Step allocate nothing, in every mode, including
// the ticks that switch, re-plan and re-adapt.
#include <gtest/gtest.h>

#include "../testing/malloc_counter.hpp"
#include "engine_fixture.hpp"
#include "teleassist/assist/remote_controller.hpp"

namespace teleassist::assist {
namespace {

using ::teleassist::testing::CountAllocations;

class AssistNoAlloc : public ::testing::TestWithParam<const char*> {};

TEST_P(AssistNoAlloc, EngineAndControllerStepsAllocateNothing) {
  test::EngineFixture f(std::string("noalloc_") + GetParam());
  AssistOptions o = f.Options(GetParam());
  o.schedule = {ScheduledSwitch{0.3, "dc"}, ScheduledSwitch{0.6, GetParam()}};
  Engine engine(o, f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  RemoteController controller;
  RemoteControllerOptions co;
  controller.Reset(co);
  RemoteControllerOutput cout;
  f.Send(f.StatePose(0), 0.0);
  engine.Step(f.Input(0.0), &out);  // the first tick starts the engine (may size its views)
  controller.Step(out, f.arm, &cout);
  const long allocations = CountAllocations([&] {
    for (int k = 1; k < 1000; ++k) {
      const double t = k * 1e-3;
      f.Send(f.StatePose(k < 500 ? 0 : 1), t);
      if (k == 700) f.objects.X_valve.p.x() += 0.01;  // the frames move: re-adaptation
      engine.Step(f.Input(t), &out);
      controller.Step(out, f.arm, &cout);
    }
  });
  EXPECT_EQ(allocations, 0);
}

INSTANTIATE_TEST_SUITE_P(Modes, AssistNoAlloc, ::testing::Values("dc", "sc", "ac"));

}  // namespace
}  // namespace teleassist::assist
