// The resolved trial config as YAML: every key with its value (and, for --print-defaults, a comment
// saying what it is), in the layout ParseTrialConfig reads.
#include <numbers>
#include <sstream>

#include "teleassist/core/csv.hpp"
#include "teleassist/core/yaml_writer.hpp"
#include "teleassist/experiments/trial.hpp"

namespace teleassist::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
using core::YamlWriter;

void EmitChannel(YamlWriter& w, const char* key, const delay::ChannelOptions& c,
                 const char* comment) {
  w.Begin(key, comment);
  w.Number("delay_s", c.delay_s, "fixed one-way latency (s)");
  w.Number("jitter_s", c.jitter_s, "extra latency, uniform in [0, jitter_s] (s)");
  w.Number("loss", c.loss, "mean packet-loss probability [0, 1)");
  w.Number("burst_length", c.burst_length,
           "mean run of consecutive losses (packets), 1 = independent");
  w.Number("send_rate_hz", c.send_rate_hz, "packets per second");
  w.Bool("in_order", c.in_order, "FIFO delivery (true) or each packet on its own time");
  w.End();
}

void EmitSchedule(YamlWriter& w, const std::vector<operators::ModeSwitch>& schedule) {
  std::string flow = "[";
  for (const operators::ModeSwitch& s : schedule) {
    if (flow.size() > 1) flow += ", ";
    flow += "{";
    if (s.time_s >= 0) flow += "time_s: " + core::FormatNumber(s.time_s) + ", ";
    if (!s.after_phase.empty()) flow += "after: " + s.after_phase + ", ";
    flow += "mode: " + std::string(assist::Engine::ModeName(s.mode)) + "}";
  }
  w.Raw("schedule", flow + "]",
        "mode switches: [{time_s: 2.0, mode: sc}, {after: approach, mode: ac}]");
}

void EmitBehaviour(YamlWriter& w, const operators::ScriptedOptions& s, bool population) {
  const operators::FittsOptions& f = s.fitts;
  w.Begin("fitts", "timing fitts: MT = a + b log2(D / W + 1) per stroke, W the via-point's width");
  if (!population) {
    w.Number("a_s", f.a_s, "intercept a (s)");
    w.Number("b_s_per_bit", f.b_s_per_bit, "slope b (s/bit): 1 / information rate");
  }
  w.Number("approach_width_m", f.approach_width_m, "W of the approach point");
  w.Number("grasp_width_m", f.grasp_width_m, "W of the handle (valve reach)");
  w.Number("insert_width_m", f.insert_width_m, "W of the target (insert)");
  w.Number("orientation_width_deg", f.orientation_width_rad / kDeg,
           "W in orientation of the tool (target task)");
  w.Number("grip_width_deg", f.grip_width_rad / kDeg, "W in orientation of the grip (valve task)");
  w.Number("turn_width_deg", f.turn_width_rad / kDeg, "W of the valve's open angle");
  w.End();
  const operators::AdaptationOptions& a = s.adaptation;
  w.Begin("adaptation", "stops correcting when the remote does not follow its strokes");
  if (!population) {
    w.Int("unfollowed_strokes", a.unfollowed_strokes,
          "adapts after this many strokes the remote did not follow (0: never)");
  }
  w.Number("follow_ratio", a.follow_ratio,
           "a stroke counts as followed when the remote went this fraction of it");
  w.End();
  w.Begin("failed_state", "sees the task not done: retries, or gives up (the trial ends)");
  if (!population) w.Bool("enabled", s.failed_state.enabled, "off: today's operator");
  w.Int("retries", s.failed_state.retries, "new attempts after the first");
  w.End();
}

