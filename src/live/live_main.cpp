// `teleassist-live <trial.yaml>` (run by `teleassist live`): the batch trial's loop with a person
// as the operator. experiments::RunTrial with TrialHooks: the hook's operator is a LiveOperator fed
// by the window's input, the tick observer paces the loop to the wall clock, renders the perceived
// remote scene (the state one downlink delay ago, the operator's perception of the objects), and
// handles the keys. Writes the trial folder plus operator.csv (the recording) and replay.yaml (the
// batch trial that replays it), and live.json (frame rate and real-time margin).
#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "teleassist/assist/engine.hpp"
#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/experiments/trial.hpp"
#include "teleassist/live/live_operator.hpp"
#include "teleassist/live/predictor.hpp"
#include "teleassist/live/space_mouse.hpp"
#include "teleassist/live/window.hpp"
#include "teleassist/render/image.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::live {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kNoDisplayExit = 69;  // EX_UNAVAILABLE: the window cannot open
// input scales: a 640-pixel drag moves the hand 0.32 m; one wheel notch 1 cm; keys nudge 1 cm
constexpr double kMetresPerPixel = 5e-4;
constexpr double kRadiansPerPixel = 4e-3;
constexpr double kWheelStep = 0.01;
constexpr double kNudge = 0.01;
constexpr double kNudgeAngle = 0.05;
// a 3D mouse at full deflection moves the hand target at 0.3 m/s and turns it at 1 rad/s
constexpr double kSpaceMouseSpeed = 0.3;
constexpr double kSpaceMouseAngularSpeed = 1.0;
// the longest interval one 3D-mouse reading is integrated over (a stalled frame does not jump)
constexpr double kSpaceMouseMaxDt = 0.1;
// the hand target stays within this distance of its start (a runaway drag cannot fling the arm)
constexpr double kWorkspaceRadius = 0.6;
// a control tick counts as late (a missed real-time deadline) when the simulation is behind the
// wall clock by more than one frame at 30 fps: the view then shows a stale scene
constexpr double kDeadlineSlack = 1.0 / 30.0;
// the longest the view goes without a frame while the simulation catches up with the wall clock
constexpr double kMaxFrameGap = 0.25;

struct Args {
  std::string config, out;
  std::string seed;
  double time_limit_s = -1;
  std::string camera = "overview";
  int width = 640, height = 480;
  double fps = 30;
  bool inset = false;
  bool ghost = false;
  std::vector<double> grab_at;
};

// the simulation state at every control tick, so the view can show the state a packet carries
class History {
 public:
  History(int nq, std::size_t capacity) : nq_(nq), capacity_(capacity) {
    t_.resize(capacity);
    q_.resize(capacity * static_cast<std::size_t>(nq));
  }
  void Push(double t, const mjtNum* qpos) {
    const std::size_t i = (head_ + size_) % capacity_;
    if (size_ == capacity_)
      head_ = (head_ + 1) % capacity_;
    else
      ++size_;
    t_[i] = t;
    std::copy(qpos, qpos + nq_, q_.begin() + static_cast<std::ptrdiff_t>(i * nq_));
  }
  // qpos of the newest tick at or before t (the oldest held when t is older)
  const mjtNum* At(double t) const {
    for (std::size_t k = size_; k-- > 0;) {
      const std::size_t i = (head_ + k) % capacity_;
      if (t_[i] <= t + 1e-9 || k == 0) return q_.data() + i * nq_;
    }
    return nullptr;
  }

 private:
  int nq_;
  std::size_t capacity_, head_ = 0, size_ = 0;
  std::vector<double> t_;
  std::vector<mjtNum> q_;
};

// forwards to the app's LiveOperator (the runner owns its operator; the app keeps the recording)
class ForwardingOperator final : public operators::Operator {
 public:
  explicit ForwardingOperator(LiveOperator* op) : op_(op) {}
  core::Status Step(const operators::OperatorInput& in, operators::OperatorOutput* out) override {
    return op_->Step(in, out);
  }
  const char* PhaseName(int index) const override { return op_->PhaseName(index); }
  int NumPhases() const override { return op_->NumPhases(); }

