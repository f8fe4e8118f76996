// The `assistance:` section of a trial config: parse and emit (engine.hpp).
#include <fmt/format.h>

#include "teleassist/assist/engine.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/yaml_writer.hpp"

namespace teleassist::assist {
namespace {

std::filesystem::path Resolve(const std::filesystem::path& base, const std::string& file) {
  const std::filesystem::path p(file);
  return (p.is_absolute() ? p : base / p).lexically_normal();
}

double Positive(const core::ConfigNode& node, const char* key, double fallback) {
  const double v = node.GetDouble(key, fallback);
  if (!(v > 0.0) || !std::isfinite(v)) node.Child(key).Fail("must be > 0");
  return v;
}

double NonNegative(const core::ConfigNode& node, const char* key, double fallback) {
  const double v = node.GetDouble(key, fallback);
  if (!(v >= 0.0) || !std::isfinite(v)) node.Child(key).Fail("must be >= 0");
  return v;
}

int KnownMode(const core::ConfigNode& node, const std::string& name) {
  const int index = FindPolicy(name);
  if (index < 0) node.Fail("unknown mode '" + name + "' (known: " + PolicyNames() + ")");
  return index;
}

void ParseModels(const core::ConfigNode& list, const std::filesystem::path& base,
                 AssistOptions* o) {
  o->models.clear();
  for (const core::ConfigNode& entry : list.Elements()) {
    entry.ExpectKeys({"task", "model", "phase_model"});
    TaskModelFiles files;
    const std::string task = entry.GetString("task");
    const std::optional<teleop::TaskKind> kind = teleop::ParseTask(task);
    if (!kind) entry.Child("task").Fail("unknown task '" + task + "' (expected valve or target)");
    files.task = *kind;
    for (const TaskModelFiles& other : o->models) {
      if (other.task == files.task) entry.Child("task").Fail("a second model for task " + task);
    }
    if (entry.Has("model")) {
      files.model = Resolve(base, entry.GetString("model"));
      files.model_place = entry.Child("model").Place();
    }
    if (entry.Has("phase_model")) {
      files.phase_model = Resolve(base, entry.GetString("phase_model"));
      files.phase_model_place = entry.Child("phase_model").Place();
    }
    if (files.model.empty() && files.phase_model.empty()) entry.Fail("needs model or phase_model");
    o->models.push_back(files);
  }
}

void ParseSchedule(const core::ConfigNode& list, AssistOptions* o) {
  o->schedule.clear();
  double last = -1.0;
  for (const core::ConfigNode& entry : list.Elements()) {
    entry.ExpectKeys({"time_s", "mode"});
    ScheduledSwitch s;
    s.time_s = NonNegative(entry, "time_s", 0.0);
    if (s.time_s < last) entry.Child("time_s").Fail("schedule times must not decrease");
    last = s.time_s;
    s.mode = entry.GetString("mode");
    KnownMode(entry.Child("mode"), s.mode);
    o->schedule.push_back(s);
  }
}

void ParseLimits(const core::ConfigNode& node, LimitOptions* l) {
  node.ExpectKeys(
      {"enabled", "reach_tolerance_m", "stall_window_s", "stall_distance_m", "stall_motion_m"});
  l->enabled = node.GetBool("enabled", l->enabled);
  l->reach_tolerance_m = Positive(node, "reach_tolerance_m", l->reach_tolerance_m);
  l->stall_window_s = Positive(node, "stall_window_s", l->stall_window_s);
  l->stall_distance_m = Positive(node, "stall_distance_m", l->stall_distance_m);
  l->stall_motion_m = Positive(node, "stall_motion_m", l->stall_motion_m);
}

}  // namespace

AssistOptions AssistOptions::Defaults() {
  AssistOptions o;
  for (const PolicyRegistration& r : Policies()) o.policies.push_back(r.parse(nullptr));
  return o;
}

void ParseAssistOptions(const core::ConfigNode& node, const std::filesystem::path& base,
                        AssistOptions* o) {
  std::vector<std::string> keys = {"mode",
                                   "models",
                                   "schedule",
                                   "blend_s",
                                   "support_bound",
                                   "workspace",
                                   "recognize_task",
                                   "recognition_memory_s",
                                   "delay_aware",
                                   "lqt",
                                   "max_acceleration",
                                   "start_task",
                                   "frame_weighting",
                                   "limits"};
  for (const PolicyRegistration& r : Policies()) keys.emplace_back(r.name);
  node.ExpectKeys(keys);
  if (o->policies.size() != Policies().size()) *o = AssistOptions::Defaults();
  if (node.Has("mode")) {
    o->mode = node.GetString("mode");
    KnownMode(node.Child("mode"), o->mode);
  }
  if (node.Has("models")) ParseModels(node.Child("models"), base, o);
  if (node.Has("schedule")) ParseSchedule(node.Child("schedule"), o);
  o->blend_s = NonNegative(node, "blend_s", o->blend_s);
  o->support_bound = Positive(node, "support_bound", o->support_bound);
  if (node.Has("workspace")) {
    const core::ConfigNode w = node.Child("workspace");
    w.ExpectKeys({"min", "max"});
    o->workspace_min = w.GetVector("min", Eigen::VectorXd(o->workspace_min));
    o->workspace_max = w.GetVector("max", Eigen::VectorXd(o->workspace_max));
    if ((o->workspace_min.array() >= o->workspace_max.array()).any()) {
      w.Fail("workspace.min must be below workspace.max on every axis");
    }
  }
  o->recognize_task = node.GetBool("recognize_task", o->recognize_task);
  o->recognition_memory_s = Positive(node, "recognition_memory_s", o->recognition_memory_s);
  o->delay_aware = node.GetBool("delay_aware", o->delay_aware);
  if (node.Has("frame_weighting")) {
    const std::string w = node.GetString("frame_weighting");
    if (w == "product") {
      o->frame_weighting = hsmm::FrameWeighting::kProduct;
    } else if (w == "relevance") {
      o->frame_weighting = hsmm::FrameWeighting::kRelevance;
    } else {
      node.Child("frame_weighting").Fail("expected product or relevance, got '" + w + "'");
    }
  }
  if (node.Has("limits")) ParseLimits(node.Child("limits"), &o->limits);
  o->start_task = node.GetString("start_task", o->start_task);
  if (!o->start_task.empty() && !teleop::ParseTask(o->start_task)) {
    node.Child("start_task")
        .Fail("unknown task '" + o->start_task + "' (expected valve or target)");
  }
  if (node.Has("max_acceleration")) {
    const core::ConfigNode a = node.Child("max_acceleration");
    a.ExpectKeys({"linear_m_s2", "angular_rad_s2"});
    o->max_linear_acceleration_m_s2 = Positive(a, "linear_m_s2", o->max_linear_acceleration_m_s2);
    o->max_angular_acceleration_rad_s2 =
        Positive(a, "angular_rad_s2", o->max_angular_acceleration_rad_s2);
  }
  if (node.Has("lqt")) {
    const core::ConfigNode l = node.Child("lqt");
    l.ExpectKeys({"r", "horizon_s", "resolve_ticks"});
    o->lqt_r = Positive(l, "r", o->lqt_r);
    o->lqt_horizon_s = Positive(l, "horizon_s", o->lqt_horizon_s);
    o->lqt_resolve_ticks = l.GetInt("resolve_ticks", o->lqt_resolve_ticks);
    if (o->lqt_resolve_ticks < 1) l.Child("resolve_ticks").Fail("must be >= 1");
  }
  const auto registry = Policies();
  for (std::size_t i = 0; i < registry.size(); ++i) {
    const std::string name(registry[i].name);
    if (node.Has(name)) {
      // an empty section (`dc:` or `dc: {}`) is the defaults
      const core::ConfigNode section = node.Child(name);
      o->policies[i] = registry[i].parse(section.IsNull() ? nullptr : &section);
    }
  }
  if (o->recognize_task && o->models.size() < 2) {
    node.Child("recognize_task").Fail("task recognition needs models of at least two tasks");
  }
}

void EmitAssistOptions(core::YamlWriter& w, const AssistOptions& o) {
  w.Begin("assistance", "the assistance engine on the remote side (docs/FORMATS.md)");
  w.String("mode", o.mode, ("mode at the start: " + PolicyNames()).c_str());
  std::string models = "[";
  for (const TaskModelFiles& m : o.models) {
    if (models.size() > 1) models += ", ";
    models += "{task: " + std::string(teleop::TaskName(m.task));
    if (!m.model.empty()) models += ", model: \"" + m.model.string() + "\"";
    if (!m.phase_model.empty()) models += ", phase_model: \"" + m.phase_model.string() + "\"";
    models += "}";
  }
  w.Raw("models", models + "]",
        "learned TP-HSMMs per task: [{task: valve, model: valve.json, phase_model: "
        "valve_phase.json}]");
  std::string schedule = "[";
  for (const ScheduledSwitch& s : o.schedule) {
    if (schedule.size() > 1) schedule += ", ";
    schedule += "{time_s: " + core::FormatNumber(s.time_s) + ", mode: " + s.mode + "}";
  }
  w.Raw("schedule", schedule + "]", "remote-side mode switches: [{time_s: 5, mode: ac}]");
  w.Number("blend_s", o.blend_s, "a mode switch blends the two references over this (s)");
  w.Number("support_bound", o.support_bound,
           "Mahalanobis distance beyond which a command is out of the model's support "
           "(fallback: direct control, clamped)");
  w.Begin("workspace", "clamp box of the fallback (m, world frame)");
  w.Vector("min", o.workspace_min);
  w.Vector("max", o.workspace_max);
  w.End();
  w.Bool("recognize_task", o.recognize_task, "pick the task from the operator stream");
  w.Number("recognition_memory_s", o.recognition_memory_s,
           "time constant of the recognition's forgetting (s)");
  w.String("start_task", o.start_task, "the task the engine starts with (\"\": the trial's)");
  w.Bool("delay_aware", o.delay_aware,
         "shared control conditions on the operator pose predicted to the present");
  w.String("frame_weighting",
           o.frame_weighting == hsmm::FrameWeighting::kProduct ? "product" : "relevance",
           "fusion of a model's frames: the paper's product, or weighted by frame relevance");
  w.Begin(
      "limits",
      "model modes that cannot get the arm where their model asks: an event, then direct control");
  w.Bool("enabled", o.limits.enabled);
  w.Number(
      "reach_tolerance_m", o.limits.reach_tolerance_m,
      "a model state the arm stays farther from (inverse kinematics, at the start): beyond reach");
  w.Number("stall_window_s", o.limits.stall_window_s,
           "stalled: the arm this long farther than stall_distance_m from the reference");
  w.Number("stall_distance_m", o.limits.stall_distance_m);
  w.Number("stall_motion_m", o.limits.stall_motion_m, "while moving less than this");
  w.End();
  w.Begin("max_acceleration", "bounds on the remote desired acceleration (direction kept)");
  w.Number("linear_m_s2", o.max_linear_acceleration_m_s2);
  w.Number("angular_rad_s2", o.max_angular_acceleration_rad_s2);
  w.End();
  w.Begin("lqt", "plan tracking (autonomous control): finite-horizon LQT, receding horizon");
  w.Number("r", o.lqt_r, "R = r·I: larger is smoother and slower");
  w.Number("horizon_s", o.lqt_horizon_s, "preview window (s)");
  w.Int("resolve_ticks", o.lqt_resolve_ticks, "re-solve every this many control ticks");
  w.End();
  const auto registry = Policies();
  for (std::size_t i = 0; i < registry.size(); ++i) {
    const std::string name(registry[i].name);
    const std::string summary(registry[i].summary);
    w.Begin(name.c_str(), summary.c_str());
    o.policies[i]->Emit(w);
    w.End();
  }
  w.End();
}

}  // namespace teleassist::assist