// with an enabled population, the keys it sets for each member are left out (population.hpp)
void EmitScripted(YamlWriter& w, const operators::ScriptedOptions& s, bool population) {
  w.Begin("scripted", "a model of a person doing the task from what they perceive");
  w.Begin("perception", "what the operator believes wrongly about the remote scene");
  w.Number("valve_angle_deg", s.perception.valve_angle_rad / kDeg,
           "perceived valve angle − true (deg)");
  w.Vector("target_position", s.perception.target_position, "perceived target − true (m)");
  w.Vector("target_rotation_deg", s.perception.target_rotation,
           "rotation vector applied to the target (deg)", 1.0 / kDeg);
  w.End();
  if (!population) {
    w.String("acceptance", std::string(operators::AcceptanceName(s.acceptance)),
             "insist: its command reaching its belief; view: what the feedback shows");
    w.String("timing", std::string(operators::TimingName(s.timing)),
             "speed: the speeds below; fitts: Fitts' law from each via-point's width");
  }
  w.Number("speed_m_s", s.speed_m_s, "timing speed: mean hand speed of a stroke");
  w.Number("angular_speed_rad_s", s.angular_speed_rad_s,
           "timing speed: mean hand rotation speed of a stroke");
  w.Number("min_move_s", s.min_move_s, "timing speed: shortest stroke (s)");
  w.Number("turn_speed_rad_s", s.turn_speed_rad_s, "timing speed: valve turning speed");
  w.Number("approach_distance_m", s.approach_distance_m,
           "approach pose offset along the grasp / tool axis");
  w.Number("tolerance_m", s.tolerance_m,
           "timing speed: perceived error that triggers a corrective stroke (fitts: W / 2)");
  w.Number("tolerance_rad", s.tolerance_rad,
           "same in orientation, and in valve angle after a turn");
  if (!population) {
    w.Number("reaction_s", s.reaction_s,
             "from a view to the stroke it prompts (timing speed: the first only)");
  }
  w.Number("settle_s", s.settle_s, "feedback must be this recent past a stroke's end");
  w.Number("rest_speed_m_s", s.rest_speed_m_s,
           "timing fitts, or adapted: judges once the remote looks slower than this");
  w.Number("rest_rate_rad_s", s.rest_rate_rad_s, "and turns slower than this");
  w.Number("patience_s", s.patience_s, "or this long after it could first judge (s)");
  w.Int("max_corrections", s.max_corrections, "corrective strokes per via-point");
  w.Number("grasp_timeout_s", s.grasp_timeout_s, "wait for the grasp to show, past the round trip");
  w.Number("relearn_factor", s.relearn_factor,
           "perception error × this after a failed attempt (and, acceptance view, a correction)");
  EmitBehaviour(w, s, population);
  if (!population) {
    w.Begin("imprecision", "human imprecision, seeded");
    w.Number("endpoint_scatter_m", s.imprecision.endpoint_scatter_m,
             "std of a stroke's end position per axis (timing fitts: 0, W / 5.79 instead)");
    w.Number("endpoint_scatter_rad", s.imprecision.endpoint_scatter_rad,
             "std of a stroke's end orientation per axis");
    w.Number("tremor_rms_m", s.imprecision.tremor_rms_m, "RMS tremor displacement");
    w.Number("tremor_frequency_hz", s.imprecision.tremor_frequency_hz, "centre of the tremor band");
    w.Number("speed_variation", s.imprecision.speed_variation,
             "std of log(stroke duration factor)");
    w.End();
  }
  EmitSchedule(w, s.schedule);
  w.End();
}

void EmitRange(YamlWriter& w, const char* key, const operators::Range& r, const char* comment) {
  Eigen::Vector2d v(r.lo, r.hi);
  w.Vector(key, v, comment);
}

void EmitPopulation(YamlWriter& w, const operators::PopulationOptions& p) {
  w.Begin("population",
          "N seeded operators of one behaviour family (docs/OPERATOR.md); the trial runs one");
  w.Bool("enabled", p.enabled, "on: operator.scripted is the member's (keys it sets left out)");
  w.Int("seed", static_cast<long>(p.seed), "seed of the members' draws");
  w.Int("size", p.size, "members 0 … size − 1");
  w.Int("member", p.member, "the member this trial runs");
  w.String("family", std::string(operators::FamilyName(p.family)),
           "accepting (what it sees, adapts) or insisting (its belief, never adapts)");
  EmitRange(w, "fitts_a_s", p.fitts_a_s, "uniform range of Fitts' intercept a (s)");
  EmitRange(w, "fitts_b_s_per_bit", p.fitts_b_s_per_bit, "of Fitts' slope b (s/bit)");
  EmitRange(w, "reaction_s", p.reaction_s, "of the simple reaction time (s)");
  EmitRange(w, "tremor_rms_m", p.tremor_rms_m, "of the physiological tremor's RMS (m)");
  EmitRange(w, "tremor_frequency_hz", p.tremor_frequency_hz, "of its frequency (Hz)");
  EmitRange(w, "unfollowed_strokes", p.unfollowed_strokes,
            "accepting: adapts after this many unfollowed strokes (integers)");
  w.End();
}

