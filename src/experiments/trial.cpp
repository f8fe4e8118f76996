// The teleoperation trial runner: owns the loop (see trial.hpp for the per-tick data flow).
#include "teleassist/experiments/trial.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "start_pose.hpp"
#include "teleassist/assist/remote_controller.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/core/log.hpp"
#include "teleassist/experiments/trial_cache.hpp"
#include "teleassist/render/image.hpp"
#include "teleassist/sim/arm.hpp"
#include "teleassist/sim/handlers.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"
#include "trial_log.hpp"
#include "trial_operator.hpp"
#include "trial_setup.hpp"

namespace teleassist::experiments {
namespace {

using internal::CheckStartPose;
using internal::EngageWeld;
using internal::EngineSetupFor;
using internal::LoadScene;
using internal::MakeOperator;
using internal::ObjectIds;
using internal::SpeedFraction;
using internal::TorqueFraction;
using internal::TrajectoryRow;

// Everything one trial holds: model, data, stages, their inputs and outputs (preallocated).
class Runner {
 public:
  Runner(const TrialOptions& options, const std::filesystem::path& out_dir, const TrialHooks& hooks,
         TrialCache* cache)
      : o_(options),
        hooks_(hooks),
        cache_(cache),
        out_dir_(out_dir),
        model_(LoadScene(options.compose, out_dir, cache)),
        data_(model_),
        m_(model_.get_mutable()),
        d_(data_.get()),
        master_(m_, "master_", options.master_site()),
        remote_(m_, "remote_", options.remote_site()),
        tool_site_(sim::ObjectId(m_, mjOBJ_SITE, "remote_tool_tip")),
        ids_(m_),
        clutch_(options.clutch),
        master_q0_(options.master_q0),
        remote_q0_(options.remote_q0) {
    CheckStartPose(o_, "control.master_q0", o_.master_q0, master_);
    CheckStartPose(o_, "control.remote_q0", o_.remote_q0, remote_);
    if (o_.operator_kind == OperatorKind::kRecorded && o_.recorded.posture_from_path)
      PostureFromRecording();
    master_.SetPositions(m_, d_, master_q0_);
    remote_.SetPositions(m_, d_, remote_q0_);
    sim::Forward(m_, d_);
    master_state_.Resize(master_.dof());
    remote_state_.Resize(remote_.dof());
    master_.Read(m_, d_, &master_state_);
    remote_.Read(m_, d_, &remote_state_);
    X_start_ = remote_state_.X_WE;
    ResetStages();
  }

  TrialResult Run();

 private:
  void ResetStages();
  void PostureFromRecording();
  void LogStartEvents();
  void ControlTick(double t);
  void OperatorSide(double t);
  void RemoteSide(double t);
  void LogEngineEvents(double t);
  void Grasp(double t);
  void SendDownlink(double t);
  void LogRow(double t);
  void Finish(TrialResult* result);
  // target: tip–target distance; valve: hand–handle distance (end_error_m, final_error_m)
  double TaskError(const core::Pose& X_tool) const {
    return o_.task == teleop::TaskKind::kTarget
               ? (X_tool.p - objects_.X_target.p).norm()
               : (remote_state_.X_WE.p - objects_.X_handle.p).norm();
  }
  TrialTick TickView(double t) const {
    TrialTick v;
    v.t = t;
    v.m = m_;
    v.d = d_;
    v.downlink = &down_rx_;
    v.command = &op_out_;
    v.sent = uplink_.stats().sent > 0 ? &up_tx_ : nullptr;
    v.engine = &engine_out_;
    v.engine_setup = &engine_setup_;
    v.success = success_;
    return v;
  }