 private:
  LiveOperator* op_;
};

Eigen::Vector3d V3(const double a[3]) { return Eigen::Vector3d(a[0], a[1], a[2]); }

class Session {
 public:
  Session(const experiments::TrialOptions& options, const Args& args, std::filesystem::path out)
      : o_(options), args_(args), out_(std::move(out)) {}

  std::unique_ptr<operators::Operator> MakeOperator(const core::Pose& X_start) {
    LiveOperatorOptions lo;
    lo.control_dt = 1.0 / o_.control_rate_hz;
    lo.capacity_s = o_.time_limit_s + 1.0;
    op_.Reset(lo, X_start, std::max(0, assist::FindPolicy(o_.assistance.mode)));
    return std::make_unique<ForwardingOperator>(&op_);
  }

  bool OnTick(const experiments::TrialTick& tick);
  void Finish(const experiments::TrialResult& result);
  /// The person asked for a restart (R): the trial that just ended is run again from the start.
  bool restart_requested() const { return restart_; }
  /// Before the restarted trial: its first tick opens the views again (the window stays).
  void Restart() { opened_ = false; }
  ~Session() { FreeData(); }

 private:
  void Open(const experiments::TrialTick& tick);
  void FreeData() {
    if (perceived_ != nullptr) mj_deleteData(perceived_);
    if (truth_ != nullptr) mj_deleteData(truth_);
    perceived_ = truth_ = nullptr;
  }
  void HandleInput(const experiments::TrialTick& tick);
  void UpdateViews(const experiments::TrialTick& tick);
  void DrawFrame(const experiments::TrialTick& tick, bool inset);
  void Grab(const experiments::TrialTick& tick, double at);
  void GhostMarkers();
  std::string Values(const experiments::TrialTick& tick) const;
  double Elapsed() const {
    return std::chrono::duration<double>(Clock::now() - wall0_).count() - paused_s_;
  }

  const experiments::TrialOptions& o_;
  const Args& args_;
  std::filesystem::path out_;
  LiveOperator op_;
  std::unique_ptr<Window> window_;
  std::optional<History> history_;
  mjData* perceived_ = nullptr;  // the scene the operator sees
  mjData* truth_ = nullptr;      // the true scene now (inset, grabs)
  Clock::time_point wall0_, last_frame_, last_return_;
  double paused_s_ = 0;
  bool quit_ = false, paused_ = false, inset_ = false, restart_ = false, opened_ = false;
  std::size_t next_grab_ = 0;
  std::vector<std::uint8_t> rgb_;
  std::vector<Marker> markers_;
  // the predictive display (--ghost): the engine copy and its latest output; G shows/hides it
  std::unique_ptr<Predictor> predictor_;
  PredictorOutput ghost_;
  bool show_ghost_ = false;
  SpaceMouse space_mouse_;
  SpaceMouseInput space_input_;
  Clock::time_point last_input_{};
  std::ostringstream grabs_;
  // real-time margin
  long ticks_ = 0, late_ticks_ = 0, frames_ = 0;
  // of frame_time_sum_s_: glfwSwapBuffers (llvmpipe rasterises the queued frame there, then the
  // copy to the X server)
  double swap_time_sum_s_ = 0;
  double worst_tick_s_ = 0, worst_lag_s_ = -1e9, frame_time_sum_s_ = 0, worst_frame_s_ = 0;
  double sim_start_ = 0;
  std::string gl_renderer_;
  int screenshots_ = 0;
};

