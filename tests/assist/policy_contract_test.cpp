// The policy contract, for every registered policy (assist::Policies(): policies.def's and any
// added at run time, such as the test-only `test_probe` of probe_policy.hpp, which is covered by
// its registration alone). Each test is instantiated once per policy and named by it
// (Registry/PolicyContract.<check>/<policy>); every failure message names the policy too.
//  - Activate() and 100 Step()s allocate nothing, on each of two tasks (valve and target, one
//    with a non-identity site offset), and every status is usable;
//  - the options round trip: the defaults' Emit() read back by Parse() emit the same text;
//  - without a model the factory refuses with std::invalid_argument naming assistance.models,
//    or the policy serves (then its Step is usable or kNoSupport, never a non-finite reference);
//    with a model for one task only, Step on the other is kNoSupport or usable;
//  - a non-finite command gives a status that is not usable (the engine falls back) or a finite
//    reference;
//  - determinism: two policies built alike and stepped alike answer bit for bit alike.
// Allocations are counted by tests/testing/malloc_counter.hpp (hence a *_noalloc executable).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "../hsmm/random_model.hpp"
#include "policy_test_util.hpp"
#include "probe_policy.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/core/yaml_writer.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/forward.hpp"
#include "teleassist/teleop/task.hpp"

#ifdef TELEASSIST_NO_ALLOC_COUNT
// a sanitizer build: its allocator, not the counter (the other checks still run)
namespace teleassist::assist {
namespace {
template <class F>
long CountAllocations(F&& f) {
  f();
  return 0;
}
}  // namespace
}  // namespace teleassist::assist
#else
#include "malloc_counter.hpp"
namespace teleassist::assist {
namespace {
using ::teleassist::testing::CountAllocations;
}  // namespace
}  // namespace teleassist::assist
#endif

namespace teleassist::assist {
namespace {

// A task with a random pose model (3 states; the task's frames: two for the valve, one for the
// target) and phase model, adapted to the identity frames, its filter started on a flat emission.
std::unique_ptr<TaskModel> MakeTask(teleop::TaskKind kind, unsigned seed, bool pose, bool phase) {
  std::mt19937 rng(seed);
  auto task = std::make_unique<TaskModel>();
  task->kind = kind;
  const int frames = kind == teleop::TaskKind::kValve ? 2 : 1;
  task->frames = task->phase_frames = teleop::DefaultTaskFrames(kind, frames);
  EXPECT_EQ(static_cast<int>(task->frames.size()), frames);
  if (pose) {
    hsmm::TpHsmm m = hsmm::test::RandomModel(3, frames, 7, rng);
    m.s_max = 30;
    m.dt = 0.1;
    for (int i = 0; i < m.num_states; ++i) {
      m.duration_mean(i) = 8.0;
      m.duration_std(i) = 2.0;
    }
    task->model = std::make_shared<const hsmm::TpHsmm>(m);
    task->adapted = std::make_unique<hsmm::AdaptedModel>(*task->model);
    task->filter = std::make_unique<hsmm::OccupancyFilter>(*task->model);
    task->belief = task->filter->MakeOutput();
    if (task->filter->Reset(Eigen::VectorXd::Zero(task->model->num_states)) == core::Status::kOk) {
      task->filter_started = true;
      task->belief.occupancy = task->filter->occupancy();
      task->belief.state = task->filter->MostLikelyState();
    }
  }
  if (phase) {
    task->phase_model =
        std::make_shared<const hsmm::TpHsmm>(hsmm::test::RandomModel(3, frames, 1, rng));
    task->adapted_phase = std::make_unique<hsmm::AdaptedModel>(*task->phase_model);
  }
  return task;
}

struct Bench {
  std::vector<std::unique_ptr<TaskModel>> tasks;
  PolicyContext context;
  teleop::TaskObjects objects;
  core::ArmState arm;

