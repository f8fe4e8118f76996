// The assistance engine against the math it calls (hsmm GMR, planning), mode switching, the
// out-of-support fallback, and the remote controller's blend; no simulator.
#include "teleassist/assist/engine.hpp"

#include <gtest/gtest.h>

#include "engine_fixture.hpp"
#include "teleassist/assist/remote_controller.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/hsmm/gmr.hpp"

namespace teleassist::assist {
namespace {

using test::EngineFixture;

// equality with the same arithmetic run independently (a few ulps of reordering at most)
constexpr double kSameMath = 1e-12;

// `policy`'s options from the YAML text of its section
std::shared_ptr<const PolicyOptions> PolicySection(const std::string& policy,
                                                   const std::string& yaml) {
  const core::ConfigNode node = core::ConfigNode::Parse(yaml, "test.yaml");
  return Policies()[static_cast<std::size_t>(FindPolicy(policy))].parse(&node);
}

// the engine's valve frames, as the model names them, from the fixture's sensed objects
hsmm::AdaptedModel AdaptedToTheObjects(const EngineFixture& f) {
  hsmm::AdaptedModel adapted(f.model);
  EXPECT_EQ(adapted.Adapt(teleop::TaskFrames(teleop::TaskKind::kValve, f.objects,
                                             f.objects.valve_angle, 0.0)),
            core::Status::kOk);
  return adapted;
}

TEST(AssistEngine, SharedControlWithThePapersOptionsIsGmrOfThePlainProduct) {
  EngineFixture f("sc");
  AssistOptions o = f.Options("sc");
  o.frame_weighting = hsmm::FrameWeighting::kProduct;
  o.policies[static_cast<std::size_t>(FindPolicy("sc"))] =
      PolicySection("sc", "responsibility: input\n");
  Engine engine(o, f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  const core::Pose X = f.StatePose(1);
  f.Send(X, 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk);
  EXPECT_FALSE(out.fallback);
  // independently: adapt to the task frames of the sensed objects, GMR (Eq. 7) on the command
  hsmm::AdaptedModel adapted = AdaptedToTheObjects(f);
  hsmm::Gmr gmr(adapted);
  hsmm::GmrResult r = gmr.MakeResult();
  ASSERT_EQ(gmr.Step(X.AsVector(), &r), core::Status::kOk);
  EXPECT_LT((out.reference.mu - r.mean).cwiseAbs().maxCoeff(), kSameMath);
  EXPECT_LT((out.reference.Sigma - r.covariance).cwiseAbs().maxCoeff(), kSameMath);
  EXPECT_EQ(out.reference.kind, ReferenceKind::kPose);
}

TEST(AssistEngine, SharedControlByDefaultIsRelevanceWeightedGmrOnTheFiltersBelief) {
  EngineFixture f("sc_default");
  Engine engine(f.Options("sc"), f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  const core::Pose X = f.StatePose(1);
  f.Send(X, 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk);
  // independently: a filter started on the command, its occupancy as GMR's responsibilities,
  // the frames fused with their relevance
  hsmm::AdaptedModel adapted = AdaptedToTheObjects(f);
  hsmm::OccupancyFilter filter(f.model);
  hsmm::FilterInput fin = filter.MakeInput();
  Eigen::VectorXd xi(14);
  ASSERT_EQ(hsmm::AugmentedObservation(f.model, X.AsVector(), 0.0, xi), core::Status::kOk);
  adapted.LogEmission(xi, fin.log_emission);
  ASSERT_TRUE(core::IsUsable(filter.Reset(fin.log_emission)));
  hsmm::GmrOptions g;
  g.weighting = hsmm::FrameWeighting::kRelevance;
  hsmm::Gmr gmr(adapted, g);
  hsmm::GmrResult r = gmr.MakeResult();
  ASSERT_EQ(gmr.Step(X.AsVector(), filter.occupancy(), &r), core::Status::kOk);
  EXPECT_LT((out.reference.mu - r.mean).cwiseAbs().maxCoeff(), kSameMath);
  EXPECT_LT((out.reference.Sigma - r.covariance).cwiseAbs().maxCoeff(), kSameMath);
  // and it is not the paper's reference: the weighting and the responsibilities both matter here
  hsmm::Gmr plain(adapted);
  hsmm::GmrResult p = plain.MakeResult();
  ASSERT_EQ(plain.Step(X.AsVector(), &p), core::Status::kOk);
  EXPECT_GT((out.reference.mu - p.mean).cwiseAbs().maxCoeff(), 1e-6);
}

// AC's plan against the planner run on an independent filter: observing the remote arm
// (`observe: arm`) or, by default, on the durations alone once the filter has started
void ExpectThePlanOfTheFiltersBelief(bool observe_arm) {
  EngineFixture f(observe_arm ? "ac_arm" : "ac");
  AssistOptions o = f.Options("ac");
  o.frame_weighting = hsmm::FrameWeighting::kProduct;  // the planner's plain product
  if (observe_arm) {
    o.policies[static_cast<std::size_t>(FindPolicy("ac"))] = PolicySection("ac", "observe: arm\n");
  }
  Engine engine(o, f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  // independently: a filter on the same observations
  hsmm::AdaptedModel adapted = AdaptedToTheObjects(f);
  hsmm::OccupancyFilter filter(f.model);
  hsmm::FilterInput fin = filter.MakeInput();
  hsmm::FilterOutput fout = filter.MakeOutput();
  Eigen::VectorXd xi(14);
  for (int k = 0; k < 250; ++k) {
    const double t = k * 1e-3;
    f.arm.X_WE = f.StatePose(k < 120 ? 0 : 1);
    ASSERT_EQ(engine.Step(f.Input(t), &out), core::Status::kOk);
    ASSERT_EQ(hsmm::AugmentedObservation(f.model, f.arm.X_WE.AsVector(), 0.0, xi),
              core::Status::kOk);
    adapted.LogEmission(xi, fin.log_emission);
    if (k > 0 && !observe_arm) fin.log_emission.setZero();
    if (k == 0) {
      ASSERT_TRUE(core::IsUsable(filter.Reset(fin.log_emission)));
    } else {
      fin.elapsed_s = 1e-3;
      ASSERT_TRUE(core::IsUsable(filter.Step(fin, &fout)));
    }
  }
  // the first tick planned (activation); the plan after the last re-plan is what the planner
  // gives from the filter at that tick: re-plan once more at a re-plan time to compare
  ASSERT_EQ(out.reference.kind, ReferenceKind::kPlan);
  ASSERT_NE(out.reference.plan, nullptr);
  const double t = 0.5;  // the default re-plan period: this tick re-plans
  f.arm.X_WE = f.StatePose(1);
  ASSERT_EQ(engine.Step(f.Input(t), &out), core::Status::kOk);
  ASSERT_TRUE(out.reference.plan_new);
  ASSERT_EQ(hsmm::AugmentedObservation(f.model, f.arm.X_WE.AsVector(), 0.0, xi), core::Status::kOk);
  adapted.LogEmission(xi, fin.log_emission);
  if (!observe_arm) fin.log_emission.setZero();
  fin.elapsed_s = t - 0.249;
  ASSERT_TRUE(core::IsUsable(filter.Step(fin, &fout)));
  hsmm::Planner planner(adapted, 150);
  hsmm::PlanResult plan = planner.MakeResult();
  ASSERT_TRUE(core::IsUsable(planner.Step(filter, &plan)));
  EXPECT_EQ(out.reference.plan->states, plan.states);
  EXPECT_LT((out.reference.plan->occupancy - plan.occupancy).cwiseAbs().maxCoeff(), kSameMath);
}

TEST(AssistEngine, AutonomousPlanIsTheHsmmPlanFromTheFiltersPrediction) {
  ExpectThePlanOfTheFiltersBelief(false);
}

TEST(AssistEngine, AutonomousPlanObservingTheArmIsTheHsmmPlanFromTheFiltersBelief) {
  ExpectThePlanOfTheFiltersBelief(true);
}

TEST(AssistEngine, UplinkModeRequestSwitchesWithAnEventAndBlends) {
  EngineFixture f("switch");
  AssistOptions o = f.Options("dc");
  o.blend_s = 0.2;
  Engine engine(o, f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  f.Send(f.StatePose(0), 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk);
  EXPECT_EQ(out.mode, FindPolicy("dc"));
  f.Send(f.StatePose(0), 0.01, static_cast<int>(teleop::Mode::kShared));
  ASSERT_EQ(engine.Step(f.Input(0.01), &out), core::Status::kOk);
  EXPECT_EQ(out.mode, FindPolicy("sc"));
  ASSERT_EQ(out.num_events, 1);
  EXPECT_EQ(out.events[0].kind, EngineEvent::Kind::kModeSwitch);
  EXPECT_TRUE(out.events[0].requested);
  EXPECT_EQ(out.events[0].mode, FindPolicy("dc"));
  EXPECT_DOUBLE_EQ(out.blend, 0.0);  // the switch tick is all old mode
  f.rx.fresh = false;
  ASSERT_EQ(engine.Step(f.Input(0.11), &out), core::Status::kOk);
  EXPECT_NEAR(out.blend, 0.5, 1e-12);
  ASSERT_EQ(engine.Step(f.Input(0.25), &out), core::Status::kOk);
  EXPECT_DOUBLE_EQ(out.blend, 1.0);
}

// The uplink carries a registry index: a registered mode beyond the paper's four switches like
// any other; an index that names no registered mode, or a mode the models cannot serve (vfc
// without a phase model), is refused with an event and the mode stays.
TEST(AssistEngine, UplinkRequestIsARegistryIndexTheEngineValidates) {
  EngineFixture f("request_index");
  Engine engine(f.Options("dc"), f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  const int blend = FindPolicy("blend");
  ASSERT_GE(blend, teleop::kNumModes) << "blend is a registered mode beyond teleop::Mode";
  f.Send(f.StatePose(0), 0.0, static_cast<int>(Policies().size()));
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk);
  EXPECT_EQ(out.mode, FindPolicy("dc"));
  ASSERT_EQ(out.num_events, 1);
  EXPECT_EQ(out.events[0].kind, EngineEvent::Kind::kModeRefused);
  EXPECT_EQ(out.events[0].value, static_cast<double>(Policies().size()));
  EXPECT_EQ(out.events[0].mode, -1);
  f.Send(f.StatePose(0), 0.01, FindPolicy("vfc"));
  ASSERT_EQ(engine.Step(f.Input(0.01), &out), core::Status::kOk);
  EXPECT_EQ(out.mode, FindPolicy("dc"));
  ASSERT_EQ(out.num_events, 1);
  EXPECT_EQ(out.events[0].kind, EngineEvent::Kind::kModeRefused);
  EXPECT_EQ(out.events[0].mode, FindPolicy("vfc"));
  f.Send(f.StatePose(0), 0.02, blend);
  ASSERT_EQ(engine.Step(f.Input(0.02), &out), core::Status::kOk);
  EXPECT_EQ(out.mode, blend);
  ASSERT_EQ(out.num_events, 1);
  EXPECT_EQ(out.events[0].kind, EngineEvent::Kind::kModeSwitch);
  EXPECT_TRUE(out.events[0].requested);
  EXPECT_EQ(out.dropped_events, 0);
}

// More than 8 events in one tick: the first 8 are kept, the rest counted, not lost unseen. Nine
// scheduled switches at the same time alternate dc and sc: 9 switch events.
TEST(AssistEngine, EventsBeyondEightPerTickAreCounted) {
  EngineFixture f("dropped");
  AssistOptions o = f.Options("dc");
  for (int k = 0; k < 9; ++k) o.schedule.push_back(ScheduledSwitch{0.05, k % 2 == 0 ? "sc" : "dc"});
  Engine engine(o, f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  f.Send(f.StatePose(0), 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk);
  EXPECT_EQ(out.dropped_events, 0);
  ASSERT_EQ(engine.Step(f.Input(0.05), &out), core::Status::kOk);
  EXPECT_EQ(out.num_events, 8);
  EXPECT_GE(out.dropped_events, 1);
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(out.events[static_cast<std::size_t>(k)].kind, EngineEvent::Kind::kModeSwitch) << k;
  }
  EXPECT_EQ(out.mode, FindPolicy("sc"));  // the ninth switch happened, its event was counted
  f.rx.fresh = false;
  ASSERT_EQ(engine.Step(f.Input(0.06), &out), core::Status::kOk);
  EXPECT_EQ(out.dropped_events, 0) << "the count is per tick";
}

TEST(AssistEngine, ScheduledSwitchHappensOnTheRemoteClock) {
  EngineFixture f("schedule");
  AssistOptions o = f.Options("dc");
  o.schedule = {ScheduledSwitch{0.05, "ac"}};
  Engine engine(o, f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  f.Send(f.StatePose(0), 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.049), &out), core::Status::kOk);
  EXPECT_EQ(out.mode, FindPolicy("dc"));
  ASSERT_EQ(engine.Step(f.Input(0.05), &out), core::Status::kOk);
  EXPECT_EQ(out.mode, FindPolicy("ac"));
  ASSERT_GE(out.num_events, 1);
  EXPECT_EQ(out.events[0].kind, EngineEvent::Kind::kModeSwitch);
  EXPECT_FALSE(out.events[0].requested);
}

TEST(AssistEngine, CommandOutsideTheSupportFallsBackToClampedDirectControl) {
  EngineFixture f("support");
  AssistOptions o = f.Options("sc");
  Engine engine(o, f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  core::Pose far = f.StatePose(0);
  far.p += Eigen::Vector3d(40.0, 0.0, 0.0);  // 40 m away: no state explains it
  f.Send(far, 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk);
  EXPECT_TRUE(out.fallback);
  EXPECT_GT(out.support_distance, o.support_bound);
  ASSERT_EQ(out.num_events, 1);
  EXPECT_EQ(out.events[0].kind, EngineEvent::Kind::kSupportLost);
  EXPECT_DOUBLE_EQ(out.reference.mu(0), o.workspace_max(0));  // clamped to the box
  EXPECT_TRUE(out.reference.V_ff.isZero());
  f.Send(f.StatePose(0), 0.001);
  ASSERT_EQ(engine.Step(f.Input(0.001), &out), core::Status::kOk);
  EXPECT_FALSE(out.fallback);
  ASSERT_EQ(out.num_events, 1);
  EXPECT_EQ(out.events[0].kind, EngineEvent::Kind::kSupportRegained);
}

TEST(AssistEngine, SupportDistanceIsTheSupportCheckersOnTheCommand) {
  EngineFixture f("distance");
  Engine engine(f.Options("sc"), f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  core::Pose X = f.StatePose(2);
  X.p.x() += 0.05;
  f.Send(X, 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk);
  hsmm::SupportChecker checker(*engine.task(0).adapted);
  hsmm::SupportCheck check;
  ASSERT_EQ(checker.Step(X.AsVector(), &check), core::Status::kOk);
  EXPECT_DOUBLE_EQ(out.support_distance, check.min_mahalanobis);
}

TEST(AssistEngine, ModesTheModelsCannotServeAreConfigErrors) {
  EngineFixture f("errors");
  AssistOptions o = f.Options("vfc");  // no phase model given
  try {
    Engine engine(o, f.setup, "trial.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("assistance.mode"), std::string::npos) << e.what();
  }
  o = f.Options("sc");
  o.models.clear();
  EXPECT_THROW(Engine(o, f.setup, "trial.yaml"), core::ConfigError);
  o = f.Options("dc");
  o.models[0].task = teleop::TaskKind::kTarget;  // one frame expected, the model has two
  EXPECT_THROW(Engine(o, f.setup, "trial.yaml"), core::ConfigError);
}

TEST(AssistPoseMath, PoseTimesItsInverseIsTheIdentity) {
  core::Pose X;
  X.p = Eigen::Vector3d(0.1, -0.2, 0.3);
  X.q = core::Quat4(0.8, 0.1, -0.5, 0.3).normalized();
  const Vector7d identity = PoseTimes(X, PoseInverse(X));
  EXPECT_LT(identity.head<3>().norm(), 1e-15);
  EXPECT_NEAR(std::abs(identity(3)), 1.0, 1e-15);
  EXPECT_TRUE(IsIdentity(core::Pose{}));
  EXPECT_FALSE(IsIdentity(X));
}

TEST(RemoteController, BlendStartsAtTheOldModesAccelerationAndEndsAtTheNew) {
  EngineFixture f("blend");
  RemoteController controller;
  RemoteControllerOptions options;
  controller.Reset(options);
  EngineOutput engine;
  engine.reference.mu << 0.1, 0.0, 0.0, 1, 0, 0, 0;
  engine.previous.mu << -0.1, 0.0, 0.0, 1, 0, 0, 0;
  f.arm.X_WE = core::Pose{};
  RemoteControllerOutput a_new, a_old, mixed;
  engine.blend = 1.0;
  ASSERT_EQ(controller.Step(engine, f.arm, &a_new), core::Status::kOk);
  std::swap(engine.reference, engine.previous);
  ASSERT_EQ(controller.Step(engine, f.arm, &a_old), core::Status::kOk);
  std::swap(engine.reference, engine.previous);
  engine.blend = 0.0;
  ASSERT_EQ(controller.Step(engine, f.arm, &mixed), core::Status::kOk);
  EXPECT_LT((mixed.a_d - a_old.a_d).norm(), 1e-12);
  engine.blend = 0.5;  // smoothstep(0.5) = 0.5
  ASSERT_EQ(controller.Step(engine, f.arm, &mixed), core::Status::kOk);
  EXPECT_LT((mixed.a_d - 0.5 * (a_old.a_d + a_new.a_d)).norm(), 1e-12);
  EXPECT_GT((a_new.a_d - a_old.a_d).norm(), 1.0);  // the two references really differ
}

TEST(RemoteController, AccelerationBoundScalesEachPartAndKeepsItsDirection) {
  EngineFixture f("bound");
  RemoteController free, bounded;
  RemoteControllerOptions options;
  free.Reset(options);
  options.max_linear_acceleration = 0.5;
  options.max_angular_acceleration = 0.2;
  bounded.Reset(options);
  // a one-step plan far from the arm, turned
  hsmm::PlanResult plan;
  plan.means.resize(1, 7);
  plan.means.row(0) << 0.3, -0.2, 0.1, std::cos(0.4), std::sin(0.4), 0, 0;
  plan.covariances = {Eigen::MatrixXd::Identity(7, 7) * 1e-4};
  plan.dt_s = 0.1;
  EngineOutput engine;
  engine.reference.kind = ReferenceKind::kPlan;
  engine.reference.plan = &plan;
  engine.reference.plan_new = true;
  f.arm.X_WE = core::Pose{};
  RemoteControllerOutput a, b;
  ASSERT_EQ(free.Step(engine, f.arm, &a), core::Status::kOk);
  ASSERT_EQ(bounded.Step(engine, f.arm, &b), core::Status::kOk);
  ASSERT_GT(a.a_d.head<3>().norm(), 0.5);
  ASSERT_GT(a.a_d.tail<3>().norm(), 0.2);
  EXPECT_TRUE(b.limited);
  EXPECT_NEAR(b.a_d.head<3>().norm(), 0.5, 1e-12);
  EXPECT_NEAR(b.a_d.tail<3>().norm(), 0.2, 1e-12);
  EXPECT_NEAR(b.a_d.head<3>().normalized().dot(a.a_d.head<3>().normalized()), 1.0, 1e-12);
  EXPECT_NEAR(b.a_d.tail<3>().normalized().dot(a.a_d.tail<3>().normalized()), 1.0, 1e-12);
  // the operator's own pose is not bounded
  EngineOutput pose;
  pose.reference.mu = plan.means.row(0).transpose();
  pose.reference.bounded = false;
  ASSERT_EQ(bounded.Step(pose, f.arm, &b), core::Status::kOk);
  EXPECT_FALSE(b.limited);
  EXPECT_GT(b.a_d.head<3>().norm(), 0.5);
}

// ---- moving task frames and honest limits -------------------------------------------------------

namespace moving {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// the fixture's engine on a 3-frame model named as the valve task's frames (handle_initial,
// handle, open), the handle at the sensed pose at θ0 = the fixture's angle
void UseValveFrames(EngineFixture* f) {
  std::mt19937 rng(11);
  f->model = hsmm::test::RandomModel(4, 3, 7, rng);
  f->model.s_max = 30;
  f->model.dt = 0.1;
  for (int i = 0; i < 4; ++i) {
    f->model.duration_mean(i) = 8.0;
    f->model.duration_std(i) = 2.0;
  }
  f->model.frames = {hsmm::FrameInfo{"handle_initial", false, true},
                     hsmm::FrameInfo{"handle", true, true}, hsmm::FrameInfo{"open", false, true}};
  hsmm::SaveModel(f->file, f->model);
  f->setup.open_angle_rad = 0.0;
}

// the frame's position in an adapted model (b = [0; p; 0], task_frame.hpp)
Eigen::Vector3d FramePosition(const hsmm::AdaptedModel& a, int j) {
  return a.frame(j).b.segment<3>(7);
}

}  // namespace moving

TEST(AssistEngine, TheMovingHandleFrameFollowsTheSensedHandleAtTheModelsRate) {
  EngineFixture f("moving");
  moving::UseValveFrames(&f);
  Engine engine(f.Options("sc"), f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  const double theta0 = f.objects.valve_angle;
  const core::Pose X_handle0 = f.objects.X_handle;
  f.Send(f.StatePose(0), 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk);
  const hsmm::AdaptedModel& adapted = *engine.task(0).adapted;
  // the valve turns by 20°/s for 0.5 s, sensed every 1 ms tick
  const std::uint64_t before = adapted.generation();
  double last_adapted_angle = theta0;
  std::uint64_t seen = before;
  for (int k = 1; k <= 500; ++k) {
    const double t = k * 1e-3;
    const double theta = theta0 - 20.0 * moving::kDeg * t;
    f.objects.valve_angle = theta;
    f.objects.X_handle = teleop::RotateAboutValveAxis(f.objects.X_valve, X_handle0, theta - theta0);
    ASSERT_EQ(engine.Step(f.Input(t), &out), core::Status::kOk);
    if (adapted.generation() != seen) {
      seen = adapted.generation();
      last_adapted_angle = theta;
      // the moving frame is the sensed handle; the static ones where the direct formulas put them:
      // the handle rotated back to θ0 (its initial pose) and on to the open angle
      EXPECT_LT((moving::FramePosition(adapted, 1) - f.objects.X_handle.p).norm(), 1e-12);
      EXPECT_LT((moving::FramePosition(adapted, 0) - X_handle0.p).norm(), 1e-12);
      const core::Pose X_open = teleop::RotateAboutValveAxis(f.objects.X_valve, X_handle0,
                                                             f.setup.open_angle_rad - theta0);
      EXPECT_LT((moving::FramePosition(adapted, 2) - X_open.p).norm(), 1e-12);
    }
  }
  // at most once per model step Δt = 0.1 s over 0.5 s (and at least every Δt while it turns)
  const std::uint64_t adaptations = seen - before;
  EXPECT_GE(adaptations, 4u);
  EXPECT_LE(adaptations, 5u);
  EXPECT_LT(std::abs(f.objects.valve_angle - last_adapted_angle), 0.1 * 20.0 * moving::kDeg + 1e-9);
}

TEST(AssistEngine, AModelStateOutOfReachIsAnEventAndDirectControl) {
  EngineFixture f("reach");
  EngineSetup setup = f.setup;
  // a reach oracle: anything farther than 0.5 m from the origin stays that far beyond it
  setup.reach_residual = [](const core::Pose& X) { return std::max(0.0, X.p.norm() - 0.5); };
  Engine engine(f.Options("sc"), setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  f.Send(f.StatePose(1), 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk);
  // independently: the farthest adapted state output beyond the oracle's reach
  hsmm::AdaptedModel adapted = AdaptedToTheObjects(f);
  double worst = 0.0;
  int state = -1;
  for (int i = 0; i < f.model.num_states; ++i) {
    const double r = std::max(0.0, adapted.mean(i).segment<3>(7).norm() - 0.5);
    if (r > worst) {
      worst = r;
      state = i;
    }
  }
  ASSERT_GT(worst, 0.01) << "the fixture's states must lie beyond the oracle's reach";
  ASSERT_EQ(out.num_events, 1);
  EXPECT_EQ(out.events[0].kind, EngineEvent::Kind::kBeyondReach);
  EXPECT_NEAR(out.events[0].value, worst, 1e-9);
  EXPECT_EQ(out.events[0].mode, state);
  EXPECT_TRUE(out.fallback);
  // direct control's reference, as a direct-control engine gives it
  Engine direct(f.Options("dc"), setup, "trial.yaml");
  EngineOutput dc = direct.MakeOutput();
  ASSERT_EQ(direct.Step(f.Input(0.0), &dc), core::Status::kOk);
  EXPECT_LT((out.reference.mu - dc.reference.mu).cwiseAbs().maxCoeff(), 1e-12);
  // the same engine with the limits off follows the model
  AssistOptions off = f.Options("sc");
  off.limits.enabled = false;
  Engine unlimited(off, setup, "trial.yaml");
  EngineOutput o2 = unlimited.MakeOutput();
  ASSERT_EQ(unlimited.Step(f.Input(0.0), &o2), core::Status::kOk);
  EXPECT_FALSE(o2.fallback);
  EXPECT_EQ(o2.num_events, 0);
}

TEST(AssistEngine, AnArmHeldShortOfTheReferenceStallsIntoDirectControl) {
  EngineFixture f("stall");
  Engine engine(f.Options("sc"), f.setup, "trial.yaml");
  EngineOutput out = engine.MakeOutput();
  // the command at state 1, the arm held 10 cm from wherever the reference is
  const core::Pose X = f.StatePose(1);
  f.Send(X, 0.0);
  ASSERT_EQ(engine.Step(f.Input(0.0), &out), core::Status::kOk);
  ASSERT_FALSE(out.fallback);
  f.arm.X_WE = X;
  f.arm.X_WE.p = out.reference.mu.head<3>() + Eigen::Vector3d(0.1, 0.0, 0.0);
  double stalled_at = -1.0, gap = 0.0;
  for (int k = 1; k <= 3000 && stalled_at < 0; ++k) {
    const double t = k * 1e-3;
    f.rx.fresh = false;
    ASSERT_EQ(engine.Step(f.Input(t), &out), core::Status::kOk);
    for (int e = 0; e < out.num_events; ++e) {
      if (out.events[static_cast<std::size_t>(e)].kind == EngineEvent::Kind::kStalled) {
        stalled_at = t;
        gap = out.events[static_cast<std::size_t>(e)].value;
      }
    }
  }
  // after the window (2 s by default) from the first tick the gap was open, at that gap
  EXPECT_NEAR(stalled_at, 0.001 + AssistOptions{}.limits.stall_window_s, 2e-3);
  EXPECT_NEAR(gap, 0.1, 0.02);  // the reference moves a little with the filter's belief
  EXPECT_TRUE(out.fallback);
  // it stays in direct control (the command), and a mode switch gives the mode a new chance
  ASSERT_EQ(engine.Step(f.Input(3.1), &out), core::Status::kOk);
  EXPECT_TRUE(out.fallback);
  f.Send(X, 3.2, static_cast<int>(teleop::Mode::kDirect));
  ASSERT_EQ(engine.Step(f.Input(3.2), &out), core::Status::kOk);
  f.Send(X, 3.3, static_cast<int>(teleop::Mode::kShared));
  ASSERT_EQ(engine.Step(f.Input(3.3), &out), core::Status::kOk);
  EXPECT_FALSE(out.fallback);
}

}  // namespace
}  // namespace teleassist::assist