// the window once (it keeps its own copy of the model), the rest at the start of every trial
// (a restart runs a fresh trial with a fresh model)
void Session::Open(const experiments::TrialTick& tick) {
  if (!window_) {
    WindowOptions wo;
    wo.width = args_.width;
    wo.height = args_.height;
    wo.camera = args_.camera;
    wo.title = "teleassist live: " + o_.name;
    window_ = std::make_unique<Window>(tick.m, wo);
    gl_renderer_ = window_->gl_renderer();
    inset_ = args_.inset;
    show_ghost_ = args_.ghost;
    space_mouse_.Open();  // no-op without libspnav or spacenavd
  }
  FreeData();
  opened_ = true;
  restart_ = false;
  paused_ = false;
  paused_s_ = 0;
  ticks_ = late_ticks_ = frames_ = 0;
  swap_time_sum_s_ = frame_time_sum_s_ = worst_frame_s_ = worst_tick_s_ = 0;
  worst_lag_s_ = -1e9;
  next_grab_ = 0;
  grabs_.str("");
  const double longest_delay =
      o_.downlink.delay_s + o_.downlink.jitter_s + 1.0;  // + 1 s for the stream period and loss
  history_.emplace(tick.m->nq, static_cast<std::size_t>(longest_delay * o_.control_rate_hz) + 16);
  perceived_ = mj_makeData(tick.m);
  truth_ = mj_makeData(tick.m);
  predictor_.reset();
  ghost_ = PredictorOutput{};
  if (args_.ghost) {
    PredictorOptions po;
    po.uplink_delay_s = o_.uplink.delay_s;
    po.perception = o_.scripted.perception;
    po.queue_capacity = static_cast<int>(longest_delay * o_.control_rate_hz) + 16;
    predictor_ = std::make_unique<Predictor>(o_.assistance, *tick.engine_setup, o_.config_file, po);
  }
  sim_start_ = tick.t;
  // a first frame before the clock starts: llvmpipe compiles its shaders on it (about 1 s)
  history_->Push(tick.t, tick.d->qpos);
  UpdateViews(tick);
  DrawFrame(tick, inset_);
  window_->Swap();
  wall0_ = last_frame_ = last_return_ = Clock::now();
  // one row per grab (grab_<t>_perceived.png, grab_<t>_true.png)
  grabs_ << "t,packet_send_time,packet_age_s\n";
}

// the perceived scene: every joint as the newest downlink packet's send time saw it, the valve
// as the operator perceives it (operator.scripted.perception applies to the person's view too)
void Session::UpdateViews(const experiments::TrialTick& tick) {
  const mjModel* m = tick.m;
  const auto& rx = *tick.downlink;
  const mjtNum* q = history_->At(rx.has_packet ? rx.packet.send_time : sim_start_);
  mju_copy(perceived_->qpos, q, m->nq);
  mju_copy(perceived_->mocap_pos, tick.d->mocap_pos, 3 * m->nmocap);
  mju_copy(perceived_->mocap_quat, tick.d->mocap_quat, 4 * m->nmocap);
  if (rx.has_packet && o_.task == teleop::TaskKind::kValve) {
    const teleop::TaskObjects seen = teleop::Perceive(rx.packet.objects, o_.scripted.perception);
    const int hinge = mj_name2id(m, mjOBJ_JOINT, "valve_hinge");
    if (hinge >= 0) perceived_->qpos[m->jnt_qposadr[hinge]] = seen.valve_angle;
  }
  const teleop::PerceptionError& error = o_.scripted.perception;
  if (rx.has_packet && (!error.target_position.isZero(0.0) || !error.target_rotation.isZero(0.0))) {
    // the target (a mocap body) where the operator believes it: the perceived site pose moved
    // back to the body's origin by the site's pose in the body
    const teleop::TaskObjects seen = teleop::Perceive(rx.packet.objects, error);
    const int site = mj_name2id(m, mjOBJ_SITE, "target_site");
    const int mocap = site >= 0 ? m->body_mocapid[m->site_bodyid[site]] : -1;
    if (mocap >= 0) {
      const core::Quat4 q_local(m->site_quat[4 * site], m->site_quat[4 * site + 1],
                                m->site_quat[4 * site + 2], m->site_quat[4 * site + 3]);
      const core::Quat4 q_body = core::QuatMultiply(seen.X_target.q, core::QuatConjugate(q_local));
      const Eigen::Vector3d p_body =
          seen.X_target.p - core::QuatToRotation(q_body) * V3(m->site_pos + 3 * site);
      for (int i = 0; i < 3; ++i) perceived_->mocap_pos[3 * mocap + i] = p_body(i);
      for (int i = 0; i < 4; ++i) perceived_->mocap_quat[4 * mocap + i] = q_body(i);
    }
  }
  mj_kinematics(m, perceived_);
  mj_camlight(m, perceived_);
  mju_copy(truth_->qpos, tick.d->qpos, m->nq);
  mju_copy(truth_->mocap_pos, tick.d->mocap_pos, 3 * m->nmocap);
  mju_copy(truth_->mocap_quat, tick.d->mocap_quat, 4 * m->nmocap);
  mj_kinematics(m, truth_);
  mj_camlight(m, truth_);
}

