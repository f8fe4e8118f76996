// Trial config: parsing over the defaults (ParseTrialConfig) and the resolved, complete config
// (ResolvedConfigYaml), which parses back to the same options; --print-defaults is the resolved
// config of the defaults with a comment on every key.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>

#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/robot/stage.hpp"
#include "trial_log.hpp"

namespace teleassist::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kMaxImageSize = 8192;  ///< video width and height (as `teleassist render`)

// BAXTER.md: a comfortable start pose for the right arm used by other simulators; left mirrored
const double kRemoteStart[7] = {0.403, -0.636, 0.114, 1.432, 0.735, 1.205, -0.269};
const double kMasterStart[7] = {-0.403, -0.636, -0.114, 1.432, -0.735, 1.205, 0.269};

std::filesystem::path Resolve(const std::filesystem::path& base, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? p : (base / p).lexically_normal();
}

double Positive(const core::ConfigNode& node, const std::string& key, double fallback) {
  const double v = node.GetDouble(key, fallback);
  if (!(v > 0.0) || !std::isfinite(v)) node.Child(key).Fail(fmt::format("{} must be > 0", v));
  return v;
}

double NonNegative(const core::ConfigNode& node, const std::string& key, double fallback) {
  const double v = node.GetDouble(key, fallback);
  if (!(v >= 0.0) || !std::isfinite(v)) node.Child(key).Fail(fmt::format("{} must be >= 0", v));
  return v;
}

Eigen::Vector4d Quaternion(const core::ConfigNode& node, const std::string& key,
                           const Eigen::Vector4d& fallback) {
  if (!node.Has(key)) return fallback;
  const Eigen::Vector4d q = node.GetVector(key, 4);
  const double norm = q.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) node.Child(key).Fail("quaternion has zero norm");
  return q / norm;
}

void ParseTask(const core::ConfigNode& node, TrialOptions* o) {
  node.ExpectKeys({"kind", "valve_angle_deg", "open_angle_deg", "valve", "target", "success",
                   "grasp_tolerance_m", "grasp_window_s"});
  if (node.Has("kind")) {
    const std::optional<teleop::TaskKind> kind = teleop::ParseTask(node.GetString("kind"));
    if (!kind)
      node.Child("kind").Fail("unknown task '" + node.GetString("kind") +
                              "' (expected one of: target, valve)");
    o->task = *kind;
  }
  o->valve_angle_rad = node.GetDouble("valve_angle_deg", o->valve_angle_rad / kDeg) * kDeg;
  o->success.open_angle_rad =
      node.GetDouble("open_angle_deg", o->success.open_angle_rad / kDeg) * kDeg;
  robot::WorkcellOptions& w = o->compose.workcell;
  if (node.Has("valve")) {
    const core::ConfigNode valve = node.Child("valve");
    valve.ExpectKeys({"position", "orientation"});
    if (valve.Has("position")) w.valve_position = valve.GetVector("position", 3);
    if (valve.Has("orientation"))
      w.valve_orientation = Quaternion(valve, "orientation", Eigen::Vector4d::UnitX());
  }
  if (node.Has("target")) {
    const core::ConfigNode target = node.Child("target");
    target.ExpectKeys({"position", "orientation"});
    if (target.Has("position")) w.target_position = target.GetVector("position", 3);
    if (target.Has("orientation"))
      w.target_orientation = Quaternion(target, "orientation", Eigen::Vector4d::UnitX());
  }
  if (node.Has("success")) {
    const core::ConfigNode s = node.Child("success");
    s.ExpectKeys({"position_tolerance_m", "axis_tolerance_deg", "angle_tolerance_deg"});
    o->success.position_tolerance_m =
        Positive(s, "position_tolerance_m", o->success.position_tolerance_m);
    o->success.axis_tolerance_rad =
        Positive(s, "axis_tolerance_deg", o->success.axis_tolerance_rad / kDeg) * kDeg;
    o->success.angle_tolerance_rad =
        Positive(s, "angle_tolerance_deg", o->success.angle_tolerance_rad / kDeg) * kDeg;
  }
  o->grasp_tolerance_m = Positive(node, "grasp_tolerance_m", o->grasp_tolerance_m);
  o->grasp_window_s = Positive(node, "grasp_window_s", o->grasp_window_s);
}

