#pragma once
/// @file
/// The assistance engine, on the remote side of the delay (paper Sec. II-D, III): it holds the
/// learned TP-HSMM of each task it can assist, adapts them to the task frames the remote side
/// senses itself (no delay: that is the point of local adaptation, Eq. 2–3), runs the online
/// occupancy filter on the observation stream all along, and turns the newest operator command
/// into the reference the remote tracker follows, through the active mode's Policy (registry.hpp).
///
/// Per control tick, Step(EngineInput, &EngineOutput):
///  1. the newest uplink packet gives the operator command and its age; a fresh packet's mode
///     request, or the trial's schedule, switches the mode (an event);
///  2. when the sensed frames moved (beyond kFrameChangeTolerance), every task model is
///     re-adapted (no allocation);
///  3. every task's filter takes the observation: the operator's command, the remote arm, or none
///     (prediction on the durations alone) as the active policy says (Policy::observation(): an
///     autonomous policy executing its plan predicts); with task recognition on, the
///     task whose filter explains the recent stream best (exponential forgetting of the
///     log-likelihood) becomes the current task;
///  4. an operator command outside the current model's support (every state's Mahalanobis
///     distance of the input beyond `support_bound`) makes the tick fall back to direct control,
///     clamped to the workspace box (events at the start and the end of such a stretch);
///  5. the active policy answers; during `blend_s` after a switch the previous mode is stepped
///     too and the remote controller blends the two (remote_controller.hpp).
///
/// Model rate vs control rate: the filter decimates the control-rate stream onto the model's grid
/// (OccupancyFilter time base, Δt = 0.1 s for the valve data); plans are on the model grid and the
/// LQT resamples them onto the control grid (receding_horizon_tracker.hpp); GMR is evaluated every
/// tick on the newest command.
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "teleassist/assist/policy.hpp"
#include "teleassist/assist/registry.hpp"
#include "teleassist/delay/delay_line.hpp"
#include "teleassist/teleop/packets.hpp"

namespace teleassist::assist {

/// The model files of one task (paths as resolved against the config's folder).
struct TaskModelFiles {
  teleop::TaskKind task = teleop::TaskKind::kValve;
  std::filesystem::path model;         ///< pose-input model (SC, AC, recognition)
  std::filesystem::path phase_model;   ///< phase-input model (VFC), optional
  std::string model_place = {};        ///< line:column of `model` in the config (messages)
  std::string phase_model_place = {};  ///< and of `phase_model`
};

/// A mode switch made by the remote side at a time (not delayed: the trial's own schedule).
struct ScheduledSwitch {
  double time_s = 0.0;
  std::string mode;
};

/// The `assistance:` section of a trial config.
/// Honest limits (limits.cpp): where a model-based mode cannot get the arm to what its model asks,
/// the engine says so with an event and falls back to direct control instead of stalling.
struct LimitOptions {
  bool enabled = true;
  /// Beyond reach: at the start, a state of the trial's model adapted to the sensed frames whose
  /// position the remote arm cannot reach within this (EngineSetup::reach_residual; the success
  /// tolerance of the target task) makes every model mode fall back for the trial. A state the
  /// arm reaches in position but not in orientation is left to the stall test.
  double reach_tolerance_m = 0.01;
  /// Stalled: the arm further than stall_distance_m from the active mode's reference and moving
  /// less than stall_motion_m in stall_window_s — the tracker cannot get there (the edge of the
  /// reach, a joint at its limit, an object that does not move): direct control until the next
  /// mode switch. 2 cm is twice the target tolerance; 5 mm in 2 s is 2.5 mm/s, a tenth of the
  /// slowest stroke of the scripted operator.
  double stall_window_s = 2.0;
  double stall_distance_m = 0.02;
  double stall_motion_m = 0.005;
};

struct AssistOptions {
  std::string mode = "dc";             ///< mode at the start
  std::vector<TaskModelFiles> models;  ///< one entry per task the engine can assist
  std::vector<ScheduledSwitch> schedule;
  double blend_s = 0.5;  ///< a switch blends the references (desired accelerations) over this
  /// Out-of-support bound on the smallest Mahalanobis distance of the operator's pose to the
  /// states' input marginals of the current model (hsmm::SupportChecker); beyond it the tick falls
  /// back to direct control. On the real valve recordings the training samples reach 5.4, held-out
  /// demonstrations 9.7 near their grasps (the χ² 99.9 % quantile of 7 dof is 4.93); models of
  /// the scripted simulated demonstrations are tighter, and an ordinary shared-control trial under
  /// 0.5 s delay reaches 23 on its approach. 30 keeps such commands assisted and still catches the
  /// absurd ones (a pose metres away is at 10³ and more).
  double support_bound = 30.0;
  Eigen::Vector3d workspace_min =
      Eigen::Vector3d(0.2, -1.5, -0.4);  ///< clamp box of the fallback (m, W)
  Eigen::Vector3d workspace_max = Eigen::Vector3d(1.2, 0.2, 0.8);
  bool recognize_task = false;  ///< pick the task from the operator stream
  /// The task the engine starts with ("": the trial's own), e.g. to test recovering from a
  /// mislabelled start with recognize_task.
  std::string start_task;
  double recognition_memory_s = 2.0;  ///< time constant of the log-likelihood's forgetting
  /// Condition on the operator's present pose predicted from the model rather than on the late
  /// packet: the filter's belief is advanced by the packet's age (duration-only steps) and the
  /// command moved by the change of the expected input position, Σ_i P_i μ̃_i^I, over that time.
  /// Applies to the policies that follow the operator.
  bool delay_aware = false;
  /// How the model-based policies fuse a model's frames (GMR's product, the plan's states): the
  /// paper's product or weighted by frame relevance (hsmm/relevance.hpp).
  hsmm::FrameWeighting frame_weighting = hsmm::FrameWeighting::kRelevance;
  LimitOptions limits;
  /// Plan tracking (autonomous control): the finite-horizon LQT's R = r·I, its preview window and
  /// how often it is re-solved (control::RecedingHorizonTracker).
  double lqt_r = 10.0;
  double lqt_horizon_s = 0.5;
  int lqt_resolve_ticks = 25;
  /// Bounds on the remote desired acceleration (RemoteControllerOptions), every mode.
  double max_linear_acceleration_m_s2 = 4.0;
  double max_angular_acceleration_rad_s2 = 10.0;
  /// Per-policy options, by registry index (nullptr: defaults); every registered policy has one.
  std::vector<std::shared_ptr<const PolicyOptions>> policies;