std::string Session::Values(const experiments::TrialTick& tick) const {
  const auto& rx = *tick.downlink;
  const assist::EngineOutput& e = *tick.engine;
  const LiveCommand& c = op_.command();
  return fmt::format(
      "{} (requested {})\n{:.3f} s up + {:.3f} s down\n{}\ntask {} state {}{}\n{:.2f} "
      "s{}\n{}\n{}\n{}",
      assist::Engine::ModeName(e.mode), assist::Engine::ModeName(c.mode), o_.uplink.delay_s,
      o_.downlink.delay_s,
      rx.has_packet ? fmt::format("{:.3f} s", rx.age_s) : std::string("no packet yet"), e.task,
      e.state, e.fallback ? " (fallback: direct)" : "", tick.t, paused_ ? "  PAUSED" : "",
      rx.has_packet && rx.packet.success ? "yes" : "no", c.gripper_closed ? "closed" : "open",
      !predictor_    ? std::string("off (start with --ghost)")
      : !show_ghost_ ? std::string("hidden (G)")
      : ghost_.valid
          ? fmt::format("{:.3f} s ahead, {}{}", o_.uplink.delay_s,
                        assist::Engine::ModeName(ghost_.mode), ghost_.fallback ? " (fallback)" : "")
          : std::string("waiting for the downlink"));
}

void Session::DrawFrame(const experiments::TrialTick& tick, bool inset) {
  static const std::string kLabels =
      "mode\ndelay\npacket age\nengine\ntime\nsuccess\ngripper\nghost";
  // decor in the delayed view: the hand target (green) and the command being sent now (blue),
  // where the remote end-effector goes in direct control one uplink delay later
  markers_.resize(2);
  const Eigen::Vector3d& target = op_.command()->X_target.p;
  const Eigen::Vector3d& sent = tick.command->X_cmd.p;
  for (int i = 0; i < 3; ++i) {
    markers_[0].pos[i] = target(i);
    markers_[1].pos[i] = sent(i);
  }
  markers_[1].size[0] = 0.012;
  const float blue[4] = {0.2f, 0.4f, 1.0f, 0.6f};
  std::copy(blue, blue + 4, markers_[1].rgba);
  GhostMarkers();
  window_->Draw(perceived_, inset ? truth_ : nullptr, kLabels, Values(tick), markers_);
}

// the ghost (translucent orange): the hand where the remote side will be asked to hold it when
// the newest command arrives, a box in the hand's orientation (long along the tool's z, the
// approach) around a small sphere at the tracked site
void Session::GhostMarkers() {
  if (!show_ghost_ || !ghost_.valid) return;
  const Eigen::Matrix3d R = core::QuatToRotation(ghost_.X_ghost.q);
  Marker box, centre;
  for (int i = 0; i < 3; ++i) box.pos[i] = centre.pos[i] = ghost_.X_ghost.p(i);
  box.type = mjGEOM_BOX;
  box.size[0] = 0.035;
  box.size[1] = 0.012;
  box.size[2] = 0.05;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) box.mat[3 * r + c] = R(r, c);
  const float orange[4] = {1.0f, 0.55f, 0.1f, 0.35f};
  std::copy(orange, orange + 4, box.rgba);
  centre.size[0] = 0.01;
  std::copy(orange, orange + 3, centre.rgba);
  centre.rgba[3] = 0.8f;
  markers_.push_back(box);
  markers_.push_back(centre);
}