void ParseOperator(const core::ConfigNode& node, TrialOptions* o) {
  node.ExpectKeys({"kind", "scripted", "recorded", "population"});
  const std::string kind = node.GetString("kind", "scripted");
  if (kind == "scripted") {
    o->operator_kind = OperatorKind::kScripted;
  } else if (kind == "recorded") {
    o->operator_kind = OperatorKind::kRecorded;
  } else {
    node.Child("kind").Fail("unknown operator '" + kind +
                            "' (expected one of: scripted, recorded)");
  }
  if (node.Has("scripted"))
    o->scripted =
        operators::ParseScriptedOptions(node.Child("scripted"), o->task, assist::PolicyModeNames());
  o->scripted.task = o->task;
  if (node.Has("population")) {
    o->population = operators::ParsePopulationOptions(node.Child("population"));
    if (o->population.enabled && node.Has("scripted")) {
      operators::CheckScriptedWithPopulation(node.Child("scripted"));
    }
  }
  // the population's member: its skill and its family's behaviour over the scripted section
  o->scripted = operators::ApplyMember(o->population, o->scripted);
  if (node.Has("recorded")) {
    o->recorded =
        operators::ParseRecordedOptions(node.Child("recorded"), assist::PolicyModeNames());
    // ParseRecordedOptions resolves against the config's folder already; made absolute here so
    // that the resolved config reruns from anywhere
    if (!o->recorded.file.empty()) {
      o->recorded.file = std::filesystem::absolute(o->recorded.file).lexically_normal();
    }
  }
  if (o->operator_kind == OperatorKind::kRecorded && o->recorded.file.empty()) {
    node.Fail("operator.kind is recorded but operator.recorded.file is not given");
  }
}

// the remote arm's operational-space tracker (control/operational_space_tracker.hpp)
void ParseRemoteTracker(const core::ConfigNode& node, TrialOptions* o) {
  node.ExpectKeys({"sigma_min", "damping", "posture_frequency_rad_s", "posture_damping_ratio",
                   "limit_margin_rad", "limit_stiffness", "speed_limit_fraction",
                   "speed_limit_gain_1_s"});
  control::OperationalSpaceOptions& t = o->remote_tracker;
  t.sigma_min = Positive(node, "sigma_min", t.sigma_min);
  t.damping = NonNegative(node, "damping", t.damping);
  t.posture_frequency = NonNegative(node, "posture_frequency_rad_s", t.posture_frequency);
  t.posture_damping_ratio = NonNegative(node, "posture_damping_ratio", t.posture_damping_ratio);
  t.limit_margin = NonNegative(node, "limit_margin_rad", t.limit_margin);
  t.limit_stiffness = NonNegative(node, "limit_stiffness", t.limit_stiffness);
  t.speed_limit_fraction = NonNegative(node, "speed_limit_fraction", t.speed_limit_fraction);
  t.speed_limit_gain = NonNegative(node, "speed_limit_gain_1_s", t.speed_limit_gain);
}

void ParseControl(const core::ConfigNode& node, TrialOptions* o) {
  node.ExpectKeys({"rate_hz", "tracking_std_m", "tracking_std_deg", "lqr_r", "master_drive",
                   "remote_tracker", "master_q0", "remote_q0", "remote_posture"});
  o->control_rate_hz = Positive(node, "rate_hz", o->control_rate_hz);
  o->tracking_std_m = Positive(node, "tracking_std_m", o->tracking_std_m);
  o->tracking_std_rad = Positive(node, "tracking_std_deg", o->tracking_std_rad / kDeg) * kDeg;
  o->lqr_r = Positive(node, "lqr_r", o->lqr_r);
  if (node.Has("master_drive")) {
    const core::ConfigNode m = node.Child("master_drive");
    m.ExpectKeys({"stiffness", "damping", "joint_damping"});
    o->master_drive.stiffness =
        m.GetVector("stiffness", Eigen::VectorXd(o->master_drive.stiffness));
    o->master_drive.damping = m.GetVector("damping", Eigen::VectorXd(o->master_drive.damping));
    o->master_drive.joint_damping = NonNegative(m, "joint_damping", o->master_drive.joint_damping);
    for (int i = 0; i < 6; ++i) {
      if (!(o->master_drive.stiffness(i) >= 0) || !(o->master_drive.damping(i) >= 0)) {
        m.Fail("stiffness and damping must be >= 0");
      }
    }
  }
  if (node.Has("remote_tracker")) ParseRemoteTracker(node.Child("remote_tracker"), o);
  o->master_q0 = node.GetVector("master_q0", o->master_q0);
  o->remote_q0 = node.GetVector("remote_q0", o->remote_q0);
  if (node.Has("remote_posture")) o->remote_posture = node.GetVector("remote_posture", 7);
}

