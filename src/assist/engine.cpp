// The assistance engine's tick (engine.hpp): command, switches, adaptation, filters, support,
// policy, blend.
#include "teleassist/assist/engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "teleassist/core/error.hpp"
#include "teleassist/hsmm/model_file.hpp"

namespace teleassist::assist {
namespace {

// Frames that moved less than this (m, and rad via the quaternion distance) keep the adaptation:
// re-adapting costs about a GMR query, and sensor noise below a millimetre changes nothing the
// tracker could follow.
constexpr double kFrameChangeTolerance = 1e-4;

bool FrameMoved(const core::Pose& a, const core::Pose& b) {
  return (a.p - b.p).norm() > kFrameChangeTolerance ||
         1.0 - std::abs(a.q.dot(b.q)) > 0.5 * kFrameChangeTolerance * kFrameChangeTolerance;
}

// The task frame of each of the model's frames: by name, or the paper's frames for a model file
// that names none (format 1). A model frame whose name the task does not have, or whose kind
// (moving or static) is not the task frame's, is a config error naming the file.
std::vector<teleop::TaskFrameId> ResolveFrames(const hsmm::TpHsmm& model, teleop::TaskKind kind,
                                               const std::filesystem::path& file,
                                               const std::string& config_file,
                                               const std::string& key, const std::string& place) {
  // `place` is the key's line:column (empty for options built in code), as LoadChecked's
  const std::string where = place.empty() ? key : place;
  const std::string what = place.empty() ? "" : key + ": ";
  bool named = false;
  for (const hsmm::FrameInfo& f : model.frames) named |= !f.name.empty();
  if (!named) {
    std::vector<teleop::TaskFrameId> ids = teleop::DefaultTaskFrames(kind, model.num_frames);
    if (ids.empty()) {
      throw core::ConfigError(
          config_file, where,
          fmt::format("{}{}: the model has {} unnamed task frames; the {} task's frames are {} "
                      "(relearn with `teleassist learn --frame-names ...`)",
                      what, file.string(), model.num_frames, teleop::TaskName(kind),
                      teleop::TaskFrameNames(kind)));
    }
    return ids;
  }
  std::vector<teleop::TaskFrameId> ids;
  for (int j = 0; j < model.num_frames; ++j) {
    const hsmm::FrameInfo& f = model.frames[static_cast<std::size_t>(j)];
    const std::optional<teleop::TaskFrameId> id = teleop::FindTaskFrame(kind, f.name);
    if (!id) {
      throw core::ConfigError(
          config_file, where,
          fmt::format("{}{}: task frame {} is '{}', which the {} task does not have (its frames: "
                      "{})",
                      what, file.string(), j, f.name, teleop::TaskName(kind),
                      teleop::TaskFrameNames(kind)));
    }
    if (f.moving != teleop::TaskFrameMoves(*id)) {
      throw core::ConfigError(
          config_file, where,
          fmt::format("{}{}: task frame {} ('{}') is {} in the model but {} in the task", what,
                      file.string(), j, f.name, f.moving ? "moving" : "static",
                      teleop::TaskFrameMoves(*id) ? "moving" : "static"));
    }
    ids.push_back(*id);
  }
  return ids;
}

/// `place` is the key's line:column in the config (empty for options built in code); the
/// setup's loader (a sweep worker's cache) when it has one.
std::shared_ptr<const hsmm::TpHsmm> LoadChecked(const EngineSetup& setup,
                                                const std::filesystem::path& file, int input_dim,
                                                const std::string& config_file,
                                                const std::string& key, const std::string& place) {
  std::shared_ptr<const hsmm::TpHsmm> model =
      setup.load_model ? setup.load_model(file)
                       : std::make_shared<const hsmm::TpHsmm>(hsmm::LoadModel(file));
  const std::string where = place.empty() ? key : place;
  const std::string what = place.empty() ? "" : key + ": ";
  if (model->input_dim != input_dim || model->output_dim() != 7) {
    throw core::ConfigError(
        config_file, where,
        fmt::format("{}{}: the model's input has {} entries and its output {}; this key needs "
                    "input {} ({}) and a 7-D pose output",
                    what, file.string(), model->input_dim, model->output_dim(), input_dim,
                    input_dim == 7 ? "the operator's pose" : "the phase variable"));
  }
  return model;
}

}  // namespace

std::string_view Engine::ModeName(int mode) {
  const auto policies = Policies();
  if (mode < 0 || mode >= static_cast<int>(policies.size())) return "unknown";
  return policies[static_cast<std::size_t>(mode)].name;
}

Engine::Engine(const AssistOptions& options, const EngineSetup& setup,
               const std::string& config_file)
    : options_(options), setup_(setup) {
  int dim = 1;
  for (std::size_t m = 0; m < options_.models.size(); ++m) {
    const TaskModelFiles& files = options_.models[m];
    const std::string key = fmt::format("assistance.models[{}]", m);
    auto task = std::make_unique<TaskModel>();
    task->kind = files.task;
    task->site_offset =
        files.task == teleop::TaskKind::kTarget ? setup.tool_tip_offset : setup.grasp_offset;
    if (!files.model.empty()) {
      task->model =
          LoadChecked(setup, files.model, 7, config_file, key + ".model", files.model_place);
      task->frames = ResolveFrames(*task->model, files.task, files.model, config_file,
                                   key + ".model", files.model_place);
      task->adapted = std::make_unique<hsmm::AdaptedModel>(*task->model);
      task->filter = std::make_unique<hsmm::OccupancyFilter>(*task->model);
      task->predictor = std::make_unique<hsmm::OccupancyFilter>(*task->model);
      task->belief = task->filter->MakeOutput();
      hsmm::SupportOptions support;
      support.bound = options_.support_bound;
      task->support = std::make_unique<hsmm::SupportChecker>(*task->adapted, support);
      dim = std::max(dim, task->model->dim);
    }
    if (!files.phase_model.empty()) {
      task->phase_model = LoadChecked(setup, files.phase_model, 1, config_file,
                                      key + ".phase_model", files.phase_model_place);
      task->phase_frames =
          ResolveFrames(*task->phase_model, files.task, files.phase_model, config_file,
                        key + ".phase_model", files.phase_model_place);
      task->adapted_phase = std::make_unique<hsmm::AdaptedModel>(*task->phase_model);
    }
    tasks_.push_back(std::move(task));
  }
  xi_.setZero(dim);
  scratch_frames_.reserve(8);
  task_frames_.resize(tasks_.size());
  phase_frames_.resize(tasks_.size());
  moving_adapted_s_.assign(tasks_.size(), -1e9);
  for (std::size_t m = 0; m < tasks_.size(); ++m) {
    task_frames_[m].resize(tasks_[m]->frames.size());
    phase_frames_[m].resize(tasks_[m]->phase_frames.size());
    if (tasks_[m]->kind == setup_.task) task_ = static_cast<int>(m);
  }
  if (!options_.start_task.empty()) {
    const std::optional<teleop::TaskKind> kind = teleop::ParseTask(options_.start_task);
    int found = -1;
    for (std::size_t m = 0; m < tasks_.size(); ++m) {
      if (kind && tasks_[m]->kind == *kind) found = static_cast<int>(m);
    }
    if (found < 0) {
      throw core::ConfigError(config_file, "assistance.start_task",
                              "no model for task '" + options_.start_task + "'");
    }
    task_ = found;
  }

  PolicyContext context;
  for (auto& t : tasks_) context.tasks.push_back(t.get());
  context.control_dt = setup_.control_dt;
  context.direct_covariance = setup_.direct_covariance;
  context.frame_weighting = options_.frame_weighting;
  const auto registry = Policies();
  std::vector<std::string> why(registry.size());
  for (std::size_t i = 0; i < registry.size(); ++i) {
    const PolicyOptions& po = options_.policies.size() > i && options_.policies[i]
                                  ? *options_.policies[i]
                                  : *registry[i].parse(nullptr);
    try {
      policies_.push_back(registry[i].make(context, po));
    } catch (const std::invalid_argument& e) {
      policies_.push_back(nullptr);
      why[i] = e.what();
    }
  }
  const auto require = [&](const std::string& name, const std::string& key) {
    const int index = FindPolicy(name);
    if (index < 0) {
      throw core::ConfigError(config_file, key,
                              "unknown mode '" + name + "' (known: " + PolicyNames() + ")");
    }
    if (!policies_[static_cast<std::size_t>(index)]) {
      throw core::ConfigError(
          config_file, key,
          "mode '" + name + "' cannot run: " + why[static_cast<std::size_t>(index)]);
    }
    return index;
  };
  mode_ = require(options_.mode, "assistance.mode");
  for (std::size_t i = 0; i < options_.schedule.size(); ++i) {
    schedule_modes_.push_back(
        require(options_.schedule[i].mode, fmt::format("assistance.schedule[{}].mode", i)));
  }
}

Engine::~Engine() = default;

EngineOutput Engine::MakeOutput() const {
  EngineOutput out;
  out.task_probability.setZero(std::max<Eigen::Index>(1, static_cast<Eigen::Index>(tasks_.size())));
  out.task_probability(task_) = 1.0;
  int k = 0;
  for (const auto& t : tasks_) {
    if (t->model) k = std::max(k, t->model->num_states);
  }
  out.occupancy.setZero(k);
  return out;
}

// the new event, or nullptr when the tick's events are full (counted in dropped_events)
EngineEvent* Engine::AddEvent(EngineOutput* out, EngineEvent::Kind kind, double value) const {
  if (out->num_events >= static_cast<int>(out->events.size())) {
    ++out->dropped_events;
    return nullptr;
  }
  EngineEvent& e = out->events[static_cast<std::size_t>(out->num_events++)];
  e = EngineEvent{};
  e.kind = kind;
  e.value = value;
  return &e;
}

void Engine::Switch(int mode, bool requested, double time, EngineOutput* out) {
  if (mode == mode_) return;
  const bool registered = mode >= 0 && mode < static_cast<int>(policies_.size());
  if (!registered || !policies_[static_cast<std::size_t>(mode)]) {
    // only an uplink request can name such a mode (the schedule's are checked at construction)
    if (EngineEvent* e = AddEvent(out, EngineEvent::Kind::kModeRefused, mode)) {
      e->mode = registered ? mode : -1;
      e->requested = requested;
    }
    return;
  }
  if (EngineEvent* e = AddEvent(out, EngineEvent::Kind::kModeSwitch, mode)) {
    e->mode = mode_;
    e->requested = requested;
  }
  previous_mode_ = mode_;
  mode_ = mode;
  switch_time_ = time;
  activate_ = true;
  stalled_ = false;  // a new mode gets its own chance
  stall_anchor_s_ = time;
}

// Re-adapts a task's models when their frames moved: static frames (the target, the valve's
// initial and open handle) whenever they moved beyond kFrameChangeTolerance, a moving frame (the
// valve's handle) at most once per model step Δt (the model's rate: a handle turning at 45°/s
// would otherwise re-adapt every control tick). No allocation.
void Engine::AdaptIfMoved(const teleop::TaskObjects& objects, double time, bool force) {
  for (std::size_t m = 0; m < tasks_.size(); ++m) {
    TaskModel& t = *tasks_[m];
    const double dt = t.model ? t.model->dt : t.phase_model ? t.phase_model->dt : 0.1;
    const bool moving_due = force || time - moving_adapted_s_[m] >= dt - 1e-9;
    bool any_moving = false;
    if (t.adapted &&
        (PoseFrames(t.frames, objects, task_frames_[m], moving_due, &any_moving) || force)) {
      t.adapted->Adapt(task_frames_[m]);
    }
    if (t.adapted_phase &&
        (PoseFrames(t.phase_frames, objects, phase_frames_[m], moving_due, &any_moving) || force)) {
      t.adapted_phase->Adapt(phase_frames_[m]);
    }
    if (any_moving && moving_due) moving_adapted_s_[m] = time;
  }
}

// The poses of `ids` from the sensed objects into `frames`, a moving one only when `moving_due`;
// true when one of them moved beyond the tolerance.
bool Engine::PoseFrames(const std::vector<teleop::TaskFrameId>& ids,
                        const teleop::TaskObjects& objects, std::vector<core::Pose>& frames,
                        bool moving_due, bool* any_moving) const {
  bool moved = false;
  for (std::size_t j = 0; j < ids.size(); ++j) {
    const bool moving = teleop::TaskFrameMoves(ids[j]);
    *any_moving |= moving;
    if (moving && !moving_due) continue;
    const core::Pose X =
        teleop::TaskFramePose(ids[j], objects, initial_angle_, setup_.open_angle_rad);
    if (FrameMoved(X, frames[j])) {
      frames[j] = X;
      moved = true;
    }
  }
  return moved;
}

// every task's filter takes the observation (in its model's site), on the model's time base
void Engine::Observe(const core::Pose& X_obs, double elapsed) {
  for (auto& tp : tasks_) {
    TaskModel& t = *tp;
    if (!t.model || !t.adapted->valid()) continue;
    const Vector7d pose = PoseTimes(X_obs, t.site_offset);
    auto xi = xi_.head(t.model->dim);
    if (hsmm::AugmentedObservation(*t.model, pose, 0.0, xi) != core::Status::kOk) continue;
    hsmm::FilterInput& in = filter_in_[&tp - tasks_.data()];
    t.adapted->LogEmission(xi, in.log_emission);
    // prediction only: emission 1 for every state (the durations alone advance the belief)
    if (predict_only_ && t.filter_started) in.log_emission.setZero();
    const double before = t.belief.log_likelihood;
    if (!t.filter_started) {
      if (core::IsUsable(t.filter->Reset(in.log_emission))) {
        t.filter_started = true;
        t.belief.occupancy = t.filter->occupancy();
        t.belief.state = t.filter->MostLikelyState();
        t.belief.log_likelihood = t.filter->log_likelihood();
        t.recent_log_likelihood = t.belief.log_likelihood;
      }
      continue;
    }
    in.elapsed_s = elapsed;
    if (!core::IsUsable(t.filter->Step(in, &t.belief))) continue;
    if (t.belief.grid_steps > 0) {
      // exponential forgetting with time constant recognition_memory_s, per model step
      const double keep =
          std::exp(-t.belief.grid_steps * t.model->dt / options_.recognition_memory_s);
      t.recent_log_likelihood = keep * t.recent_log_likelihood + (t.belief.log_likelihood - before);
    }
  }
}

// the task whose filter explains the recent stream best (softmax of the forgetful log-likelihoods)
void Engine::Recognize(EngineOutput* out) {
  const int n = static_cast<int>(tasks_.size());
  out->task_probability.setZero();
  if (n == 0) return;
  if (!options_.recognize_task || n == 1) {
    out->task_probability(task_) = 1.0;
    return;
  }
  double best = -std::numeric_limits<double>::infinity();
  int best_task = task_;
  for (int m = 0; m < n; ++m) {
    const TaskModel& t = *tasks_[static_cast<std::size_t>(m)];
    const double ll =
        t.filter_started ? t.recent_log_likelihood : -std::numeric_limits<double>::infinity();
    out->task_probability(m) = ll;
    if (ll > best) {
      best = ll;
      best_task = m;
    }
  }
  if (!std::isfinite(best)) {
    out->task_probability.setZero();
    out->task_probability(task_) = 1.0;
    return;
  }
  out->task_probability = (out->task_probability.array() - best).exp();
  out->task_probability /= out->task_probability.sum();
  if (best_task != task_) {
    task_ = best_task;
    AddEvent(out, EngineEvent::Kind::kTaskChange, task_);
  }
}

// direct control clamped to the workspace box; a command that is not finite holds the arm's pose
void Engine::Fallback(const PolicyInput& in, PolicyOutput* out) const {
  *out = PolicyOutput{};
  const bool finite = in.command.X.p.allFinite() && in.command.X.q.allFinite();
  const core::Pose& X = finite ? in.command.X : in.arm->X_WE;
  const Eigen::Vector3d p = X.p.cwiseMax(options_.workspace_min).cwiseMin(options_.workspace_max);
  out->mu << p, X.q;
  out->Sigma = setup_.direct_covariance;
  out->V_ff = finite && p == X.p && in.command.V.allFinite() ? in.command.V : Vector6d::Zero();
  out->bounded = false;
}

// delay_aware: the command moved by the model's expected input displacement over its age
void Engine::PredictCommand(PolicyInput* in) const {
  if (!options_.delay_aware || !in->command.valid || in->task == nullptr) return;
  TaskModel& t = *tasks_[static_cast<std::size_t>(task_)];
  if (!t.model || !t.filter_started || !t.adapted->valid()) return;
  const long steps = std::lround(in->command.age_s / t.model->dt);
  if (steps <= 0) return;
  const auto expected = [&](const Eigen::VectorXd& occupancy) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int i = 0; i < t.model->num_states; ++i) p += occupancy(i) * t.adapted->mean(i).head<3>();
    return p;
  };
  *t.predictor = *t.filter;  // same sizes: no allocation
  const Eigen::Vector3d before = expected(t.predictor->occupancy());
  for (long k = 0; k < steps; ++k) t.predictor->Predict();
  in->command.X.p += expected(t.predictor->occupancy()) - before;
}

