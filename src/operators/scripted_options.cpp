// The scripted operator's options: range checks (ValidateScriptedOptions) and the `scripted:`
// config section (ParseScriptedOptions). The operator's state machine is in scripted_operator.cpp.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "teleassist/core/config.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/operators/scripted_operator.hpp"

namespace teleassist::operators {
namespace {

constexpr double kDeg = M_PI / 180.0;

constexpr const char* kTargetPhases[] = {"approach", "insert", "done"};
constexpr const char* kValvePhases[] = {"approach", "reach",   "grasp", "turn",
                                        "release",  "retreat", "done"};

// an out-of-range option: its key within the section (`fitts.a_s` for a nested one) and why
struct Problem {
  std::string key;
  std::string what;
};

std::string Got(double v) { return ", got " + core::FormatNumber(v); }
bool Positive(double v) { return v > 0.0 && std::isfinite(v); }
bool NonNegative(double v) { return v >= 0.0 && std::isfinite(v); }

Problem CheckMotion(const ScriptedOptions& o) {
  if (!Positive(o.speed_m_s)) return {"speed_m_s", "must be a speed > 0 m/s" + Got(o.speed_m_s)};
  if (!Positive(o.angular_speed_rad_s)) {
    return {"angular_speed_rad_s", "must be a rate > 0 rad/s" + Got(o.angular_speed_rad_s)};
  }
  if (!NonNegative(o.min_move_s))
    return {"min_move_s", "must be a time >= 0 s" + Got(o.min_move_s)};
  if (!Positive(o.turn_speed_rad_s)) {
    return {"turn_speed_rad_s", "must be a rate > 0 rad/s" + Got(o.turn_speed_rad_s)};
  }
  if (!NonNegative(o.approach_distance_m)) {
    return {"approach_distance_m", "must be a distance >= 0 m" + Got(o.approach_distance_m)};
  }
  if (!Positive(o.tolerance_m))
    return {"tolerance_m", "must be a distance > 0 m" + Got(o.tolerance_m)};
  if (!Positive(o.tolerance_rad)) {
    return {"tolerance_rad", "must be an angle > 0 rad" + Got(o.tolerance_rad)};
  }
  if (!NonNegative(o.reaction_s))
    return {"reaction_s", "must be a time >= 0 s" + Got(o.reaction_s)};
  if (!NonNegative(o.settle_s)) return {"settle_s", "must be a time >= 0 s" + Got(o.settle_s)};
  if (!Positive(o.rest_speed_m_s)) {
    return {"rest_speed_m_s", "must be a speed > 0 m/s" + Got(o.rest_speed_m_s)};
  }
  if (!Positive(o.rest_rate_rad_s)) {
    return {"rest_rate_rad_s", "must be a rate > 0 rad/s" + Got(o.rest_rate_rad_s)};
  }
  if (!NonNegative(o.patience_s))
    return {"patience_s", "must be a time >= 0 s" + Got(o.patience_s)};
  if (o.max_corrections < 0) {
    return {"max_corrections", "must be >= 0, got " + std::to_string(o.max_corrections)};
  }
  if (!NonNegative(o.grasp_timeout_s)) {
    return {"grasp_timeout_s", "must be a time >= 0 s" + Got(o.grasp_timeout_s)};
  }
  if (!(o.relearn_factor >= 0.0 && o.relearn_factor <= 1.0)) {
    return {"relearn_factor", "must be in [0, 1]" + Got(o.relearn_factor)};
  }
  if (!std::isfinite(o.open_angle_rad)) return {"open_angle_rad", "must be finite"};
  return {};
}

Problem CheckBehaviour(const ScriptedOptions& o) {
  const FittsOptions& f = o.fitts;
  if (!NonNegative(f.a_s)) return {"fitts.a_s", "must be a time >= 0 s" + Got(f.a_s)};
  if (!Positive(f.b_s_per_bit)) {
    return {"fitts.b_s_per_bit", "must be > 0 s/bit" + Got(f.b_s_per_bit)};
  }
  const std::pair<const char*, double> widths[] = {{"fitts.approach_width_m", f.approach_width_m},
                                                   {"fitts.grasp_width_m", f.grasp_width_m},
                                                   {"fitts.insert_width_m", f.insert_width_m}};
  for (const auto& [key, w] : widths) {
    if (!Positive(w)) return {key, "must be a width > 0 m" + Got(w)};
  }
  if (!Positive(f.orientation_width_rad)) {
    return {"fitts.orientation_width_deg",
            "must be an angle > 0°" + Got(f.orientation_width_rad / kDeg)};
  }
  if (!Positive(f.grip_width_rad)) {
    return {"fitts.grip_width_deg", "must be an angle > 0°" + Got(f.grip_width_rad / kDeg)};
  }
  if (!Positive(f.turn_width_rad)) {
    return {"fitts.turn_width_deg", "must be an angle > 0°" + Got(f.turn_width_rad / kDeg)};
  }
  if (o.adaptation.unfollowed_strokes < 0) {
    return {"adaptation.unfollowed_strokes", "must be >= 0 (0: never adapts), got " +
                                                 std::to_string(o.adaptation.unfollowed_strokes)};
  }
  if (!(o.adaptation.follow_ratio > 0.0 && o.adaptation.follow_ratio <= 1.0)) {
    return {"adaptation.follow_ratio", "must be in (0, 1]" + Got(o.adaptation.follow_ratio)};
  }
  if (o.failed_state.retries < 0) {
    return {"failed_state.retries", "must be >= 0, got " + std::to_string(o.failed_state.retries)};
  }
  return {};
}

Problem CheckImprecision(const ScriptedOptions& o) {
  const ImprecisionOptions& i = o.imprecision;
  if (!NonNegative(i.endpoint_scatter_m)) {
    return {"imprecision.endpoint_scatter_m", "must be a std >= 0 m" + Got(i.endpoint_scatter_m)};
  }
  if (!NonNegative(i.endpoint_scatter_rad)) {
    return {"imprecision.endpoint_scatter_rad",
            "must be a std >= 0 rad" + Got(i.endpoint_scatter_rad)};
  }
  if (o.timing == Timing::kFitts && (i.endpoint_scatter_m > 0.0 || i.endpoint_scatter_rad > 0.0)) {
    return {i.endpoint_scatter_m > 0.0 ? "imprecision.endpoint_scatter_m"
                                       : "imprecision.endpoint_scatter_rad",
            "must be 0 with timing fitts: the end point then scatters by the via-point's width "
            "(σ = W / 5.79 per axis, fitts.*_width_*)"};
  }
  if (!NonNegative(i.tremor_rms_m)) {
    return {"imprecision.tremor_rms_m", "must be an RMS >= 0 m" + Got(i.tremor_rms_m)};
  }
  if (!Positive(i.tremor_frequency_hz)) {
    return {"imprecision.tremor_frequency_hz",
            "must be a frequency > 0 Hz" + Got(i.tremor_frequency_hz)};
  }
  if (!NonNegative(i.speed_variation)) {
    return {"imprecision.speed_variation", "must be a std >= 0" + Got(i.speed_variation)};
  }
  if (!o.perception.target_position.allFinite() || !o.perception.target_rotation.allFinite() ||
      !std::isfinite(o.perception.valve_angle_rad)) {
    return {"perception", "must be finite"};
  }
  return {};
}

Problem Check(const ScriptedOptions& o) {
  for (Problem (*check)(const ScriptedOptions&) : {CheckMotion, CheckBehaviour, CheckImprecision}) {
    Problem p = check(o);
    if (!p.key.empty()) return p;
  }
  return {};
}

void ParsePerception(const core::ConfigNode& p, ScriptedOptions* o) {
  p.ExpectKeys({"valve_angle_deg", "target_position", "target_rotation_deg"});
  o->perception.valve_angle_rad = p.GetDouble("valve_angle_deg", 0.0) * kDeg;
  if (p.Has("target_position")) o->perception.target_position = p.GetVector("target_position", 3);
  if (p.Has("target_rotation_deg")) {
    o->perception.target_rotation = p.GetVector("target_rotation_deg", 3) * kDeg;
  }
}

template <class Enum>
Enum ParseName(const core::ConfigNode& node, const std::string& key, Enum fallback,
               std::string_view (*name)(Enum), std::initializer_list<Enum> values) {
  if (!node.Has(key)) return fallback;
  const std::string given = node.GetString(key);
  std::string list;
  for (Enum v : values) {
    if (name(v) == given) return v;
    list += (list.empty() ? "" : ", ") + std::string(name(v));
  }
  node.Child(key).Fail("unknown " + key + " '" + given + "' (expected one of: " + list + ")");
}

void ParseBehaviour(const core::ConfigNode& node, ScriptedOptions* o) {
  o->acceptance = ParseName(node, "acceptance", o->acceptance, AcceptanceName,
                            {Acceptance::kInsist, Acceptance::kView});
  o->timing = ParseName(node, "timing", o->timing, TimingName, {Timing::kSpeed, Timing::kFitts});
  if (node.Has("fitts") && !node.Child("fitts").IsNull()) {
    const core::ConfigNode f = node.Child("fitts");
    f.ExpectKeys({"a_s", "b_s_per_bit", "approach_width_m", "grasp_width_m", "insert_width_m",
                  "orientation_width_deg", "grip_width_deg", "turn_width_deg"});
    FittsOptions& m = o->fitts;
    m.a_s = f.GetDouble("a_s", m.a_s);
    m.b_s_per_bit = f.GetDouble("b_s_per_bit", m.b_s_per_bit);
    m.approach_width_m = f.GetDouble("approach_width_m", m.approach_width_m);
    m.grasp_width_m = f.GetDouble("grasp_width_m", m.grasp_width_m);
    m.insert_width_m = f.GetDouble("insert_width_m", m.insert_width_m);
    m.orientation_width_rad =
        f.GetDouble("orientation_width_deg", m.orientation_width_rad / kDeg) * kDeg;
    m.grip_width_rad = f.GetDouble("grip_width_deg", m.grip_width_rad / kDeg) * kDeg;
    m.turn_width_rad = f.GetDouble("turn_width_deg", m.turn_width_rad / kDeg) * kDeg;
  }
  if (node.Has("adaptation") && !node.Child("adaptation").IsNull()) {
    const core::ConfigNode a = node.Child("adaptation");
    a.ExpectKeys({"unfollowed_strokes", "follow_ratio"});
    AdaptationOptions& m = o->adaptation;
    m.unfollowed_strokes = a.GetInt("unfollowed_strokes", m.unfollowed_strokes);
    m.follow_ratio = a.GetDouble("follow_ratio", m.follow_ratio);
  }
  if (node.Has("failed_state") && !node.Child("failed_state").IsNull()) {
    const core::ConfigNode s = node.Child("failed_state");
    s.ExpectKeys({"enabled", "retries"});
    o->failed_state.enabled = s.GetBool("enabled", o->failed_state.enabled);
    o->failed_state.retries = s.GetInt("retries", o->failed_state.retries);
  }
}

void ParseImprecision(const core::ConfigNode& i, ImprecisionOptions* m) {
  i.ExpectKeys({"endpoint_scatter_m", "endpoint_scatter_rad", "tremor_rms_m", "tremor_frequency_hz",
                "speed_variation"});
  m->endpoint_scatter_m = i.GetDouble("endpoint_scatter_m", m->endpoint_scatter_m);
  m->endpoint_scatter_rad = i.GetDouble("endpoint_scatter_rad", m->endpoint_scatter_rad);
  m->tremor_rms_m = i.GetDouble("tremor_rms_m", m->tremor_rms_m);
  m->tremor_frequency_hz = i.GetDouble("tremor_frequency_hz", m->tremor_frequency_hz);
  m->speed_variation = i.GetDouble("speed_variation", m->speed_variation);
}

}  // namespace

std::string_view AcceptanceName(Acceptance a) { return a == Acceptance::kView ? "view" : "insist"; }

std::string_view TimingName(Timing t) { return t == Timing::kFitts ? "fitts" : "speed"; }

void ValidateScriptedOptions(const ScriptedOptions& options) {
  const Problem p = Check(options);
  if (!p.key.empty()) throw std::invalid_argument("ScriptedOperator: " + p.key + " " + p.what);
  const std::vector<std::string> phases = ScriptedPhaseNames(options.task);
  for (const ModeSwitch& s : options.schedule) {
    if (s.after_phase.empty()) {
      if (!(s.time_s >= 0.0)) {
        throw std::invalid_argument("ScriptedOperator: a mode switch needs time_s >= 0 or after");
      }
    } else if (std::find(phases.begin(), phases.end(), s.after_phase) == phases.end()) {
      throw std::invalid_argument("ScriptedOperator: a mode switch after unknown phase '" +
                                  s.after_phase + "'");
    }
  }
}

std::vector<std::string> ScriptedPhaseNames(teleop::TaskKind task) {
  if (task == teleop::TaskKind::kTarget) {
    return {std::begin(kTargetPhases), std::end(kTargetPhases)};
  }
  return {std::begin(kValvePhases), std::end(kValvePhases)};
}

ScriptedOptions ParseScriptedOptions(const core::ConfigNode& node, teleop::TaskKind task,
                                     const teleop::ModeNames& modes) {
  ScriptedOptions o;
  o.task = task;
  if (node.IsNull()) return o;
  node.ExpectKeys({"perception",
                   "acceptance",
                   "timing",
                   "speed_m_s",
                   "angular_speed_rad_s",
                   "min_move_s",
                   "turn_speed_rad_s",
                   "fitts",
                   "approach_distance_m",
                   "tolerance_m",
                   "tolerance_rad",
                   "reaction_s",
                   "settle_s",
                   "rest_speed_m_s",
                   "rest_rate_rad_s",
                   "patience_s",
                   "max_corrections",
                   "grasp_timeout_s",
                   "relearn_factor",
                   "adaptation",
                   "failed_state",
                   "imprecision",
                   "schedule"});
  if (node.Has("perception") && !node.Child("perception").IsNull()) {
    ParsePerception(node.Child("perception"), &o);
  }
  ParseBehaviour(node, &o);
  o.speed_m_s = node.GetDouble("speed_m_s", o.speed_m_s);
  o.angular_speed_rad_s = node.GetDouble("angular_speed_rad_s", o.angular_speed_rad_s);
  o.min_move_s = node.GetDouble("min_move_s", o.min_move_s);
  o.turn_speed_rad_s = node.GetDouble("turn_speed_rad_s", o.turn_speed_rad_s);
  o.approach_distance_m = node.GetDouble("approach_distance_m", o.approach_distance_m);
  o.tolerance_m = node.GetDouble("tolerance_m", o.tolerance_m);
  o.tolerance_rad = node.GetDouble("tolerance_rad", o.tolerance_rad);
  o.reaction_s = node.GetDouble("reaction_s", o.reaction_s);
  o.settle_s = node.GetDouble("settle_s", o.settle_s);
  o.rest_speed_m_s = node.GetDouble("rest_speed_m_s", o.rest_speed_m_s);
  o.rest_rate_rad_s = node.GetDouble("rest_rate_rad_s", o.rest_rate_rad_s);
  o.patience_s = node.GetDouble("patience_s", o.patience_s);
  o.max_corrections = node.GetInt("max_corrections", o.max_corrections);
  o.grasp_timeout_s = node.GetDouble("grasp_timeout_s", o.grasp_timeout_s);
  o.relearn_factor = node.GetDouble("relearn_factor", o.relearn_factor);
  if (node.Has("imprecision") && !node.Child("imprecision").IsNull()) {
    ParseImprecision(node.Child("imprecision"), &o.imprecision);
  }
  const Problem problem = Check(o);
  // at its key when the file gives it (`fitts.a_s`: under `fitts:`), else at the section
  if (!problem.key.empty()) node.FailAtKey(problem.key, problem.what);
  if (node.Has("schedule"))
    o.schedule = ParseModeSchedule(node.Child("schedule"), ScriptedPhaseNames(task), modes);
  return o;
}

}  // namespace teleassist::operators