void EmitRecorded(YamlWriter& w, const operators::RecordedOptions& r) {
  w.Begin("recorded",
          "replays a CSV of hand poses (demonstration format, optional gripper and mode)");
  w.String("file", r.file.string(), "the recording (relative to this file's folder)");
  w.Number("start_s", r.start_s, "hold the first pose this long");
  w.Number("time_scale", r.time_scale, "playback speed (0.5: half speed)");
  w.String("interpolation", r.hold ? "hold" : "linear",
           "linear (slerp) between samples, or hold (sample-and-hold, zero twist)");
  EmitSchedule(w, r.schedule);
  w.String("gripper", r.derive_gripper ? "derive" : "column",
           "column: the file's (open without one); derive: from the path when the file has none");
  if (r.derive_gripper) {
    if (!r.frames.empty()) w.String("frames", r.frames.string(), "frame 1 the handle, 2 open");
    w.Int("demo", r.demo, "its demonstration in frames (0: N of demo_N.csv)");
    w.Begin("dwell", "the hand dwells: this slow, this long, this near frame 1 or 2");
    w.Number("speed_m_s", r.derivation.speed_m_s);
    w.Number("time_s", r.derivation.dwell_s);
    w.Number("distance_m", r.derivation.distance_m);
    w.End();
  }
  w.String("posture", r.posture_from_path ? "path" : "config",
           "config: control's start poses; path: the posture the recorded path implies (IK)");
  w.End();
}

void EmitPoseOption(YamlWriter& w, const char* key, const std::optional<Eigen::Vector3d>& p,
                    const std::optional<Eigen::Vector4d>& q, const char* comment) {
  if (!p && !q) return;
  w.Begin(key, comment);
  if (p) w.Vector("position", *p);
  if (q) w.Vector("orientation", *q);
  w.End();
}

void EmitTask(YamlWriter& w, const TrialOptions& o) {
  w.Begin("task", "the task and its ACTUAL configuration (the operator may perceive it wrongly)");
  w.String("kind", std::string(teleop::TaskName(o.task)), "valve or target");
  w.Number("valve_angle_deg", o.valve_angle_rad / kDeg, "initial valve angle (0 = open)");
  w.Number("open_angle_deg", o.success.open_angle_rad / kDeg,
           "the valve counts as open at this angle");
  const robot::WorkcellOptions& wc = o.compose.workcell;
  EmitPoseOption(w, "valve", wc.valve_position, wc.valve_orientation,
                 "valve axis frame (default: the stage's)");
  EmitPoseOption(w, "target", wc.target_position, wc.target_orientation,
                 "screwdriver target (default: the stage's)");
  w.Begin("success");
  w.Number("position_tolerance_m", o.success.position_tolerance_m, "target: tool tip within this");
  w.Number("axis_tolerance_deg", o.success.axis_tolerance_rad / kDeg,
           "target: tool axis within this");
  w.Number("angle_tolerance_deg", o.success.angle_tolerance_rad / kDeg, "valve: open within this");
  w.End();
  w.Number("grasp_tolerance_m", o.grasp_tolerance_m,
           "the grasp engages when the gripper closes this near the handle");
  w.Number("grasp_window_s", o.grasp_window_s,
           "the fingers' closing time: later, a closed gripper grasps nothing");
  w.End();
}

void EmitControl(YamlWriter& w, const TrialOptions& o) {
  w.Begin("control", "rates, tracker and drive");
  w.Number("rate_hz", o.control_rate_hz,
           "operator, master drive and remote controller rate (physics: 1 kHz)");
  w.Number("tracking_std_m", o.tracking_std_m,
           "direct control: reference σ on position (LQR Q = Σ⁻¹)");
  w.Number("tracking_std_deg", o.tracking_std_rad / kDeg, "and on orientation");
  w.Number("lqr_r", o.lqr_r, "R = r·I of the remote LQR");
  w.Begin("master_drive", "impedance that moves the master hand toward the operator's");
  w.Vector("stiffness", o.master_drive.stiffness, "N/m ×3, N·m/rad ×3");
  w.Vector("damping", o.master_drive.damping, "N·s/m ×3, N·m·s/rad ×3");
  w.Number("joint_damping", o.master_drive.joint_damping, "N·m·s/rad");
  w.End();
  const control::OperationalSpaceOptions& t = o.remote_tracker;
  w.Begin("remote_tracker", "the remote arm's operational-space tracker");
  w.Number("sigma_min", t.sigma_min,
           "eigenvalue of J M⁻¹ Jᵀ below which the task-space inertia is damped");
  w.Number("damping", t.damping, "damping λ at eigenvalue 0");
  w.Number("posture_frequency_rad_s", t.posture_frequency, "null-space posture PD (0: off)");
  w.Number("posture_damping_ratio", t.posture_damping_ratio, "its damping ratio");
  w.Number("limit_margin_rad", t.limit_margin, "joint-limit repulsion starts this near a limit");
  w.Number("limit_stiffness", t.limit_stiffness, "its stiffness (N·m/rad)");
  w.Number("speed_limit_fraction", t.speed_limit_fraction,
           "brake a joint above this fraction of its published speed limit (0: off)");
  w.Number("speed_limit_gain_1_s", t.speed_limit_gain, "the brake's rate (1/s)");
  w.End();
  w.Vector("master_q0", o.master_q0, "start pose of the master (left) arm (rad)");
  w.Vector("remote_q0", o.remote_q0, "start pose of the remote (right) arm (rad)");
  w.Vector("remote_posture", o.remote_posture.size() == 7 ? o.remote_posture : o.remote_q0,
           "null-space posture target of the remote tracker (rad)");
  w.End();
}

