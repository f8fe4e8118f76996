// Steps per second of the two-arm scene: bare mj_step against both arms held by gravity
// compensation through sim::Arm (Read + WriteTorques + sim::Step). Uses
// scenes/workcell_composed.xml when it exists, otherwise an inline two-arm Baxter-like scene.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "teleassist/core/arm_state.hpp"
#include "teleassist/sim/arm.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::sim {
namespace {

// one Baxter-like arm (BAXTER.md joint origins and link masses, diagonal inertias) under `prefix`
std::string ArmXml(const std::string& prefix, const std::string& mount_pos,
                   const std::string& mount_quat) {
  struct Link {
    const char* joint;
    const char* pos;
    const char* quat;
    double mass;
    double lo, hi, effort;
  };
  const Link links[] = {
      {"s0", "0.055695 0 0.011038", "1 0 0 0", 5.70044, -1.70168, 1.70168, 50},
      {"s1", "0.069 0 0.27035", "0.707107 -0.707107 0 0", 3.22698, -2.147, 1.047, 100},
      {"e0", "0.102 0 0", "0.5 0.5 0.5 0.5", 4.31272, -3.05418, 3.05418, 50},
      {"e1", "0.069 0 0.26242", "0.5 -0.5 -0.5 -0.5", 2.07206, -0.05, 2.618, 50},
      {"w0", "0.10359 0 0", "0.5 0.5 0.5 0.5", 2.24665, -3.059, 3.059, 15},
      {"w1", "0.01 0 0.2707", "0.5 -0.5 -0.5 -0.5", 1.60979, -1.5708, 2.094, 15},
      {"w2", "0.115975 0 0", "0.5 0.5 0.5 0.5", 0.35093, -3.059, 3.059, 15},
  };
  std::string body = "<body name=\"" + prefix + "arm_mount\" pos=\"" + mount_pos + "\" quat=\"" +
                     mount_quat + "\">\n";
  std::string close = "</body>\n";
  std::string actuators;
  for (const Link& link : links) {
    const std::string name = prefix + link.joint;
    body += "<body name=\"" + name + "_link\" pos=\"" + link.pos + "\" quat=\"" + link.quat +
            "\"><joint name=\"" + name + "\" axis=\"0 0 1\" limited=\"true\" range=\"" +
            std::to_string(link.lo) + " " + std::to_string(link.hi) +
            "\" damping=\"0.7\" armature=\"0.01\"/><geom type=\"cylinder\" size=\"0.05 0.08\" "
            "mass=\"" +
            std::to_string(link.mass) + "\"/>\n";
    close += "</body>\n";
    actuators += "<motor name=\"" + name + "\" joint=\"" + name +
                 "\" ctrllimited=\"true\" ctrlrange=\"" + std::to_string(-link.effort) + " " +
                 std::to_string(link.effort) + "\"/>\n";
  }
  body += "<site name=\"" + prefix + "ee\" pos=\"0 0 0.11355\"/>\n";
  return body + close + "<!--actuators " + actuators + "-->";
}

std::string TwoArmScene() {
  std::string master = ArmXml("master_", "0.024645 0.219645 1.118588", "0.923879 0 0 0.382684");
  std::string remote = ArmXml("remote_", "0.024645 -0.219645 1.118588", "0.923879 0 0 -0.382684");
  auto split = [](std::string* xml) {
    const std::size_t at = xml->find("<!--actuators ");
    std::string actuators = xml->substr(at + 14, xml->size() - at - 14 - 3);
    xml->resize(at);
    return actuators;
  };
  const std::string master_actuators = split(&master);
  const std::string remote_actuators = split(&remote);
  return "<mujoco model=\"two_arms\"><compiler angle=\"radian\"/><option timestep=\"0.001\"/>"
         "<default><geom contype=\"0\" conaffinity=\"0\"/></default><worldbody>" +
         master + remote + "</worldbody><actuator>" + master_actuators + remote_actuators +
         "</actuator></mujoco>";
}

struct Scene {
  Model model;
  std::string label;
};

Scene LoadScene() {
  const std::filesystem::path composed =
      std::filesystem::path(TELEASSIST_SOURCE_DIR) / "scenes" / "workcell_composed.xml";
  if (std::filesystem::exists(composed)) return {Model::FromFile(composed), composed.string()};
  return {Model::FromString(TwoArmScene(), "two_arms_inline.xml"), "inline two 7-DoF arms"};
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

// gravity compensation of both arms from the quantities of the last step (one step of lag,
// as a controller running at the simulation rate has)
inline void HoldAndStep(const mjModel* m, mjData* d, const Arm& master, const Arm& remote,
                        core::ArmState* a, core::ArmState* b) {
  master.Read(m, d, a);
  remote.Read(m, d, b);
  master.WriteTorques(d, a->bias);
  remote.WriteTorques(d, b->bias);
  Step(m, d, 1);
}

void BM_BareStep(benchmark::State& state) {
  Scene scene = LoadScene();
  const mjModel* m = scene.model.get();
  Data data(scene.model);
  const Arm master(m, "master_", "master_ee"), remote(m, "remote_", "remote_ee");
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
  const Arm master(m, "master_", "master_ee"), remote(m, "remote_", "remote_ee");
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

// the same with sim::Forward before reading (exact current-state quantities, twice the dynamics)
void BM_GravityCompensatedStepWithForward(benchmark::State& state) {
  Scene scene = LoadScene();
  const mjModel* m = scene.model.get();
  Data data(scene.model);
  const Arm master(m, "master_", "master_ee"), remote(m, "remote_", "remote_ee");
  core::ArmState a, b;
  a.Resize(7);
  b.Resize(7);
  StartPose(m, data.get(), master, remote);
  for (auto _ : state) {
    Forward(m, data.get());
    HoldAndStep(m, data.get(), master, remote, &a, &b);
    if (data.get()->time > 2.0) StartPose(m, data.get(), master, remote);
  }
  state.SetItemsProcessed(state.iterations());
}

// both loops in one run, interleaved in blocks of 2 s from the start pose: their step rates and
// the time ratio as counters
void BM_HeldOverBareRatio(benchmark::State& state) {
  constexpr int kBlock = 2000;
  Scene scene = LoadScene();
  const mjModel* m = scene.model.get();
  Data bare(scene.model), held(scene.model);
  const Arm master(m, "master_", "master_ee"), remote(m, "remote_", "remote_ee");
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

BENCHMARK(BM_BareStep);
BENCHMARK(BM_GravityCompensatedStep);
BENCHMARK(BM_GravityCompensatedStepWithForward);
BENCHMARK(BM_HeldOverBareRatio)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace teleassist::sim

BENCHMARK_MAIN();