// the command inside the current model's support (support.hpp); a stretch outside is an event at
// each end
bool Engine::CheckSupport(const PolicyInput& in, EngineOutput* out) {
  out->support_distance = 0.0;
  if (in.task == nullptr || !in.task->model || !in.command.valid || !in.task->adapted->valid()) {
    return true;
  }
  const Vector7d x = PoseTimes(in.command.X, in.task->site_offset);
  hsmm::SupportCheck check;
  if (in.task->support->Step(x, &check) != core::Status::kOk) return true;  // cannot tell: assist
  out->support_distance = check.min_mahalanobis;
  const bool inside = check.inside;
  if (inside == out_of_support_) {
    out_of_support_ = !inside;
    AddEvent(out, inside ? EngineEvent::Kind::kSupportRegained : EngineEvent::Kind::kSupportLost,
             out->support_distance);
  }
  return inside;
}

PolicyInput Engine::MakePolicyInput(const EngineInput& in) const {
  PolicyInput p;
  p.time = in.time;
  p.dt = setup_.control_dt;
  p.command = command_;
  p.arm = in.arm;
  p.objects = in.objects;
  p.task_index = task_;
  p.task = tasks_.empty() ? nullptr : tasks_[static_cast<std::size_t>(task_)].get();
  p.open_angle_rad = setup_.open_angle_rad;
  p.angle_tolerance_rad = setup_.angle_tolerance_rad;
  return p;
}

