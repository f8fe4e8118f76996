#include "trial_log.hpp"

#include <mujoco/mujoco.h>

#include <cstdint>
#include <nlohmann/json.hpp>

#include "teleassist/core/csv.hpp"
#include "teleassist/core/hash.hpp"
#include "teleassist/sim/arm.hpp"

#ifndef TELEASSIST_VERSION
#define TELEASSIST_VERSION "unknown"
#endif
#ifndef TELEASSIST_GIT_COMMIT
#define TELEASSIST_GIT_COMMIT ""
#endif

namespace teleassist::experiments::internal {
namespace {

void AddPose(std::vector<std::string>* columns, const std::string& prefix) {
  for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz"}) columns->push_back(prefix + c);
}

void AddJoints(std::vector<std::string>* columns, const std::string& prefix,
               const std::string& suffix) {
  for (const std::string& joint : sim::Arm::BaxterJoints())
    columns->push_back(prefix + joint + suffix);
}

int PutPose(Eigen::VectorXd* row, int at, const core::Pose& X) {
  row->segment<3>(at) = X.p;
  row->segment<4>(at + 3) = X.q;
  return at + 7;
}

int PutVector(Eigen::VectorXd* row, int at, const Eigen::VectorXd& v) {
  row->segment(at, v.size()) = v;
  return at + static_cast<int>(v.size());
}

nlohmann::ordered_json ChannelJson(const delay::ChannelStats& s) {
  nlohmann::ordered_json j;
  j["sent"] = s.sent;
  j["delivered"] = s.delivered;
  j["lost"] = s.lost;
  j["reordered"] = s.reordered;
  j["in_flight"] = s.in_flight;
  j["mean_age_s"] = s.mean_age_s();
  j["max_age_s"] = s.age_max_s;
  return j;
}

}  // namespace

std::vector<std::string> TrajectoryColumns(int states, int tasks) {
  std::vector<std::string> c = {"t", "mode", "phase", "gripper", "grasped", "success"};
  AddPose(&c, "cmd_");
  AddPose(&c, "sent_");
  AddPose(&c, "recv_");
  c.push_back("uplink_age");
  c.push_back("downlink_age");
  AddPose(&c, "ref_");
  AddPose(&c, "ee_");
  for (const char* arm : {"master_", "remote_"}) {
    AddJoints(&c, arm, "_q");
    AddJoints(&c, arm, "_qd");
    AddJoints(&c, arm, "_tau");
  }
  c.push_back("valve_angle");
  c.push_back("contacts");
  for (const char* e :
       {"task", "state", "fallback", "support_distance", "vf_phase", "alpha", "ref_std_m"}) {
    c.push_back(e);
  }
  for (int i = 0; i < states; ++i) c.push_back("p_state_" + std::to_string(i));
  if (tasks > 1) {
    for (int m = 0; m < tasks; ++m) c.push_back("p_task_" + std::to_string(m));
  }
  return c;
}

TrialLog::TrialLog(const std::filesystem::path& out_dir, int states, int tasks)
    : trajectory_(out_dir / "trajectory.csv"),
      events_(out_dir / "events.csv"),
      states_(states),
      tasks_(tasks > 1 ? tasks : 0) {
  const std::vector<std::string> columns = TrajectoryColumns(states, tasks);
  core::WriteCsvHeader(trajectory_.stream(), columns);
  events_.stream() << "t,event,value,detail\n";
  row_.resize(static_cast<Eigen::Index>(columns.size()));
}

void TrialLog::Row(const TrajectoryRow& r) {
  int at = 0;
  row_(at++) = r.t;
  row_(at++) = r.mode;
  row_(at++) = r.phase;
  row_(at++) = r.gripper ? 1 : 0;
  row_(at++) = r.grasped ? 1 : 0;
  row_(at++) = r.success ? 1 : 0;
  at = PutPose(&row_, at, r.cmd);
  at = PutPose(&row_, at, r.sent);
  at = PutPose(&row_, at, r.received);
  row_(at++) = r.uplink_age_s;
  row_(at++) = r.downlink_age_s;
  at = PutPose(&row_, at, r.ref);
  at = PutPose(&row_, at, r.ee);
  for (const Eigen::VectorXd* v :
       {&r.master_q, &r.master_qd, &r.master_tau, &r.remote_q, &r.remote_qd, &r.remote_tau}) {
    at = PutVector(&row_, at, *v);
  }
  row_(at++) = r.valve_angle;
  row_(at++) = r.contacts;
  row_(at++) = r.task;
  row_(at++) = r.state;
  row_(at++) = r.fallback ? 1 : 0;
  row_(at++) = r.support_distance;
  row_(at++) = r.vf_phase;
  row_(at++) = r.alpha;
  row_(at++) = r.ref_std_m;
  if (states_ > 0) {
    if (r.occupancy != nullptr && r.occupancy->size() == states_) {
      row_.segment(at, states_) = *r.occupancy;
    } else {
      row_.segment(at, states_).setZero();
    }
    at += states_;
  }
  if (tasks_ > 0) {
    if (r.task_probability != nullptr && r.task_probability->size() == tasks_) {
      row_.segment(at, tasks_) = *r.task_probability;
    } else {
      row_.segment(at, tasks_).setZero();
    }
    at += tasks_;
  }
  core::WriteCsvRow(trajectory_.stream(), row_);
}

void TrialLog::Event(double t, const std::string& event, double value, const std::string& detail) {
  events_.stream() << core::FormatNumber(t) << ',' << event << ',' << core::FormatNumber(value)
                   << ',' << detail << '\n';
}

void TrialLog::Commit() {
  trajectory_.Commit();
  events_.Commit();
}

std::string MetricsJson(const TrialOptions& options, const TrialResult& r) {
  nlohmann::ordered_json m;
  m["trial"] = options.name;
  m["task"] = std::string(teleop::TaskName(options.task));
  m["mode"] = options.assistance.mode;
  m["complete"] = r.complete;
  if (!r.complete) m["divergence"] = r.divergence;
  m["success"] = r.success;
  m["completion_time_s"] = r.completion_time_s;
  m["sim_time_s"] = r.sim_time_s;
  m["steps"] = r.steps;
  m["end_error_m"] = r.end_error_m;
  m["final_valve_angle_rad"] = r.final_valve_angle_rad;
  m["trajectory_rmse_m"] = r.trajectory_rmse_m;
  m["max_torque_fraction"] = r.max_torque_fraction;
  m["saturated_steps"] = r.saturated_steps;
  m["mujoco_warnings"] = r.mujoco_warnings;
  m["grasps"] = r.grasps;
  m["releases"] = r.releases;
  m["mode_switches"] = r.mode_switches;
  m["fallback_ticks"] = r.fallback_ticks;
  m["max_torque_step_fraction"] = r.max_torque_step_fraction;
  m["operator_corrections"] = r.operator_corrections;
  m["operator_failed_attempts"] = r.operator_failed_attempts;
  m["operator_gave_up"] = r.operator_gave_up;
  m["operator_gave_up_time_s"] = r.operator_gave_up_time_s;
  m["operator_adapted_time_s"] = r.operator_adapted_time_s;
  m["uplink"] = ChannelJson(r.uplink);
  m["downlink"] = ChannelJson(r.downlink);
  m["video_frames"] = r.video_frames;
  // wall time differs run to run: kept out, so that reruns are byte-identical
  return m.dump(2) + "\n";
}

std::string ManifestJson(const TrialOptions& options, const std::string& resolved_config) {
  nlohmann::ordered_json m;
  m["program"] = "teleassist";
  m["version"] = TELEASSIST_VERSION;
  m["git_commit"] = TELEASSIST_GIT_COMMIT;
  m["mujoco_version"] = mj_versionString();
  m["seed"] = options.seed;
  m["config_hash_fnv1a64"] = core::Fnv1a64(resolved_config);
  return m.dump(2) + "\n";
}

}  // namespace teleassist::experiments::internal