void Session::Grab(const experiments::TrialTick& tick, double at) {
  const auto& rx = *tick.downlink;
  const std::string stem = fmt::format("grab_{:.3f}", at);
  UpdateViews(tick);
  window_->Draw(perceived_, nullptr, "", "");
  window_->ReadPixels(&rgb_);
  render::WritePng(out_ / (stem + "_perceived.png"), rgb_, window_->width(), window_->height());
  if (show_ghost_ && ghost_.valid) {  // the same view with the ghost alone
    markers_.clear();
    GhostMarkers();
    window_->Draw(perceived_, nullptr, "", "", markers_);
    window_->ReadPixels(&rgb_);
    render::WritePng(out_ / (stem + "_ghost.png"), rgb_, window_->width(), window_->height());
  }
  window_->Draw(truth_, nullptr, "", "");
  window_->ReadPixels(&rgb_);
  render::WritePng(out_ / (stem + "_true.png"), rgb_, window_->width(), window_->height());
  grabs_ << fmt::format("{},{},{}\n", tick.t, rx.has_packet ? rx.packet.send_time : -1.0,
                        rx.has_packet ? rx.age_s : -1.0);
}

void Session::HandleInput(const experiments::TrialTick& tick) {
  window_->Poll();
  InputEvents in = window_->TakeInput();
  if (in.close_requested) quit_ = true;
  double right[3], up[3], forward[3];
  window_->CameraAxes(tick.d, right, up, forward);
  const Eigen::Vector3d R = V3(right), U = V3(up), F = V3(forward);
  LiveCommand& c = *op_.command();
  Eigen::Vector3d dp =
      kMetresPerPixel * (in.drag_x * R - in.drag_y * U) + kWheelStep * in.scroll * F;
  Eigen::Vector3d rot = kRadiansPerPixel * (in.rotate_x * U + in.rotate_y * R);
  const Clock::time_point now = Clock::now();
  if (space_mouse_.open()) {  // deflection × time since the last frame
    space_mouse_.Poll(&space_input_);
    const double dt =
        std::clamp(std::chrono::duration<double>(now - last_input_).count(), 0.0, kSpaceMouseMaxDt);
    const Eigen::Vector3d& a = space_input_.translate;
    const Eigen::Vector3d& b = space_input_.rotate;
    dp += kSpaceMouseSpeed * dt * (a(0) * R + a(1) * U + a(2) * F);
    rot += kSpaceMouseAngularSpeed * dt * (b(0) * R + b(1) * U + b(2) * F);
    if (space_input_.toggle_gripper) c.gripper_closed = !c.gripper_closed;
    if (space_input_.home) c.X_target = op_.X_start();
  }
  last_input_ = now;
  for (const int key : in.keys) {
    switch (key) {
      case GLFW_KEY_ESCAPE:
      case GLFW_KEY_Q:
        quit_ = true;
        break;
      case GLFW_KEY_LEFT:
        dp -= kNudge * R;
        break;
      case GLFW_KEY_RIGHT:
        dp += kNudge * R;
        break;
      case GLFW_KEY_UP:
        dp += kNudge * U;
        break;
      case GLFW_KEY_DOWN:
        dp -= kNudge * U;
        break;
      case GLFW_KEY_PAGE_UP:
        dp += kNudge * F;
        break;
      case GLFW_KEY_PAGE_DOWN:
        dp -= kNudge * F;
        break;
      case GLFW_KEY_A:
        rot += kNudgeAngle * F;
        break;  // roll about the view direction
      case GLFW_KEY_D:
        rot -= kNudgeAngle * F;
        break;
      case GLFW_KEY_C:
        c.gripper_closed = true;
        break;
      case GLFW_KEY_O:
        c.gripper_closed = false;
        break;
      case GLFW_KEY_SPACE:
        c.gripper_closed = !c.gripper_closed;
        break;
      case GLFW_KEY_1:
      case GLFW_KEY_2:
      case GLFW_KEY_3:
      case GLFW_KEY_4:
      case GLFW_KEY_5:
      case GLFW_KEY_6:
      case GLFW_KEY_7:
      case GLFW_KEY_8:
      case GLFW_KEY_9:  // the registered modes in registry order: 1 dc, 2 sc, 3 ac, 4 vfc, 5 blend
        if (key - GLFW_KEY_1 < static_cast<int>(assist::Policies().size()))
          c.mode = key - GLFW_KEY_1;
        break;
      case GLFW_KEY_P:
        paused_ = !paused_;
        break;
      case GLFW_KEY_H:
        c.X_target = op_.X_start();
        break;          // the hand back to where it started
      case GLFW_KEY_R:  // restart the trial: ends this one, runs it again from time 0
        restart_ = true;
        break;
      case GLFW_KEY_I:
        inset_ = !inset_;
        break;
      case GLFW_KEY_G:
        if (predictor_) show_ghost_ = !show_ghost_;
        break;
      case GLFW_KEY_S: {  // a screenshot of the window as drawn
        DrawFrame(tick, inset_);
        window_->ReadPixels(&rgb_);
        render::WritePng(out_ / fmt::format("screenshot_{:03d}.png", screenshots_++), rgb_,
                         window_->width(), window_->height());
        break;
      }
      default:
        break;
    }
  }
  c.X_target.p += dp;
  const Eigen::Vector3d offset = c.X_target.p - op_.X_start().p;
  if (offset.norm() > kWorkspaceRadius) {
    c.X_target.p = op_.X_start().p + kWorkspaceRadius / offset.norm() * offset;
  }
  if (rot.norm() > 0) {
    c.X_target.q = StableNormalized(core::QuatMultiply(core::QuatExp(rot), c.X_target.q));
  }
}