  explicit Bench(bool pose = true, bool phase = true, bool second_has_models = true) {
    tasks.push_back(MakeTask(teleop::TaskKind::kValve, 11, pose, phase));
    tasks.push_back(MakeTask(teleop::TaskKind::kTarget, 13, pose && second_has_models,
                             phase && second_has_models));
    // the target task tracks another site than its model's (the tool tip vs the grasp point)
    tasks[1]->site_offset.p = Eigen::Vector3d(0.01, -0.02, 0.05);
    tasks[1]->site_offset.q = core::Quat4(0.98, 0.1, -0.1, 0.1).normalized();
    for (auto& t : tasks) context.tasks.push_back(t.get());
    arm.Resize(7);
  }
  // the input at tick n on task k: the operator near state 0's input pose, moving
  PolicyInput Input(int k, int n) {
    PolicyInput in;
    in.time = n * in.dt;
    in.task_index = k;
    in.task = tasks[static_cast<std::size_t>(k)].get();
    in.objects = &objects;
    in.arm = &arm;
    in.command.valid = true;
    const hsmm::TpHsmm* m = in.task->model ? in.task->model.get() : nullptr;
    in.command.X.p = m ? Eigen::Vector3d(m->mu[0][0].head<3>()) : Eigen::Vector3d(0.5, 0, 0.2);
    in.command.X.q =
        m ? core::Quat4(m->mu[0][0].segment<4>(3).normalized()) : core::Quat4(1, 0, 0, 0);
    in.command.V << 0.1, 0.0, -0.1, 0.2, 0.1, 0.0;
    in.command.X.p += in.command.V.head<3>() * in.time;
    arm.X_WE = in.command.X;
    return in;
  }
};

const PolicyRegistration& Registration(int index) {
  return Policies()[static_cast<std::size_t>(index)];
}

std::unique_ptr<Policy> Make(int index, const PolicyContext& context) {
  const PolicyRegistration& r = Registration(index);
  return r.make(context, *r.parse(nullptr));
}

bool Finite(const PolicyOutput& out) {
  if (!out.mu.allFinite() || !out.Sigma.allFinite() || !out.V_ff.allFinite()) return false;
  return out.kind != ReferenceKind::kPlan || (out.plan != nullptr && out.plan->means.allFinite());
}

// the bits of an answer, NaN-safe
bool SameBits(const PolicyOutput& a, const PolicyOutput& b) {
  const auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0;
  };
  const bool plans = (a.plan == nullptr) == (b.plan == nullptr) &&
                     (a.plan == nullptr || same(a.plan->means, b.plan->means));
  return a.kind == b.kind && same(a.mu, b.mu) && same(a.Sigma, b.Sigma) && same(a.V_ff, b.V_ff) &&
         std::memcmp(&a.phase, &b.phase, sizeof(double)) == 0 &&
         std::memcmp(&a.alpha, &b.alpha, sizeof(double)) == 0 && a.gripper == b.gripper &&
         a.plan_new == b.plan_new && a.bounded == b.bounded && plans;
}

class PolicyContract : public ::testing::TestWithParam<int> {
 protected:
  std::string name() const { return std::string(Registration(GetParam()).name); }
};

TEST_P(PolicyContract, ActivateAndStepAllocateNothingOnBothTasks) {
  Bench bench;
  auto policy = Make(GetParam(), bench.context);
  ASSERT_NE(policy, nullptr) << name();
  for (int k = 0; k < 2; ++k) {
    PolicyOutput out;
    core::Status first_bad = core::Status::kOk;
    int bad_tick = -1;
    PolicyInput in = bench.Input(k, 0);
    const long allocations = CountAllocations([&] {
      const core::Status a = policy->Activate(in);
      if (!core::IsUsable(a)) first_bad = a;
      for (int n = 0; n < 100; ++n) {
        in = bench.Input(k, n);
        const core::Status s = policy->Step(in, &out);
        if (!core::IsUsable(s) && bad_tick < 0) {
          first_bad = s;
          bad_tick = n;
        }
      }
    });
    EXPECT_EQ(allocations, 0) << name() << " on task " << k;
    EXPECT_EQ(first_bad, core::Status::kOk)
        << name() << " on task " << k << ": " << core::StatusName(first_bad) << " at tick "
        << bad_tick;
    EXPECT_TRUE(Finite(out)) << name() << " on task " << k;
  }
}

TEST_P(PolicyContract, OptionsEmitParseRoundTrip) {
  const PolicyRegistration& r = Registration(GetParam());
  const auto defaults = r.parse(nullptr);
  ASSERT_NE(defaults, nullptr) << name();
  core::YamlWriter first(true);
  defaults->Emit(first);
  const std::string text = first.Text();
  const core::ConfigNode section =
      core::ConfigNode::Parse(text.empty() ? "{}" : text, name() + ".yaml");
  std::shared_ptr<const PolicyOptions> back;
  try {
    back = r.parse(&section);
  } catch (const std::exception& e) {
    FAIL() << name() << ": its own Emit() is refused by its Parse(): " << e.what() << "\n" << text;
  }
  core::YamlWriter second(true);
  back->Emit(second);
  EXPECT_EQ(second.Text(), text) << name();
  // and an unknown key is an error naming the key (a typo never falls back to a default)
  const core::ConfigNode typo = core::ConfigNode::Parse("{no_such_key: 1}", name() + ".yaml");
  try {
    r.parse(&typo);
    ADD_FAILURE() << name() << ": an unknown key was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_key"), std::string::npos) << name() << e.what();
  }
}

