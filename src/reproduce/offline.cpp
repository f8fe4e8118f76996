// Table I offline: the model's output alone (no delay line, tracker or physics), so that model
// error and tracking error can be told apart (offline.hpp → report.hpp).
#include <fmt/format.h>

#include "report.hpp"
#include "teleassist/core/error.hpp"
#include "teleassist/hsmm/adapt.hpp"
#include "teleassist/hsmm/demonstration_io.hpp"
#include "teleassist/hsmm/gmr.hpp"
#include "teleassist/hsmm/learn.hpp"
#include "teleassist/hsmm/model_file.hpp"
#include "teleassist/hsmm/plan.hpp"

namespace teleassist::reproduce {
namespace {

namespace fs = std::filesystem;
constexpr double kCm2 = 1e4;

// The path a mode makes of operator input d in configuration c (positions, one row per step):
// dc — d itself; sc — GMR of the pose model on every sample of d (Eq. 4–9); ac — the plan from
// d's first sample over c's length (Eq. 10–11, the stepwise means); vfc — GMR of the phase model
// on the logistic phase of d's normalised time (the phase a steady operator gives it). A moving
// frame (the valve's handle) is where c's own demonstration had it at the same sample; the plan
// adapts once, to c's frames at its start (the online AC re-plans as the handle turns).
Eigen::MatrixX3d ModePath(const std::string& mode, const hsmm::TpHsmm* model,
                          const hsmm::TpHsmm* phase_model, const hsmm::Demonstration& c,
                          const hsmm::Demonstration& d, double phase_steepness,
                          hsmm::FrameWeighting weighting) {
  const Eigen::Index n = d.pose.rows();
  if (mode == "dc") return d.pose.leftCols<3>();
  const hsmm::TpHsmm& m = mode == "vfc" ? *phase_model : *model;
  hsmm::AdaptedModel adapted(m);
  if (adapted.Adapt(c.frames) != core::Status::kOk)
    throw core::InternalError("offline: the model does not adapt to configuration " + c.source);
  const bool moving = !c.frame_tracks.empty();
  std::vector<core::Pose> frames = c.frames;
  if (mode == "ac") {
    const int steps = static_cast<int>(c.pose.rows());
    hsmm::Planner planner(adapted, steps);
    hsmm::PlanResult plan = planner.MakeResult();
    Eigen::VectorXd xi(m.dim);
    hsmm::AugmentedObservation(m, d.pose.row(0).transpose(), 0.0, xi);
    const core::Status s = planner.Step(xi, &plan);
    if (s != core::Status::kOk && s != core::Status::kNoSupport)
      throw core::InternalError("offline: planning failed for " + d.source);
    return plan.means.leftCols<3>();
  }
  hsmm::GmrOptions options;
  options.compute_jacobian = false;
  options.weighting = weighting;
  hsmm::Gmr gmr(adapted, options);
  hsmm::GmrResult r = gmr.MakeResult();
  Eigen::MatrixX3d out(n, 3);
  Eigen::VectorXd in(m.input_dim);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (mode == "vfc") {
      in(0) = hsmm::LogisticPhase(n > 1 ? static_cast<double>(k) / static_cast<double>(n - 1) : 1.0,
                                  phase_steepness);
    } else {
      in = d.pose.row(k).transpose();
    }
    if (moving) {
      // a moving frame where configuration c had it at the same sample (its own timing)
      const int at = static_cast<int>(std::min<Eigen::Index>(k, c.pose.rows() - 1));
      for (int j = 0; j < static_cast<int>(frames.size()); ++j) frames[j] = c.FrameAt(j, at);
      if (adapted.Adapt(frames) != core::Status::kOk)
        throw core::InternalError("offline: the model does not adapt to " + c.source);
    }
    if (gmr.Step(in, &r) != core::Status::kOk)
      throw core::InternalError("offline: GMR failed on " + d.source);
    out.row(k) = r.mean.head<3>().transpose();
  }
  return out;
}

}  // namespace

OfflineTable OfflineErrors(const std::string& name, teleop::TaskKind task,
                           const std::vector<std::string>& modes,
                           const std::vector<hsmm::Demonstration>& demos,
                           const std::vector<int>& test, const std::vector<OfflineModel>& models) {
  OfflineTable t;
  t.name = name;
  t.task = task;
  for (const OfflineModel& om : models) t.models.push_back(om.info);
  for (const std::string& mode : modes) {
    for (const OfflineModel& om : models) {
      const std::string model = mode == "dc" ? "-" : om.info.variant.name;
      // the configurations seen through the frames the model has
      const std::vector<hsmm::Demonstration> seen =
          om.info.frame_indices.empty() ? demos : hsmm::SelectFrames(demos, om.info.frame_indices);
      for (std::size_t c = 0; c < demos.size(); ++c) {
        const bool in_test =
            std::find(test.begin(), test.end(), static_cast<int>(c) + 1) != test.end();
        const std::optional<SegmentBounds> segments =
            task == teleop::TaskKind::kValve ? ValveSegments(demos[c], kGraspHalf_s) : std::nullopt;
        for (std::size_t d = 0; d < demos.size(); ++d) {
          const Eigen::MatrixX3d path = ModePath(mode, &om.model, &om.phase_model, seen[c], seen[d],
                                                 om.phase_steepness, om.info.variant.weighting);
          const Eigen::MatrixX3d goal = demos[c].pose.leftCols<3>();
          const double e = task == teleop::TaskKind::kTarget ? SquaredEndPointError(path, goal)
                                                             : MeanSquaredPathError(path, goal);
          PairResult r;
          r.error_cm2 = kCm2 * e;
          if (segments) {
            r.segment_cm2 = SegmentErrors(path, goal, *segments);
            for (double& v : r.segment_cm2) v *= kCm2;
          }
          t.errors[{model, mode, in_test}][{static_cast<int>(c) + 1, static_cast<int>(d) + 1}] = r;
        }
      }
      if (mode == "dc") break;  // direct control uses no model
    }
  }
  return t;
}

OfflineModel LearnOffline(const std::vector<hsmm::Demonstration>& demos,
                          const std::vector<int>& train, const ModelVariant& variant) {
  std::vector<hsmm::Demonstration> training;
  for (int i : train) training.push_back(demos[static_cast<std::size_t>(i - 1)]);
  OfflineModel out;
  hsmm::LearnOptions options;
  options.num_states = variant.states;
  hsmm::LearnReport report;
  out.model = hsmm::LearnTpHsmm(training, options, &report);
  options.phase_input = true;
  out.phase_model = hsmm::LearnTpHsmm(training, options);
  out.phase_steepness = options.phase_steepness;
  out.info.variant = variant;
  out.info.parameters = out.model.ParameterCount();
  out.info.phase_parameters = out.phase_model.ParameterCount();
  out.info.frames = out.model.num_frames;
  out.info.log_likelihood = report.log_likelihood.empty() ? 0.0 : report.log_likelihood.back();
  out.info.iterations = report.iterations;
  out.info.unused_states = static_cast<int>(report.states_without_segments.size());
  return out;
}

OfflineModel LoadOffline(const LearnedModel& learned) {
  OfflineModel out;
  out.info = learned;
  out.model = hsmm::LoadModel(learned.model);
  out.phase_model = hsmm::LoadModel(learned.phase_model);
  out.phase_steepness = hsmm::LearnOptions{}.phase_steepness;
  return out;
}

}  // namespace teleassist::reproduce