bool Session::OnTick(const experiments::TrialTick& tick) {
  if (!opened_) Open(tick);
  const Clock::time_point entry = Clock::now();
  worst_tick_s_ =
      std::max(worst_tick_s_, std::chrono::duration<double>(entry - last_return_).count());
  if (ticks_++ > 0) history_->Push(tick.t, tick.d->qpos);  // Open() pushed the first
  if (predictor_) {
    PredictorInput pin;
    pin.time = tick.t;
    pin.sent = tick.sent;
    pin.downlink = tick.downlink;
    predictor_->Step(pin, &ghost_);  // kStale only after a start queue overflow: still drawn
  }
  const double sim = tick.t - sim_start_;
  const double lag = Elapsed() - sim;
  worst_lag_s_ = std::max(worst_lag_s_, lag);
  if (lag > kDeadlineSlack) ++late_ticks_;

  // grabs at fixed simulation times (tests: the delayed view at a known time)
  while (next_grab_ < args_.grab_at.size() && tick.t >= args_.grab_at[next_grab_] - 1e-9) {
    Grab(tick, args_.grab_at[next_grab_++]);
  }
  // frames and input at the frame rate; then wait for the wall clock to reach this tick
  const auto frame = [&] {
    const Clock::time_point f0 = Clock::now();
    HandleInput(tick);
    UpdateViews(tick);
    DrawFrame(tick, inset_);
    const Clock::time_point f1 = Clock::now();
    window_->Swap();
    swap_time_sum_s_ += std::chrono::duration<double>(Clock::now() - f1).count();
    const double s = std::chrono::duration<double>(Clock::now() - f0).count();
    frame_time_sum_s_ += s;
    worst_frame_s_ = std::max(worst_frame_s_, s);
    ++frames_;
    last_frame_ = f0;
  };
  // behind the wall clock the simulation comes first: a frame then waits up to kMaxFrameGap
  const double frame_period = 1.0 / args_.fps;
  do {
    const double since = std::chrono::duration<double>(Clock::now() - last_frame_).count();
    const bool behind = Elapsed() - sim > kDeadlineSlack;
    if (since >= (behind && !paused_ ? kMaxFrameGap : frame_period)) frame();
    if (paused_) {
      const Clock::time_point p0 = Clock::now();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      paused_s_ += std::chrono::duration<double>(Clock::now() - p0).count();
      continue;
    }
    const double ahead = sim - Elapsed();
    if (ahead <= 0) break;
    const double to_frame =
        frame_period - std::chrono::duration<double>(Clock::now() - last_frame_).count();
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(ahead, to_frame)));
  } while (!quit_ && !restart_);
  last_return_ = Clock::now();
  return !quit_ && !restart_;
}

