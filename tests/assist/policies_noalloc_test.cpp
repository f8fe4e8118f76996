// The per-tick contract of the virtual-fixture and blending policies: Activate() (with the phase
// search) and Step() do not touch the heap, from the first tick on; and of shared control's valve
// paths (the reach model's adaptation and GMR, the held hand's turn). Allocations are counted by
// tests/testing/malloc_counter.hpp.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "../hsmm/random_model.hpp"
#include "malloc_counter.hpp"
#include "policy_test_util.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::assist {
namespace {

using ::teleassist::testing::CountAllocations;

TEST(PoliciesNoAllocTest, VirtualFixtureAndBlend) {
  std::mt19937 rng(31);
  TaskModel task;
  task.model = std::make_shared<const hsmm::TpHsmm>(hsmm::test::RandomModel(3, 2, 7, rng));
  task.adapted = std::make_unique<hsmm::AdaptedModel>(*task.model);
  task.phase_model = std::make_shared<const hsmm::TpHsmm>(hsmm::test::RandomModel(3, 2, 1, rng));
  task.adapted_phase = std::make_unique<hsmm::AdaptedModel>(*task.phase_model);
  task.filter_started = true;
  task.belief.occupancy = Eigen::Vector3d(0.7, 0.2, 0.1);
  task.site_offset.p = Eigen::Vector3d(0.0, 0.0, 0.05);  // the offset paths as well
  PolicyContext context;
  context.tasks = {&task};
  auto vfc = test::MakePolicy("vfc", context);
  auto blend = test::MakePolicy("blend", context);
  PolicyInput in;
  in.task = &task;
  in.command.valid = true;
  in.command.X.p = task.model->mu[0][0].head<3>();
  in.command.X.q = task.model->mu[0][0].segment<4>(3);
  in.command.V << 0.1, 0.0, -0.1, 0.2, 0.1, 0.0;
  PolicyOutput out;
  core::Status s_vfc = core::Status::kOk, s_blend = core::Status::kOk;
  const long allocations = CountAllocations([&] {
    s_vfc = vfc->Activate(in);
    for (int n = 0; n < 100; ++n) {
      in.time = n * in.dt;
      in.command.X.p += in.command.V.head<3>() * in.dt;
      if (core::IsUsable(s_vfc)) s_vfc = vfc->Step(in, &out);
      if (core::IsUsable(s_blend)) s_blend = blend->Step(in, &out);
    }
  });
  EXPECT_EQ(s_vfc, core::Status::kOk);
  EXPECT_EQ(s_blend, core::Status::kOk);
  EXPECT_EQ(allocations, 0);
}

TEST(PoliciesNoAllocTest, SharedControlOnTheValve) {
  std::mt19937 rng(37);
  TaskModel task;
  task.kind = teleop::TaskKind::kValve;
  task.model = std::make_shared<const hsmm::TpHsmm>(hsmm::test::RandomModel(4, 2, 7, rng));
  task.adapted = std::make_unique<hsmm::AdaptedModel>(*task.model);
  PolicyContext context;
  context.tasks = {&task};
  auto sc = test::MakePolicy("sc", context, "{valve_grasp: true}");
  teleop::TaskObjects objects;
  objects.X_handle.p = Eigen::Vector3d(0.1, 0.0, 0.0);
  core::ArmState arm;
  arm.X_WE = objects.X_handle;
  PolicyInput in;
  in.task = &task;
  in.objects = &objects;
  in.arm = &arm;
  in.command.valid = true;
  in.command.X.p = task.model->mu[0][0].head<3>();
  in.command.X.q = task.model->mu[0][0].segment<4>(3);
  in.command.V << 0.1, 0.0, -0.1, 0.2, 0.1, 0.0;
  PolicyOutput out;
  core::Status status = core::Status::kOk;
  const long allocations = CountAllocations([&] {
    status = sc->Activate(in);
    for (int n = 0; n < 100 && core::IsUsable(status); ++n) {
      in.time = n * in.dt;
      in.command.X.p += in.command.V.head<3>() * in.dt;
      in.command.gripper_closed = n >= 50;  // reach, then hold
      status = sc->Step(in, &out);
    }
  });
  EXPECT_EQ(status, core::Status::kOk);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace teleassist::assist
