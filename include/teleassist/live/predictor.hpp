#pragma once
/// @file
/// The predictive display's model (beyond the paper): where the remote hand will be asked to go
/// when the operator's newest command arrives, computed on the operator side by a copy of the
/// remote assistance engine (same models, same options, same mode requests), fed with what the
/// operator side knows: the packets it sent, the nominal uplink delay from the config, and the
/// remote state and task objects as the downlink shows them, through the operator's perception.
///
/// The copy runs on the remote side's clock shifted by the uplink delay d: at operator time t it
/// takes the tick the remote engine takes at t + d, with the packet the remote side then holds
/// (the newest sent at or before t; age t − send_time + d). Its state at t is therefore the remote
/// engine's at t + d for everything that comes through the uplink (command stream, mode
/// requests, the occupancy filter on the commands), and its reference pose μ (the pose the remote
/// tracker follows, EngineOutput::reference) is the ghost. What it cannot know exactly: the remote
/// arm (the policies that act by themselves, autonomous control, observe it; the copy sees the
/// arm one downlink delay late, i.e. d + d_down behind the time it models), jitter and loss (the
/// nominal delay is used), and the true objects (it uses the perceived ones, as the operator
/// does). With zero delay and no perception error the ghost is the remote engine's reference; in
/// direct control it is the command just sent.
///
/// Start: the copy starts at the first downlink packet (the remote state at time 0 and the
/// objects), catching up in one call over the remote ticks before it: d/dt ticks without a packet
/// (the remote side has none before the first one arrives) and then every operator tick held in
/// the queue since time 0 with its packet, so that its history is the remote engine's.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "teleassist/assist/engine.hpp"
#include "teleassist/core/status.hpp"
#include "teleassist/delay/delay_line.hpp"
#include "teleassist/teleop/task.hpp"

namespace teleassist::live {

struct PredictorOptions {
  double uplink_delay_s = 0.0;  ///< the uplink's nominal one-way delay (config uplink.delay_s)
  teleop::PerceptionError perception;  ///< the operator's belief errors about the objects
  /// Operator ticks the start can hold before the first downlink packet (one per control tick:
  /// at least (downlink delay + jitter + stream period) × control rate).
  int queue_capacity = 4096;
};

/// Per operator control tick.
struct PredictorInput {
  double time = 0.0;                           ///< operator-side simulation time (s)
  const teleop::UplinkPacket* sent = nullptr;  ///< newest packet sent (nullptr: none yet)
  /// The newest downlink packet (the perceived remote state and objects).
  const delay::Received<teleop::DownlinkPacket>* downlink = nullptr;
};

struct PredictorOutput {
  bool valid = false;      ///< false until the copy has started (first downlink packet)
  core::Pose X_ghost;      ///< the copy's reference pose μ at `arrival_s` (W)
  double arrival_s = 0.0;  ///< the remote time the copy models: time + uplink delay
  int mode = 0;            ///< the copy's active mode (registry index)
  bool fallback = false;   ///< its tick fell back to direct control (out of support)
  int state = -1;          ///< its filter's most likely state
};

class Predictor {
 public:
  /// Builds the engine copy (loads the models). @throws as assist::Engine's constructor;
  /// std::invalid_argument on a negative delay or a queue capacity < 1.
  Predictor(const assist::AssistOptions& assistance, const assist::EngineSetup& setup,
            const std::string& config_file, const PredictorOptions& options);
  ~Predictor();
  Predictor(const Predictor&) = delete;
  Predictor& operator=(const Predictor&) = delete;

  /// One operator tick. No throw; no allocation but in the starting call (the first with a
  /// downlink packet), which runs the engine copy's first Step (assist::Engine sizes its filter
  /// inputs there, as on the remote engine's first tick). Statuses: kOk (output valid or not yet
  /// started); kSizeMismatch (a null input pointer); kNotFinite (non-finite time or perceived pose:
  /// output unchanged); kStale (the queue filled before the first downlink packet: the copy started
  /// without its oldest ticks; output valid).
  core::Status Step(const PredictorInput& input, PredictorOutput* output);

  const assist::EngineOutput& engine_output() const { return engine_out_; }

 private:
  struct Tick {
    double time;
    bool has_packet;
    teleop::UplinkPacket packet;
  };
  void EngineTick(double remote_time, const Tick* tick);

  PredictorOptions options_;
  double control_dt_;
  std::unique_ptr<assist::Engine> engine_;
  assist::EngineOutput engine_out_;
  std::vector<Tick> queue_;
  std::size_t queued_ = 0;
  bool dropped_ = false, started_ = false;
  double last_send_time_ = -1.0;
  core::ArmState arm_;
  teleop::TaskObjects objects_;
  delay::Received<teleop::UplinkPacket> rx_;
};

}  // namespace teleassist::live