  const TrialOptions& o_;
  const TrialHooks& hooks_;  // live runs: their operator and tick observer (empty for batch runs)
  TrialCache* cache_;        // a sweep worker's scenes, model files and recordings; or nullptr
  std::filesystem::path out_dir_;
  sim::Model model_;
  sim::Data data_;
  mjModel* m_;
  mjData* d_;
  sim::Arm master_, remote_;
  int tool_site_;
  ObjectIds ids_;
  teleop::ClutchMap clutch_;
  Eigen::VectorXd master_q0_, remote_q0_;  // the config's, or the recorded path's posture
  std::optional<internal::RecordedPostures> postures_;  // operator.recorded.posture: path
  std::optional<internal::ReachChecker> reach_;         // the engine's reach checks
  Eigen::VectorXd q_posture_;
  operators::DerivedGrip grip_;  // operator.recorded.gripper: derive
  core::Pose X_start_;

  // stages
  std::unique_ptr<operators::Operator> operator_;
  control::ImpedanceDrive drive_;
  delay::DelayLine<teleop::UplinkPacket> uplink_;
  delay::DelayLine<teleop::DownlinkPacket> downlink_;
  std::unique_ptr<assist::Engine> engine_;
  assist::EngineSetup engine_setup_;
  assist::RemoteController controller_;
  control::OperationalSpaceTracker tracker_;

  // per-tick inputs and outputs
  core::ArmState master_state_, remote_state_;
  teleop::TaskObjects objects_;
  operators::OperatorOutput op_out_;
  control::ImpedanceOutput drive_out_;
  delay::Received<teleop::UplinkPacket> up_rx_;
  delay::Received<teleop::DownlinkPacket> down_rx_;
  teleop::UplinkPacket up_tx_;
  int pending_mode_request_ = -1;
  assist::EngineOutput engine_out_;
  assist::RemoteControllerOutput controller_out_;
  control::TrackerOutput tracker_out_;
  Eigen::VectorXd previous_tau_;
  bool have_previous_tau_ = false;
  core::Pose X_ref_;