  /// Defaults, with every registered policy's default options.
  static AssistOptions Defaults();
};

/// Reads an `assistance:` section over `options`; model paths are resolved against `base`.
/// @throws core::ConfigError (file:line:col, key path) on an unknown key, mode or task, a bad
///         value, or a schedule entry naming an unknown mode.
void ParseAssistOptions(const core::ConfigNode& node, const std::filesystem::path& base,
                        AssistOptions* options);
/// Writes the section (every key) as ParseAssistOptions reads it.
void EmitAssistOptions(core::YamlWriter& writer, const AssistOptions& options);

/// What the engine does at a tick beyond its reference (the trial writes them to events.csv).
struct EngineEvent {
  enum class Kind {
    kModeSwitch,       ///< value: the new mode index; detail: the mode name, who asked
    kSupportLost,      ///< value: the Mahalanobis distance
    kSupportRegained,  ///< value: the Mahalanobis distance
    kTaskChange,       ///< value: the new task index
    kGripper,          ///< value: 1 closed by the policy, 0 opened by it
    kPolicyStatus,     ///< value: the status code (the tick fell back to direct control)
    kBeyondReach,      ///< value: how far (m) the arm stays from the farthest model state
    kStalled,          ///< value: the arm's distance (m) from the reference it could not reach
    /// An uplink mode request the engine cannot serve: value: the requested index, which names no
    /// registered mode (mode −1) or one the models cannot serve (mode: that index).
    kModeRefused,
  };
  Kind kind = Kind::kModeSwitch;
  double value = 0.0;
  int mode = 0;            ///< kModeSwitch: the mode it came from; kBeyondReach: the state
  bool requested = false;  ///< kModeSwitch: requested by the operator (uplink) vs scheduled
};

/// Per-tick input.
struct EngineInput {
  double time = 0.0;  ///< simulated time of the tick (s), the remote side's clock; non-decreasing
  const delay::Received<teleop::UplinkPacket>* uplink = nullptr;  ///< newest operator packet
  const core::ArmState* arm = nullptr;                            ///< remote arm
  const teleop::TaskObjects* objects = nullptr;                   ///< sensed task objects
};

/// Per-tick output: the references, the gripper command and what the engine believes.
struct EngineOutput {
  int mode = 0;            ///< active mode (registry index)
  PolicyOutput reference;  ///< what the tracker follows (the active mode's answer or the fallback)
  PolicyOutput previous;   ///< the previous mode's answer while blending
  double blend = 1.0;      ///< weight of `reference` (1 outside a blend)
  bool fallback = false;   ///< this tick fell back to direct control
  bool gripper_closed = false;
  int task = 0;                       ///< current task (index into the model list)
  Eigen::VectorXd task_probability;   ///< over the task models (sums to 1)
  Eigen::VectorXd occupancy;          ///< P(state i | stream) of the current task's model (K)
  int state = -1;                     ///< argmax of occupancy (−1 without a model)
  double support_distance = 0.0;      ///< smallest Mahalanobis distance of the command
  std::array<EngineEvent, 8> events;  ///< what happened this tick
  int num_events = 0;
  /// Events of this tick that did not fit into `events` (beyond its 8): the trial reports the
  /// count (an `events_dropped` event) rather than losing them unseen.
  int dropped_events = 0;
};

/// Everything the engine needs from the trial besides its options.
struct EngineSetup {
  double control_dt = 1e-3;
  teleop::TaskKind task = teleop::TaskKind::kValve;  ///< the task the trial says it is
  double open_angle_rad = 0.0;
  double angle_tolerance_rad = 0.0873;
  /// Pose of the target task's site (tool tip) in the tracked site's frame, and of the valve
  /// task's site (grasp point), so that a model learned on one site serves a trial tracking the
  /// other (task recognition across tasks).
  core::Pose tool_tip_offset, grasp_offset;
  /// Direct control's reference covariance (the trial's tracking_std).
  Matrix7d direct_covariance = Matrix7d::Identity() * 1e-4;
  /// Reads a model file; empty: hsmm::LoadModel. A sweep worker passes its cache's, so that each
  /// file is read once per worker (experiments::TrialCache).
  std::function<std::shared_ptr<const hsmm::TpHsmm>(const std::filesystem::path&)> load_model;
  /// How far (m) the remote arm's tracked site stays from the position of pose X (W) at best
  /// (inverse kinematics); empty: no reach check. Called at the first tick only (it may allocate).
  std::function<double(const core::Pose&)> reach_residual;
};

class Engine {
 public:
  /// Loads the model files, builds every registered policy that the models can serve, and
  /// preallocates. @throws core::MissingInputError / core::FileFormatError (a model file),
  /// core::ConfigError (the start mode or a scheduled mode cannot be built, e.g. `vfc` without a
  /// phase model; a model's frame count does not fit its task).
  Engine(const AssistOptions& options, const EngineSetup& setup, const std::string& config_file);
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;
  ~Engine();

