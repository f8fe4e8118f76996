// The predictive display's engine copy on the operator side (predictor.hpp).
#include "teleassist/live/predictor.hpp"

#include <cmath>
#include <stdexcept>

namespace teleassist::live {

Predictor::Predictor(const assist::AssistOptions& assistance, const assist::EngineSetup& setup,
                     const std::string& config_file, const PredictorOptions& options)
    : options_(options), control_dt_(setup.control_dt) {
  if (!(options.uplink_delay_s >= 0) || options.queue_capacity < 1 || !(control_dt_ > 0)) {
    throw std::invalid_argument(
        "Predictor: uplink delay must be >= 0, queue capacity >= 1, control_dt > 0");
  }
  engine_ = std::make_unique<assist::Engine>(assistance, setup, config_file);
  engine_out_ = engine_->MakeOutput();
  queue_.resize(static_cast<std::size_t>(options.queue_capacity));
  arm_.Resize(7);
}

Predictor::~Predictor() = default;

// one tick of the copy at `remote_time`, holding the packet the remote side holds then
void Predictor::EngineTick(double remote_time, const Tick* tick) {
  rx_.has_packet = tick != nullptr && tick->has_packet;
  rx_.fresh = false;
  if (rx_.has_packet) {
    rx_.fresh = tick->packet.send_time != last_send_time_;
    last_send_time_ = tick->packet.send_time;
    rx_.packet = tick->packet;
    rx_.send_time = tick->packet.send_time;
    rx_.age_s = tick->time - tick->packet.send_time + options_.uplink_delay_s;
  }
  assist::EngineInput in;
  in.time = remote_time;
  in.uplink = &rx_;
  in.arm = &arm_;
  in.objects = &objects_;
  engine_->Step(in, &engine_out_);  // kOk or kNotFinite (inputs checked by Step() below)
}

core::Status Predictor::Step(const PredictorInput& input, PredictorOutput* output) {
  if (input.downlink == nullptr || output == nullptr) return core::Status::kSizeMismatch;
  if (!std::isfinite(input.time)) return core::Status::kNotFinite;
  Tick now{input.time, input.sent != nullptr, {}};
  if (input.sent != nullptr) now.packet = *input.sent;
  const delay::Received<teleop::DownlinkPacket>& down = *input.downlink;
  if (!down.has_packet) {  // not started: hold the tick for the start
    if (queued_ == queue_.size()) {
      for (std::size_t i = 1; i < queued_; ++i) queue_[i - 1] = queue_[i];
      --queued_;
      dropped_ = true;
    }
    queue_[queued_++] = now;
    output->valid = false;
    return core::Status::kOk;
  }
  if (!down.packet.X_ee.p.allFinite() || !down.packet.X_ee.q.allFinite()) {
    return core::Status::kNotFinite;
  }
  // the perceived remote state: the arm's end-effector, the objects as the operator sees them
  arm_.time = down.packet.send_time;
  arm_.X_WE = down.packet.X_ee;
  arm_.V_WE = down.packet.V_ee;
  objects_ = teleop::Perceive(down.packet.objects, options_.perception);
  const double d = options_.uplink_delay_s;
  if (!started_) {
    started_ = true;
    // the remote ticks before the first packet arrives (remote time < d), then the held ticks
    const long before = std::lround(d / control_dt_);
    for (long k = 0; k < before; ++k) EngineTick(static_cast<double>(k) * control_dt_, nullptr);
    for (std::size_t i = 0; i < queued_; ++i) EngineTick(queue_[i].time + d, &queue_[i]);
    queued_ = 0;
  }
  EngineTick(input.time + d, &now);
  output->valid = true;
  output->X_ghost.p = engine_out_.reference.mu.head<3>();
  output->X_ghost.q = engine_out_.reference.mu.tail<4>();
  output->arrival_s = input.time + d;
  output->mode = engine_out_.mode;
  output->fallback = engine_out_.fallback;
  output->state = engine_out_.state;
  if (dropped_) {
    dropped_ = false;
    return core::Status::kStale;
  }
  return core::Status::kOk;
}

}  // namespace teleassist::live