  // task state
  int mode_ = 0;
  bool grasped_ = false, gripper_cmd_ = false, missed_this_close_ = false;
  double close_time_s_ = -1.0;  ///< when the gripper was last commanded closed (−1: open)
  bool success_ = false, saturated_ = false;
  internal::OperatorEvents operator_events_;
  // comparison with a reference path (time-aligned): Σ |p_ee − p_ref|² over logged rows
  std::optional<operators::RecordedOperator> reference_;
  double reference_start_s_ = 0.0, squared_error_sum_ = 0.0;
  long squared_error_count_ = 0;
  // demonstration samples (demonstration_period_s > 0), preallocated in ResetStages
  std::vector<internal::DemoSample> demo_;
  double next_demo_t_ = 0.0;
  TrialResult result_;
  std::unique_ptr<internal::TrialLog> log_;
};

void Runner::ResetStages() {
  operator_ = hooks_.make_operator ? hooks_.make_operator(X_start_)
                                   : MakeOperator(o_, X_start_, &grip_, cache_);
  drive_.Reset(master_.limits(), o_.master_drive, &drive_out_);
  uplink_.Reset(o_.uplink, o_.seed * 2 + 1);
  downlink_.Reset(o_.downlink, o_.seed * 2 + 2);
  const double control_dt = 1.0 / o_.control_rate_hz;
  engine_setup_ = EngineSetupFor(o_, m_, d_, remote_state_.X_WE, control_dt, cache_);
  engine_setup_.reach_residual = [this](const core::Pose& X) {  // asked by the model modes
    return (reach_ ? *reach_ : reach_.emplace(model_, remote_)).Distance(X, remote_state_.q);
  };
  engine_ = std::make_unique<assist::Engine>(o_.assistance, engine_setup_, o_.config_file);
  engine_out_ = engine_->MakeOutput();
  controller_.Reset(assist::ControllerOptionsFor(o_.assistance, *engine_, control_dt, o_.lqr_r));
  tracker_.Reset(remote_.limits(), o_.remote_posture.size() == 7 ? o_.remote_posture : remote_q0_,
                 o_.remote_tracker, &tracker_out_);
  previous_tau_ = tracker_out_.tau;
  X_ref_ = X_start_;
  mode_ = assist::FindPolicy(o_.assistance.mode);
  if (o_.demonstration_period_s > 0) {
    demo_.reserve(static_cast<std::size_t>(o_.time_limit_s / o_.demonstration_period_s) + 2);
  }
  if (!o_.reference_path.empty()) {
    // the reference is played like a recording: with the recorded operator's start delay
    operators::RecordedOptions timing;
    if (o_.operator_kind == OperatorKind::kRecorded) timing = o_.recorded;
    timing.schedule.clear();
    reference_start_s_ = timing.start_s;
    reference_.emplace();
    reference_->Reset(cache_ != nullptr ? *cache_->Recording(o_.reference_path)
                                        : operators::ReadRecording(o_.reference_path),
                      timing);
  }
}

// operator.recorded.posture: path — both arms start in the posture the recording implies, and the
// remote tracker's null-space posture follows it (start_pose.hpp)
void Runner::PostureFromRecording() {
  postures_ = internal::SolveRecordedPostures(model_, master_, remote_, clutch_, o_.recorded.file,
                                              o_.master_q0, o_.remote_q0);
  remote_q0_ = postures_->remote.q.front();
  master_q0_ = postures_->master.q.front();
  q_posture_ = remote_q0_;
}

void Runner::LogStartEvents() {
  if (o_.operator_kind == OperatorKind::kScripted && o_.population.enabled &&
      !hooks_.make_operator) {
    log_->Event(0.0, "operator_member", o_.population.member,
                operators::DescribeMember(o_.population));
  }
  if (grip_.close_index >= 0)
    log_->Event(0.0, "gripper_derived", grip_.close_t, internal::GripDetail(grip_));
  if (!postures_) return;
  log_->Event(0.0, "remote_posture", postures_->remote.min_margin_rad,
              internal::PostureDetail(postures_->remote));
  log_->Event(0.0, "master_posture", postures_->master.min_margin_rad,
              internal::PostureDetail(postures_->master));
}

// operator → clutch⁻¹ → master drive; master hand → clutch → uplink
void Runner::OperatorSide(double t) {
  const core::Pose X_hand = clutch_.MasterToRemote(master_state_.X_WE);
  operators::OperatorInput in;
  in.time = t;
  in.feedback = &down_rx_;
  in.X_hand = X_hand;
  const core::Status status = operator_->Step(in, &op_out_);
  if (!core::IsUsable(status)) {
    log_->Event(t, "operator_status", static_cast<double>(status),
                std::string(core::StatusName(status)));
  }
  if (op_out_.mode_request >= 0) pending_mode_request_ = op_out_.mode_request;
  control::ImpedanceInput drive_in;
  drive_in.arm = &master_state_;
  drive_in.X_hand = clutch_.RemoteToMaster(op_out_.X_cmd);
  drive_in.V_hand = clutch_.RemoteToMasterTwist(op_out_.V_cmd);
  drive_.Step(drive_in, &drive_out_);
  if (uplink_.SendDue(t)) {
    up_tx_.send_time = t;
    up_tx_.X_cmd = X_hand;
    up_tx_.V_cmd = clutch_.MasterToRemoteTwist(master_state_.V_WE);
    up_tx_.gripper_closed = op_out_.gripper_closed;
    up_tx_.mode_request = pending_mode_request_;
    pending_mode_request_ = -1;
    uplink_.Send(t, up_tx_);
  }
}

// newest operator packet → assistance engine → reference → LQR / LQT → operational-space torques
void Runner::RemoteSide(double t) {
  uplink_.Step(t, &up_rx_);
  assist::EngineInput in;
  in.time = t;
  in.uplink = &up_rx_;
  in.arm = &remote_state_;
  in.objects = &objects_;
  const core::Status status = engine_->Step(in, &engine_out_);
  if (!core::IsUsable(status)) {
    log_->Event(t, "engine_status", static_cast<double>(status),
                std::string(core::StatusName(status)));
  }
  LogEngineEvents(t);
  mode_ = engine_out_.mode;
  gripper_cmd_ = engine_out_.gripper_closed;
  if (engine_out_.fallback) ++result_.fallback_ticks;
  control::TrackerInput tracker_in;
  tracker_in.arm = &remote_state_;
  if (postures_) {
    // the posture of the recorded sample the remote side is executing: the packet's send time on
    // the recording's clock
    const double t_sent = up_rx_.has_packet ? up_rx_.packet.send_time : 0.0;
    const internal::JointPath& path = postures_->remote;
    JointPathAt(path, path.t.front() + o_.recorded.time_scale * (t_sent - o_.recorded.start_s),
                &q_posture_);
    tracker_in.q_posture = &q_posture_;
  }
  if (core::IsUsable(controller_.Step(engine_out_, remote_state_, &controller_out_))) {
    tracker_in.a_d = controller_out_.a_d;
  }
  X_ref_ = controller_out_.X_ref;
  tracker_.Step(tracker_in, &tracker_out_);
  // the largest torque change between two control ticks (a switch must not jump); from the
  // second tick on (the first starts from rest)
  for (int i = 0; have_previous_tau_ && i < remote_.dof(); ++i) {
    const double step =
        std::abs(tracker_out_.tau(i) - previous_tau_(i)) / remote_.limits().tau_max(i);
    result_.max_torque_step_fraction = std::max(result_.max_torque_step_fraction, step);
  }
  previous_tau_ = tracker_out_.tau;
  have_previous_tau_ = true;
}

void Runner::LogEngineEvents(double t) {
  using Kind = assist::EngineEvent::Kind;
  for (int k = 0; k < engine_out_.num_events; ++k) {
    const assist::EngineEvent& e = engine_out_.events[static_cast<std::size_t>(k)];
    switch (e.kind) {
      case Kind::kModeSwitch:
        ++result_.mode_switches;
        log_->Event(
            t, "mode", e.value,
            fmt::format("{} ({}; from {})", assist::Engine::ModeName(static_cast<int>(e.value)),
                        e.requested ? "operator request" : "schedule",
                        assist::Engine::ModeName(e.mode)));
        break;
      case Kind::kSupportLost:
        log_->Event(t, "support_lost", e.value,
                    "command outside the model's support (Mahalanobis distance): direct control");
        break;
      case Kind::kSupportRegained:
        log_->Event(t, "support_regained", e.value, "Mahalanobis distance");
        break;
      case Kind::kTaskChange:
        log_->Event(t, "task", e.value,
                    std::string(teleop::TaskName(engine_->task(static_cast<int>(e.value)).kind)));
        break;
      case Kind::kGripper:
        log_->Event(t, "assist_gripper", e.value,
                    e.value > 0 ? "closed by the engine" : "opened by the engine");
        break;
      case Kind::kBeyondReach:
        log_->Event(t, "beyond_reach", e.value,
                    fmt::format("the arm cannot reach state {} of the model in this configuration "
                                "(it stays {:.1f} cm away): direct control for the model modes",
                                e.mode, 100.0 * e.value));
        break;
      case Kind::kStalled:
        log_->Event(t, "assist_stalled", e.value,
                    fmt::format("the arm stayed {:.1f} cm from the {} reference without "
                                "getting closer: direct control until the next mode switch",
                                100.0 * e.value, assist::Engine::ModeName(engine_out_.mode)));
        break;
      case Kind::kPolicyStatus:
        log_->Event(
            t, "policy_status", e.value,
            std::string(core::StatusName(static_cast<core::Status>(static_cast<int>(e.value)))) +
                ": direct control for the tick");
        break;
      case Kind::kModeRefused:
        log_->Event(t, "mode_refused", e.value,
                    e.mode < 0 ? fmt::format("operator request for mode {}, which is not "
                                             "registered (modes: {}): stays in {}",
                                             e.value, assist::PolicyNames(),
                                             assist::Engine::ModeName(engine_out_.mode))
                               : fmt::format("operator request for {}, which the models cannot "
                                             "serve: stays in {}",
                                             assist::Engine::ModeName(e.mode),
                                             assist::Engine::ModeName(engine_out_.mode)));
        break;
    }
  }
  if (engine_out_.dropped_events > 0) {
    log_->Event(t, "events_dropped", engine_out_.dropped_events,
                "engine events of this tick beyond the 8 an output holds (not logged)");
  }
}

// Gripper commanded closed near the handle → weld at the current relative pose; opened → release.
// The grasp can only engage while the fingers close (grasp_window_s after the command): a closed
// gripper swept past the handle later does not pick it up.
void Runner::Grasp(double t) {
  if (o_.task != teleop::TaskKind::kValve) return;
  const double distance = (remote_state_.X_WE.p - objects_.X_handle.p).norm();
  if (gripper_cmd_ && close_time_s_ < 0.0) close_time_s_ = t;
  if (gripper_cmd_ && !grasped_ && !missed_this_close_) {
    if (distance <= o_.grasp_tolerance_m) {
      EngageWeld(m_, d_, ids_);
      grasped_ = true;
      ++result_.grasps;
      log_->Event(t, "grasp", distance, "hand-handle distance (m)");
    } else if (t - close_time_s_ >= o_.grasp_window_s) {
      missed_this_close_ = true;
      log_->Event(t, "grasp_miss", distance, "gripper closed away from the handle (m)");
    }
  } else if (!gripper_cmd_) {
    missed_this_close_ = false;
    close_time_s_ = -1.0;
    if (grasped_) {
      m_->eq_active[ids_.weld] = 0;
      grasped_ = false;
      ++result_.releases;
      log_->Event(t, "release", distance);
    }
  }
}

void Runner::SendDownlink(double t) {
  if (downlink_.SendDue(t)) {
    teleop::DownlinkPacket p;
    p.send_time = t;
    p.X_ee = remote_state_.X_WE;
    p.V_ee = remote_state_.V_WE;
    p.gripper_closed = gripper_cmd_;
    p.grasped = grasped_;
    p.objects = objects_;
    p.success = success_;
    p.mode = mode_;
    downlink_.Send(t, p);
  }
  downlink_.Step(t, &down_rx_);
}

void Runner::ControlTick(double t) {
  master_.Read(m_, d_, &master_state_);
  remote_.Read(m_, d_, &remote_state_);
  const double speed = SpeedFraction(remote_state_.qd, remote_.limits());
  result_.max_joint_speed_fraction = std::max(result_.max_joint_speed_fraction, speed);
  if (speed > 1.0) ++result_.over_speed_ticks;
  objects_ = ids_.Sense(d_);
  objects_.held = grasped_;  // the remote side senses its own grasp
  OperatorSide(t);
  RemoteSide(t);
  Grasp(t);
  const core::Pose X_tool = sim::SitePose(d_, tool_site_);
  if (!success_ && teleop::TaskSucceeded(o_.task, X_tool, objects_, o_.success)) {
    success_ = true;
    result_.success = true;
    result_.completion_time_s = t;
    result_.end_error_m = TaskError(X_tool);
    log_->Event(t, "success", t);
  }
  operator_events_.Update(t, op_out_, *operator_, log_.get(), &result_);
  SendDownlink(t);
  // the demonstration is sampled on its own grid (1 µs slack for the accumulated clock)
  if (o_.demonstration_period_s > 0 && t >= next_demo_t_ - 1e-6 &&
      demo_.size() < demo_.capacity()) {
    demo_.push_back({t, remote_state_.X_WE, gripper_cmd_, objects_});
    next_demo_t_ += o_.demonstration_period_s;
  }
}

void Runner::LogRow(double t) {
  TrajectoryRow row;
  row.t = t;
  row.mode = mode_;
  row.phase = op_out_.phase;
  row.gripper = gripper_cmd_;
  row.grasped = grasped_;
  row.success = success_;
  row.cmd = op_out_.X_cmd;
  row.sent = up_tx_.X_cmd;
  row.received = up_rx_.packet.X_cmd;
  row.uplink_age_s = up_rx_.has_packet ? up_rx_.age_s : -1.0;
  row.downlink_age_s = down_rx_.has_packet ? down_rx_.age_s : -1.0;
  row.ref = X_ref_;
  row.ee = remote_state_.X_WE;
  row.master_q = &master_state_.q;
  row.master_qd = &master_state_.qd;
  row.master_tau = &drive_out_.tau;
  row.remote_q = &remote_state_.q;
  row.remote_qd = &remote_state_.qd;
  row.remote_tau = &tracker_out_.tau;
  row.valve_angle = objects_.valve_angle;
  row.contacts = d_->ncon;
  row.task = engine_out_.task;
  row.state = engine_out_.state;
  row.fallback = engine_out_.fallback;
  row.support_distance = engine_out_.support_distance;
  row.vf_phase = std::isfinite(engine_out_.reference.phase) ? engine_out_.reference.phase : 0.0;
  row.alpha = std::isfinite(engine_out_.reference.alpha) ? engine_out_.reference.alpha : 0.0;
  row.ref_std_m = std::sqrt(engine_out_.reference.Sigma.topLeftCorner<3, 3>().trace() / 3.0);
  row.occupancy = &engine_out_.occupancy;
  row.task_probability = &engine_out_.task_probability;
  log_->Row(row);
  if (reference_ && t >= reference_start_s_ && t <= reference_->duration_s()) {
    const core::Pose X = reference_->PoseAt(reference_->recording().t.front() +
                                            o_.recorded.time_scale * (t - reference_start_s_));
    squared_error_sum_ += (remote_state_.X_WE.p - X.p).squaredNorm();
    ++squared_error_count_;
  }
}

TrialResult Runner::Run() {
  int states = static_cast<int>(engine_out_.occupancy.size());
  log_ =
      std::make_unique<internal::TrialLog>(out_dir_, states, engine_->num_tasks(), o_.log_columns);
  const double dt = m_->opt.timestep;
  const long control_every = std::max(1L, std::lround(1.0 / (o_.control_rate_hz * dt)));
  const long log_every = std::max(1L, std::lround(o_.log_period_s / dt));
  const long max_steps = std::lround(o_.time_limit_s / dt);
  const long linger_steps = std::lround(o_.linger_s / dt);
  log_->Event(0.0, "mode", mode_, o_.assistance.mode);
  LogStartEvents();

  std::optional<render::Renderer> renderer;
  std::optional<render::VideoWriter> video;
  std::vector<std::uint8_t> frame;
  long frame_every = 0;
  if (o_.video) {
    renderer.emplace(m_, o_.video->render);
    video.emplace(out_dir_ / "video.mp4", renderer->width(), renderer->height(), o_.video->video);
    frame_every = std::max(1L, std::lround(1.0 / (o_.video->video.fps * dt)));
    if (o_.png_frames) std::filesystem::create_directories(out_dir_ / "frames");
  }

  const long warnings_before = sim::WarningCount();
  core::Progress progress("trial " + o_.name, max_steps, o_.quiet);
  const auto start = std::chrono::steady_clock::now();
  long k = 0, success_step = -1, gave_up_step = -1;
  bool stop = false;  // the observer's request (TrialHooks::on_tick)
  try {
    for (; k <= max_steps; ++k) {
      sim::Step1(m_, d_);
      const double t = d_->time;
      if (k % control_every == 0) ControlTick(t);
      if (k % log_every == 0) LogRow(t);
      if (hooks_.on_tick && k % control_every == 0) stop = !hooks_.on_tick(TickView(t));
      if (video && k % frame_every == 0) {
        renderer->Render(d_, &frame);
        video->AddFrame(frame);
        if (o_.png_frames) {
          render::WritePng(out_dir_ / "frames" / fmt::format("{:06d}.png", video->frames() - 1),
                           frame, renderer->width(), renderer->height());
        }
      }
      if (success_ && success_step < 0) success_step = k;
      // an operator that gave up has stopped acting: the trial ends (linger_s later), not idles
      if (operator_events_.gave_up() && gave_up_step < 0) gave_up_step = k;
      if (k == max_steps || (success_step >= 0 && k - success_step >= linger_steps) ||
          (gave_up_step >= 0 && k - gave_up_step >= linger_steps) || stop) {
        break;
      }
      const double fraction = std::max(TorqueFraction(drive_out_.tau, master_.limits()),
                                       TorqueFraction(tracker_out_.tau, remote_.limits()));
      result_.max_torque_fraction = std::max(result_.max_torque_fraction, fraction);
      const bool saturated = drive_out_.saturated_joints > 0 || tracker_out_.saturated_joints > 0;
      if (saturated) ++result_.saturated_steps;
      if (saturated != saturated_) {
        saturated_ = saturated;
        log_->Event(t, saturated ? "saturation_start" : "saturation_end", 0);
      }
      master_.WriteTorques(d_, drive_out_.tau);
      remote_.WriteTorques(d_, tracker_out_.tau);
      sim::Step2(m_, d_);
      progress.Update(k + 1);
    }
  } catch (const sim::DivergenceError& e) {
    result_.complete = false;
    result_.divergence = e.what();
    log_->Event(e.time(), "divergence", e.warning(), sim::WarningName(e.warning()));
  }
  result_.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.Finish();
  result_.steps = k;
  result_.mujoco_warnings = sim::WarningCount() - warnings_before;
  if (video) {
    video->Close();
    result_.video_frames = video->frames();
  }
  Finish(&result_);
  return result_;
}

void Runner::Finish(TrialResult* r) {
  r->sim_time_s = d_->time;
  r->final_valve_angle_rad = objects_.valve_angle;
  r->final_error_m = TaskError(sim::SitePose(d_, tool_site_));
  if (!success_) r->end_error_m = r->final_error_m;
  if (squared_error_count_ > 0)
    r->trajectory_rmse_m = std::sqrt(squared_error_sum_ / squared_error_count_);
  r->uplink = uplink_.stats();
  r->downlink = downlink_.stats();
  if (const auto* scripted = dynamic_cast<const operators::ScriptedOperator*>(operator_.get())) {
    r->operator_corrections = scripted->corrections();
    r->operator_failed_attempts = scripted->failed_attempts();
  }
  for (const auto& [name, s] :
       {std::pair{"uplink", r->uplink}, std::pair{"downlink", r->downlink}}) {
    log_->Event(r->sim_time_s, std::string(name) + "_stats", static_cast<double>(s.delivered),
                fmt::format("sent {} delivered {} lost {} reordered {} mean age {:.4f} s", s.sent,
                            s.delivered, s.lost, s.reordered, s.mean_age_s()));
  }
  log_->Commit();
  if (o_.demonstration_period_s > 0) {
    internal::WriteDemonstration(out_dir_, demo_, o_, objects_);
  }
  const std::string resolved = ResolvedConfigYaml(o_);
  core::WriteFileAtomically(out_dir_ / "config.yaml", resolved);
  core::WriteFileAtomically(out_dir_ / "manifest.json", internal::ManifestJson(o_, resolved));
  core::WriteFileAtomically(out_dir_ / "metrics.json", internal::MetricsJson(o_, *r));
  WriteOutputsManifest(out_dir_);  // last: its presence says the folder is complete
}

TrialResult Run(const TrialOptions& options, const std::filesystem::path& out_dir,
                const TrialHooks& hooks, TrialCache* cache) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw core::IoError(out_dir.string(), "cannot create folder: " + ec.message());
  Runner runner(options, out_dir, hooks, cache);
  const TrialResult result = runner.Run();
  if (!result.complete)
    throw TrialDivergedError(result.divergence + " (outputs marked incomplete)");
  return result;
}

}  // namespace

TrialResult RunTrial(const TrialOptions& options, const std::filesystem::path& out_dir) {
  return Run(options, out_dir, TrialHooks{}, nullptr);
}

TrialResult RunTrial(const TrialOptions& options, const std::filesystem::path& out_dir,
                     const TrialHooks& hooks) {
  return Run(options, out_dir, hooks, nullptr);
}

TrialResult RunTrial(const TrialOptions& options, const std::filesystem::path& out_dir,
                     TrialCache& cache) {
  return Run(options, out_dir, TrialHooks{}, &cache);
}

}  // namespace teleassist::experiments
