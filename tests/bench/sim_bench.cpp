// Steps per second of the composed workcell (robot::ComposeWorkcell on the project's files): bare
// mj_step against both arms held by gravity compensation through sim::Arm (sim::Step1, Arm::Read,
// WriteTorques, sim::Step2: the controller sees the current state, no extra mj_forward), and bare
// mj_step of the workcell against its full-contact model and against the same scene with collision
// detection disabled.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "teleassist/core/arm_state.hpp"
#include "teleassist/robot/workcell.hpp"
#include "teleassist/sim/arm.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::sim {
namespace {

struct Scene {
  Model model;
  std::string label;
};

Scene LoadScene(bool all_contacts = false, bool arm_contacts = false) {
  robot::ComposeOptions options = robot::ComposeOptions::Defaults(TELEASSIST_SOURCE_DIR);
  options.all_contacts = all_contacts;
  options.arm_contacts = arm_contacts;
  return {Model::FromString(robot::ComposeWorkcell(options), "workcell_composed.xml"),
          all_contacts   ? "composed workcell, full-contact model"
          : arm_contacts ? "composed workcell, with arm-arm pairs"
                         : "composed workcell"};
}

// reset to a start pose away from the limits (BAXTER.md), both arms, with ctrl set to the
// gravity torques of that pose (so that the bare loop also holds the arms, approximately, and
// both loops do the same constraint work)
void StartPose(const mjModel* m, mjData* d, const Arm& master, const Arm& remote) {
  mj_resetData(m, d);
  Eigen::VectorXd q_remote(7), q_master(7);
  q_remote << 0.403, -0.636, 0.114, 1.432, 0.735, 1.205, -0.269;
  q_master << -0.403, -0.636, -0.114, 1.432, -0.735, 1.205, 0.269;
  remote.SetPositions(m, d, q_remote);
  master.SetPositions(m, d, q_master);
  Forward(m, d);
  Eigen::VectorXd tau(7);
  for (const Arm* arm : {&master, &remote}) {
    for (int i = 0; i < 7; ++i) tau(i) = d->qfrc_bias[arm->dof_ids()[i]];
    arm->WriteTorques(d, tau);
  }
}

// gravity compensation of both arms from the current state's quantities
inline void HoldAndStep(const mjModel* m, mjData* d, const Arm& master, const Arm& remote,
                        core::ArmState* a, core::ArmState* b) {
  Step1(m, d);
  master.Read(m, d, a);
  remote.Read(m, d, b);
  master.WriteTorques(d, a->bias);
  remote.WriteTorques(d, b->bias);
  Step2(m, d);
}

void BM_BareStep(benchmark::State& state) {
  Scene scene = LoadScene();
  const mjModel* m = scene.model.get();
  Data data(scene.model);
  const Arm master(m, "master_", "master_ee"), remote(m, "remote_", "remote_tool_tip");
  StartPose(m, data.get(), master, remote);
  for (auto _ : state) {
    mj_step(m, data.get());
    if (data.get()->time > 2.0) StartPose(m, data.get(), master, remote);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(scene.label);
}

void BM_GravityCompensatedStep(benchmark::State& state) {
  Scene scene = LoadScene();
  const mjModel* m = scene.model.get();
  Data data(scene.model);
  const Arm master(m, "master_", "master_ee"), remote(m, "remote_", "remote_tool_tip");
  core::ArmState a, b;
  a.Resize(7);
  b.Resize(7);
  StartPose(m, data.get(), master, remote);
  for (auto _ : state) {
    HoldAndStep(m, data.get(), master, remote, &a, &b);
    if (data.get()->time > 2.0) StartPose(m, data.get(), master, remote);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(scene.label);
}

// both loops in one run, interleaved in blocks of 2 s from the start pose: their step rates and
// the time ratio as counters
void BM_HeldOverBareRatio(benchmark::State& state) {
  constexpr int kBlock = 2000;
  Scene scene = LoadScene();
  const mjModel* m = scene.model.get();
  Data bare(scene.model), held(scene.model);
  const Arm master(m, "master_", "master_ee"), remote(m, "remote_", "remote_tool_tip");
  core::ArmState a, b;
  a.Resize(7);
  b.Resize(7);
  double bare_s = 0.0, held_s = 0.0;
  for (auto _ : state) {
    StartPose(m, bare.get(), master, remote);
    StartPose(m, held.get(), master, remote);
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kBlock; ++i) mj_step(m, bare.get());
    const auto t1 = std::chrono::steady_clock::now();
    for (int i = 0; i < kBlock; ++i) HoldAndStep(m, held.get(), master, remote, &a, &b);
    const auto t2 = std::chrono::steady_clock::now();
    bare_s += std::chrono::duration<double>(t1 - t0).count();
    held_s += std::chrono::duration<double>(t2 - t1).count();
  }
  const double steps = static_cast<double>(state.iterations()) * kBlock;
  state.counters["bare_steps_per_s"] = steps / bare_s;
  state.counters["held_steps_per_s"] = steps / held_s;
  state.counters["held_over_bare_time"] = held_s / bare_s;
}

// What collision detection costs. Variants of the workcell, all from the same start:
//   0  the composed workcell (only the task's contact pairs, robot/workcell.hpp)
//   1  the full-contact model (ComposeOptions::all_contacts: broadphase over every geom, the
//      contype/conaffinity bits and exclusions), i.e. the workcell before the task pairs
//   2  the task pairs plus the arm-arm pairs (ComposeOptions::arm_contacts)
//   3  variant 0 with contacts disabled (mjDSBL_CONTACT: no collision detection at all), the limit
//      any choice of pairs can reach
// BM_BareStepOf/<variant> steps one of them (for callgrind: Ir of mj_step per call);
// BM_ContactCostRatios steps all of them in interleaved 2 s blocks in one run and reports each
// one's time over the limit's.
constexpr int kVariants = 4;

Scene LoadVariant(int variant) {
  switch (variant) {
    case 1:
      return LoadScene(true);
    case 2:
      return LoadScene(false, true);
    case 3: {
      Scene scene = LoadScene();
      scene.model.get_mutable()->opt.disableflags |= mjDSBL_CONTACT;
      scene.label = "composed workcell, contacts disabled";
      return scene;
    }
    default:
      return LoadScene();
  }
}

void BM_BareStepOf(benchmark::State& state) {
  Scene scene = LoadVariant(static_cast<int>(state.range(0)));
  const mjModel* m = scene.model.get();
  Data data(scene.model);
  const Arm master(m, "master_", "master_ee"), remote(m, "remote_", "remote_tool_tip");
  StartPose(m, data.get(), master, remote);
  for (auto _ : state) {
    mj_step(m, data.get());
    if (data.get()->time > 2.0) StartPose(m, data.get(), master, remote);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(scene.label);
}

void BM_ContactCostRatios(benchmark::State& state) {
  constexpr int kBlock = 2000;
  std::vector<Scene> scenes;
  std::vector<Data> data;
  const char* const names[kVariants] = {"task_pairs", "full_contact", "with_arm_pairs",
                                        "no_contact"};
  for (int v = 0; v < kVariants; ++v) scenes.push_back(LoadVariant(v));
  for (const Scene& scene : scenes) data.emplace_back(scene.model);
  std::vector<double> seconds(scenes.size(), 0.0);
  std::vector<long> contacts(scenes.size(), 0);
  for (auto _ : state) {
    for (std::size_t v = 0; v < scenes.size(); ++v) {
      const mjModel* m = scenes[v].model.get();
      mjData* d = data[v].get();
      const Arm master(m, "master_", "master_ee"), remote(m, "remote_", "remote_tool_tip");
      StartPose(m, d, master, remote);
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < kBlock; ++i) {
        mj_step(m, d);
        contacts[v] += d->ncon;
      }
      seconds[v] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
  const double steps = static_cast<double>(state.iterations()) * kBlock;
  for (std::size_t v = 0; v < scenes.size(); ++v) {
    const std::string name = names[v];
    state.counters[name + "_steps_per_s"] = steps / seconds[v];
    state.counters[name + "_over_no_contact"] = seconds[v] / seconds[3];
    state.counters[name + "_contacts_per_step"] = static_cast<double>(contacts[v]) / steps;
  }
  state.counters["full_contact_over_task_pairs"] = seconds[1] / seconds[0];
}

BENCHMARK(BM_BareStep);
BENCHMARK(BM_GravityCompensatedStep);
BENCHMARK(BM_HeldOverBareRatio)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BareStepOf)->DenseRange(0, kVariants - 1);
BENCHMARK(BM_ContactCostRatios)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace teleassist::sim

BENCHMARK_MAIN();