TEST_P(PolicyContract, WithoutAModelRefusesNamingTheKeyOrServes) {
  Bench none(false, false);
  std::unique_ptr<Policy> policy;
  try {
    policy = Make(GetParam(), none.context);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("assistance.models"), std::string::npos)
        << name() << ": " << e.what();
    policy = nullptr;
  }
  for (int k = 0; k < 2 && policy; ++k) {  // it needs no model: it must still serve
    PolicyOutput out;
    PolicyInput in = none.Input(k, 0);
    const core::Status s = policy->Step(in, &out);
    EXPECT_TRUE(s == core::Status::kNoSupport || (core::IsUsable(s) && Finite(out)))
        << name() << " on task " << k << ": " << core::StatusName(s);
  }
  // a model for the first task only: the policy builds, and the second task is refused per tick
  Bench one(true, true, false);
  auto partial = Make(GetParam(), one.context);
  ASSERT_NE(partial, nullptr) << name();
  PolicyOutput out;
  PolicyInput in = one.Input(1, 0);
  const core::Status s = partial->Step(in, &out);
  EXPECT_TRUE(s == core::Status::kNoSupport || (core::IsUsable(s) && Finite(out)))
      << name() << ": " << core::StatusName(s);
}

TEST_P(PolicyContract, NonFiniteCommandFallsBackOrStaysFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int which = 0; which < 3; ++which) {
    Bench bench;
    auto policy = Make(GetParam(), bench.context);
    PolicyOutput out;
    PolicyInput in = bench.Input(0, 0);
    ASSERT_TRUE(core::IsUsable(policy->Activate(in))) << name();
    for (int n = 0; n < 10; ++n) {
      in = bench.Input(0, n);
      ASSERT_TRUE(core::IsUsable(policy->Step(in, &out))) << name() << " tick " << n;
    }
    in = bench.Input(0, 10);
    if (which == 0) in.command.X.p.x() = nan;
    if (which == 1) in.command.X.q.w() = nan;
    if (which == 2) in.command.V(3) = std::numeric_limits<double>::infinity();
    const core::Status s = policy->Step(in, &out);
    EXPECT_TRUE(!core::IsUsable(s) || Finite(out))
        << name() << ": a non-finite command ("
        << (which == 0   ? "position"
            : which == 1 ? "quaternion"
                         : "twist")
        << ") gave " << core::StatusName(s) << " with a non-finite reference";
    // and a finite command afterwards is served again
    in = bench.Input(0, 11);
    EXPECT_TRUE(core::IsUsable(policy->Step(in, &out)) && Finite(out)) << name();
  }
}

TEST_P(PolicyContract, SameInputsGiveTheSameAnswersBitForBit) {
  Bench a, b;
  auto pa = Make(GetParam(), a.context);
  auto pb = Make(GetParam(), b.context);
  for (int k = 0; k < 2; ++k) {
    PolicyOutput oa, ob;
    PolicyInput ia = a.Input(k, 0), ib = b.Input(k, 0);
    ASSERT_EQ(pa->Activate(ia), pb->Activate(ib)) << name();
    for (int n = 0; n < 50; ++n) {
      ia = a.Input(k, n);
      ib = b.Input(k, n);
      ASSERT_EQ(pa->Step(ia, &oa), pb->Step(ib, &ob)) << name() << " task " << k << " tick " << n;
      ASSERT_TRUE(SameBits(oa, ob)) << name() << " task " << k << " tick " << n;
    }
  }
}

std::vector<int> AllPolicies() {
  std::vector<int> all;
  for (std::size_t i = 0; i < Policies().size(); ++i) all.push_back(static_cast<int>(i));
  return all;
}

INSTANTIATE_TEST_SUITE_P(Registry, PolicyContract, ::testing::ValuesIn(AllPolicies()),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(Registration(info.param).name);
                         });

// The suite covers what the registry holds, the test-only policy included: every registered name
// has its instantiation (so a policy cannot be registered and skipped).
TEST(PolicyContractCoverage, EveryRegisteredPolicyHasItsTestsTheProbeIncluded) {
  ASSERT_EQ(test::kProbePolicy, FindPolicy("test_probe"));
  ASSERT_EQ(test::kProbePolicy, static_cast<int>(Policies().size()) - 1);
  const ::testing::UnitTest& unit = *::testing::UnitTest::GetInstance();
  for (const PolicyRegistration& r : Policies()) {
    int found = 0;
    for (int s = 0; s < unit.total_test_suite_count(); ++s) {
      const ::testing::TestSuite& suite = *unit.GetTestSuite(s);
      if (std::string(suite.name()) != "Registry/PolicyContract") continue;
      for (int t = 0; t < suite.total_test_count(); ++t) {
        const std::string test = suite.GetTestInfo(t)->name();
        found += test.size() > r.name.size() &&
                 test.compare(test.size() - r.name.size() - 1, std::string::npos,
                              "/" + std::string(r.name)) == 0;
      }
    }
    EXPECT_EQ(found, 5) << r.name;
  }
}

// Beyond the defaults: shared control's valve paths (valve_grasp: the reach model's adaptation and
// GMR, then the held hand's turn) allocate nothing either.
TEST(PolicyOptionsNoAlloc, SharedControlValveGraspReachThenHold) {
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