// demonstration_frames: names of the task's frames, each once
void ParseDemonstrationFrames(const core::ConfigNode& root, TrialOptions* o) {
  const core::ConfigNode list = root.Child("demonstration_frames");
  o->demonstration_frames.clear();
  for (const core::ConfigNode& e : list.Elements()) {
    const std::string name = e.AsString();
    if (!teleop::FindTaskFrame(o->task, name)) {
      e.Fail("'" + name + "' is not a frame of the " + std::string(teleop::TaskName(o->task)) +
             " task (expected one of: " + teleop::TaskFrameNames(o->task) + ")");
    }
    for (const std::string& seen : o->demonstration_frames) {
      if (seen == name) e.Fail("frame '" + name + "' is listed twice");
    }
    o->demonstration_frames.push_back(name);
  }
  if (o->demonstration_frames.empty()) list.Fail("lists no frame");
}

void ParseVideo(const core::ConfigNode& node, TrialOptions* o) {
  node.ExpectKeys({"enabled", "camera", "width", "height", "fps", "png_frames"});
  TrialVideo video = o->video.value_or(TrialVideo{});
  if (!o->video) video.render.camera = "overview";
  video.render.camera = node.GetString("camera", video.render.camera);
  video.render.width = node.GetInt("width", video.render.width);
  video.render.height = node.GetInt("height", video.render.height);
  video.video.fps = node.GetInt("fps", video.video.fps);
  if (video.render.width < 2 || video.render.width % 2 || video.render.height < 2 ||
      video.render.height % 2 || video.render.width > kMaxImageSize ||
      video.render.height > kMaxImageSize) {
    node.Fail(
        fmt::format("width and height must be even and 2..{} (yuv420p video)", kMaxImageSize));
  }
  if (video.video.fps < 1 || video.video.fps > 1000) node.Child("fps").Fail("fps must be 1..1000");
  o->png_frames = node.GetBool("png_frames", o->png_frames);
  if (node.GetBool("enabled", o->video.has_value())) {
    o->video = video;
  } else {
    o->video.reset();
  }
}

/// The longest trial (simulated s): far beyond any experiment, and every step count stays exact.
constexpr double kMaxTrialS = 1e6;
/// Relative slack when a rate must divide the physics rate or a period span whole steps.
constexpr double kWholeSlack = 1e-9;

/// The node of the dotted key `key`, or its nearest section present (the key is then absent and
/// at its default).
core::ConfigNode NodeOf(const core::ConfigNode& root, const std::string& key, bool* present) {
  core::ConfigNode node = root;
  std::size_t at = 0;
  *present = true;
  while (at <= key.size()) {
    const std::size_t dot = std::min(key.find('.', at), key.size());
    const std::string part = key.substr(at, dot - at);
    if (!node.IsMap() || !node.Has(part)) {
      *present = false;
      return node;
    }
    node = node.Child(part);
    at = dot + 1;
  }
  return node;
}

/// A timing error at `key` (or at its section when the key is absent): the message names the key
/// and its value, and says when the value is the default.
class TimingCheck {
 public:
  TimingCheck(const core::ConfigNode& root, const TrialOptions& o)
      : root_(root), dt_(robot::StageTimestep(o.compose.stage)), stage_(o.compose.stage.string()) {}

  double dt() const { return dt_; }
  double physics_hz() const { return 1.0 / dt_; }
  std::string Physics() const {
    return fmt::format("the physics rate {} Hz of {} (timestep {} s)",
                       core::FormatNumber(physics_hz()), stage_, core::FormatNumber(dt_));
  }
  std::string Step() const {
    return fmt::format("a physics step ({} s of {})", core::FormatNumber(dt_), stage_);
  }
  /// Whole physics steps in `period`, or 0 when it is not a whole number of them.
  long WholeSteps(double period) const {
    const double steps = period / dt_;
    const double rounded = std::round(steps);
    return std::abs(steps - rounded) <= kWholeSlack * steps ? static_cast<long>(rounded) : 0;
  }

  [[noreturn]] void Fail(const std::string& key, double value, const char* unit,
                         const std::string& problem) const {
    bool present = false;
    const core::ConfigNode node = NodeOf(root_, key, &present);
    throw core::ConfigError(root_.file(), node.Place(),
                            fmt::format("{}: {} {}{} {}", key, core::FormatNumber(value), unit,
                                        present ? "" : " (the default)", problem));
  }

 private:
  const core::ConfigNode& root_;
  double dt_;
  std::string stage_;
};

void CheckDuration(const TimingCheck& c, const std::string& key, double value) {
  if (value > kMaxTrialS) {
    c.Fail(key, value, "s",
           fmt::format("is longer than the longest trial ({} s)", core::FormatNumber(kMaxTrialS)));
  }
}