std::string Emit(const TrialOptions& o, bool comments) {
  YamlWriter w(comments);
  w.String("name", o.name, "label of the trial");
  w.Raw("seed", std::to_string(o.seed), "seed of every random choice (operator, delay lines)");
  w.Begin("scene", "composition of the workcell (paths relative to this file's folder)");
  w.String("stage", o.compose.stage.string());
  w.String("arm", o.compose.arm_urdf.string());
  w.String("torso", o.compose.torso_urdf.string());
  w.String("tool", o.compose.tool_mjcf.string());
  w.End();
  EmitTask(w, o);
  w.Begin("operator", "who drives the master arm");
  w.String("kind", o.operator_kind == OperatorKind::kScripted ? "scripted" : "recorded",
           "scripted or recorded");
  EmitScripted(w, o.scripted, o.population.enabled);
  EmitPopulation(w, o.population);
  if (o.operator_kind == OperatorKind::kRecorded) EmitRecorded(w, o.recorded);
  w.End();
  w.Begin("clutch", "master hand → remote end-effector");
  w.Bool("mirror", o.clutch.mirror, "reflect through the robot's sagittal plane");
  w.Begin("offset", "rigid offset applied after the mirror");
  w.Vector("position", o.clutch.offset.p);
  w.Vector("orientation", o.clutch.offset.q);
  w.End();
  w.Vector("tool", o.clutch.tool, "fixed rotation of the remote end-effector frame (w x y z)");
  w.End();
  EmitChannel(w, "uplink", o.uplink, "operator → remote delay line");
  EmitChannel(w, "downlink", o.downlink, "remote → operator delay line");
  assist::EmitAssistOptions(w, o.assistance);
  EmitControl(w, o);
  w.Number("time_limit_s", o.time_limit_s, "the trial ends here at the latest (s)");
  w.Number("linger_s", o.linger_s, "keep running this long after success (s)");
  w.Begin("log", "trajectory.csv");
  w.Number("period_s", o.log_period_s, "one row every this much simulated time");
  std::string columns = "[";
  for (const std::string& c : o.log_columns) {
    columns += columns.size() > 1 ? ", \"" : "\"";
    for (const char ch : c)
      columns += ch == '"' || ch == '\\' ? std::string("\\") + ch : std::string(1, ch);
    columns += '"';
  }
  w.Raw("columns", columns + "]",
        "names or patterns ('*': any run of characters), e.g. [ee_*, valve_angle]; t always");
  w.End();
  if (!o.reference_path.empty()) {
    w.String("reference", o.reference_path.string(), "path to compare with");
  }
  w.Number("demonstration_period_s", o.demonstration_period_s,
           "> 0: also write demonstration.csv and frames.csv at this period");
  if (!o.demonstration_frames.empty()) {
    std::string flow = "[";
    for (std::size_t j = 0; j < o.demonstration_frames.size(); ++j) {
      flow += (j ? ", " : "") + o.demonstration_frames[j];
    }
    w.Raw("demonstration_frames", flow + "]",
          "frames the demonstration records (static: frames.csv, moving: frames_moving.csv)");
  }
  w.Begin("video", "offscreen video (opt-in: rendering dominates a trial's cost)");
  const TrialVideo video = o.video.value_or(TrialVideo{});
  w.Bool("enabled", o.video.has_value());
  w.String("camera", o.video ? video.render.camera : std::string("overview"));
  w.Int("width", video.render.width);
  w.Int("height", video.render.height);
  w.Int("fps", video.video.fps);
  w.Bool("png_frames", o.png_frames, "also write frames/NNNNNN.png");
  w.End();
  return w.Text();
}

}  // namespace

std::string ResolvedConfigYaml(const TrialOptions& options) { return Emit(options, false); }

std::string DefaultConfigYaml(const std::filesystem::path& source_dir) {
  return "# teleassist trial config: every key with its default (teleassist trial "
         "--print-defaults).\n"
         "# Unknown keys are errors. Paths are relative to this file's folder.\n" +
         Emit(TrialOptions::Defaults(source_dir), true);
}

}  // namespace teleassist::experiments