void Session::Finish(const experiments::TrialResult& r) {
  op_.WriteRecording(out_ / "operator.csv");
  // the batch trial that replays the recording: same config, recorded operator, hold replay
  experiments::TrialOptions replay = o_;
  replay.name = o_.name + "_replay";
  replay.operator_kind = experiments::OperatorKind::kRecorded;
  replay.recorded = operators::RecordedOptions{};
  replay.recorded.file = std::filesystem::absolute(out_ / "operator.csv");
  replay.recorded.hold = true;
  replay.time_limit_s = op_.samples().empty() ? 0.0 : op_.samples().back().t;
  replay.video.reset();
  core::WriteFileAtomically(out_ / "replay.yaml", experiments::ResolvedConfigYaml(replay));
  {
    core::AtomicFile grabs(out_ / "grabs.csv");
    grabs.stream() << grabs_.str();
    grabs.Commit();
  }
  nlohmann::json j;
  j["gl_renderer"] = gl_renderer_;
  j["width"] = window_ ? window_->width() : 0;
  j["height"] = window_ ? window_->height() : 0;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["control_ticks"] = ticks_;
  j["frames"] = frames_;
  j["frame_rate_hz"] = r.wall_time_s > 0 ? frames_ / r.wall_time_s : 0.0;
  j["mean_frame_ms"] = frames_ > 0 ? 1e3 * frame_time_sum_s_ / frames_ : 0.0;
  j["mean_swap_ms"] = frames_ > 0 ? 1e3 * swap_time_sum_s_ / frames_ : 0.0;
  j["worst_frame_ms"] = 1e3 * worst_frame_s_;
  j["worst_tick_ms"] = 1e3 * worst_tick_s_;
  j["worst_lag_ms"] = 1e3 * worst_lag_s_;
  j["late_ticks"] = late_ticks_;
  j["deadline_slack_ms"] = 1e3 * kDeadlineSlack;
  j["success"] = r.success;
  j["recorded_samples"] = op_.samples().size();
  j["space_mouse"] = !SpaceMouse::Supported() ? "not built (libspnav-dev absent)"
                     : space_mouse_.open()    ? "connected (spacenavd)"
                                              : "no spacenavd";
  j["ghost"] = args_.ghost;
  if (window_) {  // the view's axes in W: what a drag, the wheel and the nudges move along
    double right[3], up[3], forward[3];
    window_->CameraAxes(truth_, right, up, forward);
    j["camera_right"] = {right[0], right[1], right[2]};
    j["camera_up"] = {up[0], up[1], up[2]};
    j["camera_forward"] = {forward[0], forward[1], forward[2]};
  }
  core::WriteFileAtomically(out_ / "live.json", j.dump(2) + "\n");
  std::printf(
      "live %s: %s, %.2f s simulated in %.2f s; %ld frames (%.1f fps, %.1f ms per frame), worst "
      "tick %.1f ms, worst lag %.1f ms, %ld late ticks\n  outputs in %s (replay: teleassist trial "
      "%s)\n",
      o_.name.c_str(), r.success ? "success" : "no success", r.sim_time_s, r.wall_time_s, frames_,
      j["frame_rate_hz"].get<double>(), j["mean_frame_ms"].get<double>(), 1e3 * worst_tick_s_,
      1e3 * worst_lag_s_, late_ticks_, out_.c_str(), (out_ / "replay.yaml").c_str());
  FreeData();
}