void Engine::Start(const EngineInput& in) {
  initial_angle_ = in.objects->valve_angle;
  last_time_ = in.time;
  command_.X = in.arm->X_WE;  // until the first packet: hold where the arm is
  filter_in_.resize(tasks_.size());
  for (std::size_t m = 0; m < tasks_.size(); ++m) {
    if (tasks_[m]->filter) filter_in_[m] = tasks_[m]->filter->MakeInput();
  }
  AdaptIfMoved(*in.objects, in.time, true);
  activate_ = true;
  started_ = true;
}

void Engine::TakeCommand(const EngineInput& in, EngineOutput* out) {
  const delay::Received<teleop::UplinkPacket>* rx = in.uplink;
  if (rx == nullptr || !rx->has_packet) return;
  const teleop::UplinkPacket& packet = rx->packet;
  command_.valid = true;
  command_.X = packet.X_cmd;
  command_.V = packet.V_cmd;
  command_.gripper_closed = packet.gripper_closed;
  command_.age_s = rx->age_s;
  if (rx->fresh && packet.mode_request >= 0) Switch(packet.mode_request, true, in.time, out);
}

core::Status Engine::Step(const EngineInput& in, EngineOutput* out) {
  if (in.arm == nullptr || in.objects == nullptr) return core::Status::kSizeMismatch;
  if (!std::isfinite(in.time) || !in.arm->X_WE.p.allFinite()) return core::Status::kNotFinite;
  out->num_events = 0;
  out->dropped_events = 0;
  if (!started_) Start(in);
  TakeCommand(in, out);
  while (next_switch_ < options_.schedule.size() &&
         in.time >= options_.schedule[next_switch_].time_s) {
    Switch(schedule_modes_[next_switch_], false, in.time, out);
    ++next_switch_;
  }
  AdaptIfMoved(*in.objects, in.time, false);
  Policy& active = *policies_[static_cast<std::size_t>(mode_)];
  const Observation observation = active.observation();
  const bool alone = observation != Observation::kCommand;
  predict_only_ = observation == Observation::kPrediction;
  Observe(!alone && command_.valid ? command_.X : in.arm->X_WE,
          std::max(0.0, in.time - last_time_));
  last_time_ = in.time;
  Recognize(out);

  PolicyInput pin = MakePolicyInput(in);
  if (!alone) PredictCommand(&pin);
  if (activate_) {
    active.Activate(pin);
    activate_ = false;
  }
  out->mode = mode_;
  // the support test guards policies that follow the operator's command; the limits every model
  // mode (limits.cpp)
  if (!reach_checked_) CheckReach(out);
  const bool inside = alone || CheckSupport(pin, out);
  const bool limited = ModelMode() && (beyond_reach_ || stalled_);
  out->fallback = !inside || limited;
  if (!out->fallback) {
    const core::Status status = active.Step(pin, &out->reference);
    if (!core::IsUsable(status)) {
      AddEvent(out, EngineEvent::Kind::kPolicyStatus, static_cast<double>(status));
      out->fallback = true;
    }
  }
  if (!out->fallback && ModelMode()) CheckStall(in, out);
  if (out->fallback) Fallback(pin, &out->reference);

  out->blend = 1.0;
  if (previous_mode_ >= 0 && options_.blend_s > 0.0 && in.time - switch_time_ < options_.blend_s) {
    Policy& previous = *policies_[static_cast<std::size_t>(previous_mode_)];
    if (!core::IsUsable(previous.Step(pin, &out->previous))) Fallback(pin, &out->previous);
    out->blend = (in.time - switch_time_) / options_.blend_s;
  }
  Gripper(out);
  Belief(out);
  return core::Status::kOk;
}

// the policy's own gripper command, or the operator's; an event when the policy changes it
void Engine::Gripper(EngineOutput* out) {
  const int g = out->reference.gripper;
  const bool closed = g < 0 ? command_.gripper_closed : g == 1;
  if (g >= 0 && closed != gripper_closed_) AddEvent(out, EngineEvent::Kind::kGripper, g);
  gripper_closed_ = closed;
  out->gripper_closed = closed;
}

void Engine::Belief(EngineOutput* out) const {
  out->task = task_;
  out->state = -1;
  if (tasks_.empty()) return;
  const TaskModel& t = *tasks_[static_cast<std::size_t>(task_)];
  if (!t.model || !t.filter_started) return;
  out->occupancy.setZero();
  out->occupancy.head(t.model->num_states) = t.belief.occupancy;
  out->state = t.belief.state;
}

}  // namespace teleassist::assist
