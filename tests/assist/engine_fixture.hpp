#pragma once
// A small valve-task engine for the assist tests: a random pose-input TP-HSMM (two frames, as
// the valve task) saved to a temporary model file, task objects and a remote arm state near the
// model's states, and uplink packets.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "../hsmm/random_model.hpp"
#include "teleassist/assist/engine.hpp"
#include "teleassist/hsmm/model_file.hpp"

namespace teleassist::assist::test {

struct EngineFixture {
  hsmm::TpHsmm model;
  std::filesystem::path file;
  hsmm::TpHsmm phase_model;  ///< a random phase-input model (D_in = 1) of the same task
  std::filesystem::path phase_file;
  teleop::TaskObjects objects;
  core::ArmState arm;
  delay::Received<teleop::UplinkPacket> rx;
  EngineSetup setup;

  explicit EngineFixture(const std::string& name, int states = 4) {
    std::mt19937 rng(7);
    model = hsmm::test::RandomModel(states, 2, 7, rng);
    model.s_max = 30;
    model.dt = 0.1;
    for (int i = 0; i < states; ++i) {
      model.duration_mean(i) = 8.0;
      model.duration_std(i) = 2.0;
    }
    file = std::filesystem::temp_directory_path() / ("teleassist_assist_" + name + ".json");
    hsmm::SaveModel(file, model);
    phase_model = hsmm::test::RandomModel(3, 2, 1, rng);
    phase_model.dt = 0.1;
    phase_file =
        std::filesystem::temp_directory_path() / ("teleassist_assist_" + name + "_phase.json");
    hsmm::SaveModel(phase_file, phase_model);
    objects.valve_angle = 1.2;
    objects.X_valve.p = Eigen::Vector3d(0.1, -0.2, 0.3);
    objects.X_valve.q = core::Quat4(0.9, 0.1, 0.3, -0.2).normalized();
    objects.X_handle.p = Eigen::Vector3d(0.2, -0.1, 0.25);
    objects.X_handle.q = core::Quat4(0.7, 0.2, -0.4, 0.1).normalized();
    objects.X_target.p = Eigen::Vector3d(0.5, 0.0, 0.0);
    arm.Resize(7);
    arm.X_WE = core::Pose::FromVector(model.mu[0][0].head<7>());
    setup.control_dt = 1e-3;
    setup.task = teleop::TaskKind::kValve;
  }
  ~EngineFixture() {
    std::filesystem::remove(file);
    std::filesystem::remove(phase_file);
  }

  /// `phase`: the task has the phase model too (every registered mode can run).
  AssistOptions Options(const std::string& mode, bool phase = false) const {
    AssistOptions o = AssistOptions::Defaults();
    o.mode = mode;
    o.models = {TaskModelFiles{teleop::TaskKind::kValve, file,
                               phase ? phase_file : std::filesystem::path{}}};
    return o;
  }

  // a fresh packet with the operator at pose X
  void Send(const core::Pose& X, double t, int mode_request = -1) {
    rx.has_packet = true;
    rx.fresh = true;
    rx.age_s = 0.0;
    rx.send_time = t;
    rx.packet.send_time = t;
    rx.packet.X_cmd = X;
    rx.packet.mode_request = mode_request;
  }

  EngineInput Input(double t) {
    EngineInput in;
    in.time = t;
    in.uplink = &rx;
    in.arm = &arm;
    in.objects = &objects;
    arm.time = t;
    return in;
  }

  // a pose of the input part of state i (the model's own data region)
  core::Pose StatePose(int i) const {
    return core::Pose::FromVector(model.mu[0][static_cast<std::size_t>(i)].head<7>());
  }
};

}  // namespace teleassist::assist::test