// a display and a working GLFW before anything is composed
void CheckDisplay() {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    throw NoDisplayError("no display: set DISPLAY or run under xvfb-run");
  }
  if (glfwInit() != GLFW_TRUE) {
    throw NoDisplayError("no display: set DISPLAY or run under xvfb-run (cannot open '" +
                         std::string(display) + "')");
  }
}

int Run(int argc, char** argv) {
  Args args;
  CLI::App app{
      "teleassist live: drive the master arm yourself and see the remote scene through the delay.\n"
      "Mouse: left drag moves the hand in the view plane, wheel moves it in depth, right drag or\n"
      "Shift+drag rotates. Keys: arrows / PageUp / PageDown nudge 1 cm, A/D roll, C close, O "
      "open,\n"
      "Space toggle gripper, 1-9 the registered modes (1 dc, 2 sc, 3 ac, 4 vfc, 5 blend, ...),\n"
      "P pause, H hand back to start, R restart the trial, I inset of the "
      "true scene, G ghost (with --ghost), S screenshot, Esc/Q quit. Exit 69 without a display.",
      "teleassist-live"};
  app.add_option("config", args.config, "trial config (YAML)")->required();
  app.add_option("--out", args.out, "output folder (default results/live/<name>)");
  app.add_option("--seed", args.seed, "override the config's seed");
  app.add_option("--time-limit", args.time_limit_s, "override time_limit_s (s)");
  app.add_option("--camera", args.camera, "the view's model camera")->capture_default_str();
  app.add_option("--width", args.width, "window width")->capture_default_str();
  app.add_option("--height", args.height, "window height")->capture_default_str();
  app.add_option("--fps", args.fps, "frame rate cap")->capture_default_str();
  app.add_flag("--inset", args.inset, "start with the inset of the true scene");
  app.add_flag("--ghost", args.ghost,
               "predictive display: a ghost of the hand where the remote side will be asked to "
               "go when the newest command arrives (the assistance engine's reference, from a copy "
               "of the engine on the operator side); G hides/shows it");
  app.add_option("--grab-at", args.grab_at,
                 "simulation times at which to write grab_<t>_perceived.png and _true.png")
      ->delimiter(',');
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    CheckDisplay();
    experiments::TrialOptions options =
        experiments::LoadTrialConfig(args.config, TELEASSIST_SOURCE_DIR);
    if (!args.seed.empty()) options.seed = std::stoull(args.seed);
    if (args.time_limit_s > 0) options.time_limit_s = args.time_limit_s;
    options.quiet = true;
    std::sort(args.grab_at.begin(), args.grab_at.end());
    const std::filesystem::path out = args.out.empty() ? "results/live/" + options.name : args.out;
    std::filesystem::create_directories(out);
    Session session(options, args, out);
    experiments::TrialHooks hooks;
    hooks.make_operator = [&session](const core::Pose& X) { return session.MakeOperator(X); };
    hooks.on_tick = [&session](const experiments::TrialTick& t) { return session.OnTick(t); };
    // R restarts: the trial runs again into the same folder (the window stays open)
    for (;;) {
      const experiments::TrialResult r = experiments::RunTrial(options, out, hooks);
      if (!session.restart_requested()) {
        session.Finish(r);
        break;
      }
      std::printf("live %s: restarted at %.2f s (R)\n", options.name.c_str(), r.sim_time_s);
      std::fflush(stdout);
      session.Restart();
    }
  } catch (const NoDisplayError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kNoDisplayExit;
  } catch (const core::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal error: %s\n", e.what());
    return static_cast<int>(core::ExitCode::kInternal);
  }
  return 0;
}

}  // namespace
}  // namespace teleassist::live

int main(int argc, char** argv) { return teleassist::live::Run(argc, argv); }