/// Every rate and period against what the loop honours: the physics steps at the stage's
/// timestep, control ticks fall on physics steps, packets and demonstration samples on control
/// ticks, log rows and video frames on physics steps.
void CheckTiming(const core::ConfigNode& root, const TrialOptions& o) {
  const TimingCheck c(root, o);
  CheckDuration(c, "time_limit_s", o.time_limit_s);
  CheckDuration(c, "linger_s", o.linger_s);
  CheckDuration(c, "log_period_s", o.log_period_s);
  CheckDuration(c, "demonstration_period_s", o.demonstration_period_s);
  if (o.time_limit_s < c.dt())
    c.Fail("time_limit_s", o.time_limit_s, "s", "is shorter than " + c.Step());
  const double rate = o.control_rate_hz;
  if (rate > c.physics_hz() * (1.0 + kWholeSlack)) {
    c.Fail("control.rate_hz", rate, "Hz",
           "is above " + c.Physics() + ": control ticks fall on physics steps");
  }
  if (c.WholeSteps(1.0 / rate) == 0) {
    const double steps = std::floor(c.physics_hz() / rate);
    c.Fail("control.rate_hz", rate, "Hz",
           fmt::format("is not the physics rate {} Hz divided by a whole number (control ticks "
                       "fall on physics steps of {}, timestep {} s): e.g. {} or {} Hz",
                       core::FormatNumber(c.physics_hz()), o.compose.stage.string(),
                       core::FormatNumber(c.dt()), core::FormatNumber(c.physics_hz() / steps),
                       core::FormatNumber(c.physics_hz() / (steps + 1))));
  }
  for (const auto& [key, channel] :
       {std::pair<const char*, const delay::ChannelOptions*>{"uplink.send_rate_hz", &o.uplink},
        {"downlink.send_rate_hz", &o.downlink}}) {
    if (channel->send_rate_hz > rate * (1.0 + kWholeSlack)) {
      c.Fail(key, channel->send_rate_hz, "Hz",
             fmt::format("is above the control rate {} Hz: packets are sent on control ticks",
                         core::FormatNumber(rate)));
    }
  }
  if (o.log_period_s < c.dt() * (1.0 - kWholeSlack)) {
    c.Fail("log_period_s", o.log_period_s, "s", "is shorter than " + c.Step());
  }
  if (c.WholeSteps(o.log_period_s) == 0) {
    c.Fail("log_period_s", o.log_period_s, "s",
           "is not a whole number of physics steps (" + c.Step() + "): rows are written on them");
  }
  if (o.video && o.video->video.fps > c.physics_hz() * (1.0 + kWholeSlack)) {
    c.Fail("video.fps", o.video->video.fps, "frames per second",
           "is above " + c.Physics() + ": frames are rendered on physics steps");
  }
  if (o.demonstration_period_s > 0.0 && o.demonstration_period_s * rate < 1.0 - kWholeSlack) {
    c.Fail("demonstration_period_s", o.demonstration_period_s, "s",
           fmt::format("is shorter than a control tick ({} s): samples are taken on control ticks",
                       core::FormatNumber(1.0 / rate)));
  }
}

void CheckStartPose(const core::ConfigNode& root, const char* key, const Eigen::VectorXd& q) {
  if (q.size() != 7 || !q.allFinite()) {
    root.Fail(fmt::format("control.{}: 7 finite joint positions expected, got {}", key, q.size()));
  }
}

}  // namespace

TrialOptions TrialOptions::Defaults(const std::filesystem::path& source_dir) {
  TrialOptions o;
  o.compose = robot::ComposeOptions::Defaults(source_dir);
  // both arms carry the tool: the master's is the handle the operator holds, and both arms then
  // have the same end-effector frames, so the mirror clutch maps start pose onto start pose
  for (robot::ArmPlacement& arm : o.compose.arms) arm.carries_tool = true;
  o.master_q0 = Eigen::Map<const Eigen::VectorXd>(kMasterStart, 7);
  o.remote_q0 = Eigen::Map<const Eigen::VectorXd>(kRemoteStart, 7);
  // the valve 6 cm nearer the robot than in the stage (which places it like the real recordings):
  // there the handle's arc lies at the edge of the remote arm's reach with the grasp pointing into
  // the wheel, and the operational-space tracker, which keeps the start posture in its null space,
  // stalls mid-turn against the hinge's damping and friction (docs/ARCHITECTURE.md, "Valve
  // placement")
  o.compose.workcell.valve_position = Eigen::Vector3d(0.59, -1.085, 0.26);
  // Singularity damping of the remote tracker from σ(J M⁻¹ Jᵀ) < 0.01 on (the library's 1e-4
  // never engages): a model's reference at the edge of the reach (SC and VFC replaying a
  // demonstration of another valve angle, Table I) straightened the elbow to its limit, the
  // undamped task-space inertia blew up and the arm whipped to 1.5 m height with thousands of
  // saturated steps; with 0.01 the same trial has no saturated step and stays below 0.31 m
  o.remote_tracker.sigma_min = 0.01;
  o.remote_tracker.damping = 0.01;
  o.uplink.send_rate_hz = 100.0;
  o.downlink.send_rate_hz = 100.0;
  return o;
}