  /// A tick. No allocation, no throw. Statuses: kOk; kNotFinite (a non-finite input: the output
  /// holds the last reference).
  core::Status Step(const EngineInput& input, EngineOutput* output);

  /// An output of the right sizes.
  EngineOutput MakeOutput() const;
  int num_tasks() const { return static_cast<int>(tasks_.size()); }
  const TaskModel& task(int i) const { return *tasks_[static_cast<std::size_t>(i)]; }
  /// Mode name of a registry index.
  static std::string_view ModeName(int mode);
  /// The policy of a mode (nullptr when the models cannot serve it).
  Policy* policy(int mode) { return policies_[static_cast<std::size_t>(mode)].get(); }

 private:
  void Start(const EngineInput& in);
  void TakeCommand(const EngineInput& in, EngineOutput* out);
  void Switch(int mode, bool requested, double time, EngineOutput* out);
  void AdaptIfMoved(const teleop::TaskObjects& objects, double time, bool force);
  bool PoseFrames(const std::vector<teleop::TaskFrameId>& ids, const teleop::TaskObjects& objects,
                  std::vector<core::Pose>& frames, bool moving_due, bool* any_moving) const;
  void Observe(const core::Pose& X_obs, double elapsed);
  void Recognize(EngineOutput* out);
  bool CheckSupport(const PolicyInput& in, EngineOutput* out);
  void Fallback(const PolicyInput& in, PolicyOutput* out) const;
  void Gripper(EngineOutput* out);
  void PredictCommand(PolicyInput* in) const;
  void Belief(EngineOutput* out) const;
  EngineEvent* AddEvent(EngineOutput* out, EngineEvent::Kind kind, double value) const;
  PolicyInput MakePolicyInput(const EngineInput& in) const;
  void CheckReach(EngineOutput* out);
  void CheckStall(const EngineInput& in, EngineOutput* out);
  bool ModelMode() const;

  AssistOptions options_;
  EngineSetup setup_;
  std::vector<std::unique_ptr<TaskModel>> tasks_;
  std::vector<std::unique_ptr<Policy>> policies_;
  std::vector<int> schedule_modes_;  // registry index of each schedule entry
  int mode_ = 0, previous_mode_ = -1, task_ = 0;
  double switch_time_ = -1e9;
  std::size_t next_switch_ = 0;
  bool started_ = false, activate_ = false, out_of_support_ = false;
  bool gripper_closed_ = false;
  double initial_angle_ = 0.0, last_time_ = 0.0;
  std::vector<std::vector<core::Pose>> task_frames_;   // of the last adaptation, per task
  std::vector<std::vector<core::Pose>> phase_frames_;  // of the phase model's, per task
  std::vector<double> moving_adapted_s_;      // when a task's moving frames were last adapted
  std::vector<hsmm::FilterInput> filter_in_;  // per task
  OperatorCommand command_;
  bool predict_only_ = false;  // this tick's filter step predicts only (Observation::kPrediction)
  // honest limits (limits.cpp)
  bool reach_checked_ = false, beyond_reach_ = false, stalled_ = false;
  double stall_anchor_s_ = 0.0;
  Eigen::Vector3d stall_anchor_p_ = Eigen::Vector3d::Zero();
  // scratch
  std::vector<core::Pose> scratch_frames_;
  Eigen::VectorXd xi_;
};

}  // namespace teleassist::assist