std::string TrialOptions::remote_site() const {
  return task == teleop::TaskKind::kTarget ? "remote_tool_tip" : "remote_grasp";
}
std::string TrialOptions::master_site() const {
  return task == teleop::TaskKind::kTarget ? "master_tool_tip" : "master_grasp";
}

TrialOptions ParseTrialConfig(const core::ConfigNode& root,
                              const std::filesystem::path& source_dir) {
  root.ExpectKeys({"name", "seed", "scene", "task", "operator", "clutch", "uplink", "downlink",
                   "assistance", "control", "time_limit_s", "linger_s", "log", "log_period_s",
                   "reference", "video", "demonstration_period_s", "demonstration_frames"});
  const std::filesystem::path folder = std::filesystem::path(root.file()).parent_path();
  const std::filesystem::path base =
      folder.empty() ? std::filesystem::current_path() : std::filesystem::absolute(folder);
  TrialOptions o = TrialOptions::Defaults(source_dir);
  o.config_file = root.file();
  o.name = root.GetString("name", o.name);
  if (root.Has("seed")) o.seed = root.Child("seed").AsUint64();
  if (root.Has("scene")) {
    const core::ConfigNode scene = root.Child("scene");
    scene.ExpectKeys({"stage", "arm", "torso", "tool"});
    if (scene.Has("stage")) o.compose.stage = Resolve(base, scene.GetString("stage"));
    if (scene.Has("arm")) o.compose.arm_urdf = Resolve(base, scene.GetString("arm"));
    if (scene.Has("torso")) o.compose.torso_urdf = Resolve(base, scene.GetString("torso"));
    if (scene.Has("tool")) o.compose.tool_mjcf = Resolve(base, scene.GetString("tool"));
  }
  o.compose.workcell.valve_angle = o.valve_angle_rad;
  if (root.Has("task")) ApplyTaskConfig(root.Child("task"), &o);
  if (root.Has("operator")) ParseOperator(root.Child("operator"), &o);
  if (root.Has("clutch")) o.clutch = teleop::ParseClutchOptions(root.Child("clutch"));
  if (root.Has("uplink")) o.uplink = delay::ParseChannelOptions(root.Child("uplink"));
  if (root.Has("downlink")) o.downlink = delay::ParseChannelOptions(root.Child("downlink"));
  if (root.Has("assistance")) {
    assist::ParseAssistOptions(root.Child("assistance"), base, &o.assistance);
  }
  if (root.Has("control")) ParseControl(root.Child("control"), &o);
  CheckStartPose(root, "master_q0", o.master_q0);
  CheckStartPose(root, "remote_q0", o.remote_q0);
  o.time_limit_s = Positive(root, "time_limit_s", o.time_limit_s);
  o.linger_s = NonNegative(root, "linger_s", o.linger_s);
  internal::ParseLogOptions(root, &o);  // log: {period_s, columns} (or the older log_period_s)
  if (root.Has("reference")) o.reference_path = Resolve(base, root.GetString("reference"));
  if (root.Has("video")) ParseVideo(root.Child("video"), &o);
  o.demonstration_period_s = NonNegative(root, "demonstration_period_s", o.demonstration_period_s);
  if (root.Has("demonstration_frames")) ParseDemonstrationFrames(root, &o);
  CheckTiming(root, o);
  return o;
}

void ApplyTaskConfig(const core::ConfigNode& task, TrialOptions* o) {
  ParseTask(task, o);
  o->compose.workcell.valve_angle = o->valve_angle_rad;
  o->scripted.task = o->task;
  o->scripted.open_angle_rad = o->success.open_angle_rad;
}

TrialOptions LoadTrialConfig(const std::filesystem::path& file,
                             const std::filesystem::path& source_dir) {
  return ParseTrialConfig(core::ConfigNode::LoadFile(file), source_dir);
}

}  // namespace teleassist::experiments
