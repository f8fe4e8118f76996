// The posture a recorded hand path implies: inverse kinematics along the path (start_pose.hpp).
#include "start_pose.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>

#include "teleassist/core/csv.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::experiments::internal {
namespace {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// A sample counts as reached within these (the reach criterion of tests/integration).
constexpr double kReachPosition = 1e-3;  // m
constexpr double kReachAngle = std::numbers::pi / 180.0;
/// The iteration stops this close.
constexpr double kDonePosition = 1e-7, kDoneAngle = 1e-6;
/// Iterations on the first pose from a start, and per later sample (warm-started).
constexpr int kFirstIterations = 200, kSampleIterations = 30;
/// Metres per radian in the stacked error: makes the orientation part comparable.
constexpr double kRotationWeight = 0.3;
/// Largest joint step per iteration (rad).
constexpr double kMaxStep = 0.3;
/// Levenberg–Marquardt damping λ² = |e|² + floor (Sugihara 2011): Gauss–Newton near the solution,
/// a bounded step far from it or at an unreachable pose.
constexpr double kDampingFloor = 1e-8;
/// Spread of the seeded starts around the hint (rad, per joint).
constexpr double kSeedSpread = 0.8;
/// Two solutions of the first pose closer than this (rad, Euclidean) are the same branch.
constexpr double kSameBranch = 0.3;

struct Residual {
  double position = std::numeric_limits<double>::infinity();
  double angle = std::numeric_limits<double>::infinity();
  bool reached() const { return position <= kReachPosition && angle <= kReachAngle; }
};

class Ik {
 public:
  /// `rotation_weight` 0: position only (the orientation left free).
  Ik(const sim::Model& model, const sim::Arm& arm, double rotation_weight = kRotationWeight)
      : rotation_weight_(rotation_weight),
        m_(model.get()),
        data_(model),
        arm_(arm),
        jacp_(3, model.get()->nv),
        jacr_(3, model.get()->nv),
        J_(6, arm.dof()) {}

  Residual Solve(const core::Pose& X_des, int iterations, Eigen::VectorXd* q) {
    const core::ArmLimits& limits = arm_.limits();
    const Eigen::Matrix3d R_des = core::QuatToRotation(X_des.q);
    Residual r;
    for (int it = 0;; ++it) {
      Eigen::Matrix<double, 6, 1> e = Error(*q, X_des.p, R_des, &r);
      const bool oriented = rotation_weight_ == 0.0 || r.angle < kDoneAngle;
      if (it == iterations || (r.position < kDonePosition && oriented)) return r;
      mj_jacSite(m_, data_.get(), jacp_.data(), jacr_.data(), arm_.site_id());
      for (int i = 0; i < arm_.dof(); ++i) {
        J_.block<3, 1>(0, i) = jacp_.col(arm_.dof_ids()[static_cast<std::size_t>(i)]);
        J_.block<3, 1>(3, i) =
            rotation_weight_ * jacr_.col(arm_.dof_ids()[static_cast<std::size_t>(i)]);
      }
      const Eigen::Matrix<double, 6, 6> A =
          J_ * J_.transpose() +
          (e.squaredNorm() + kDampingFloor) * Eigen::Matrix<double, 6, 6>::Identity();
      Eigen::VectorXd dq = J_.transpose() * A.ldlt().solve(e);
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > kMaxStep) dq *= kMaxStep / largest;
      *q = (*q + dq).cwiseMax(limits.q_min).cwiseMin(limits.q_max);
    }
  }

 private:
  Eigen::Matrix<double, 6, 1> Error(const Eigen::VectorXd& q, const Eigen::Vector3d& p_des,
                                    const Eigen::Matrix3d& R_des, Residual* r) {
    arm_.SetPositions(m_, data_.get(), q);
    mj_kinematics(m_, data_.get());
    mj_comPos(m_, data_.get());
    const core::Pose X = sim::SitePose(data_.get(), arm_.site_id());
    const Eigen::AngleAxisd rotation(R_des * core::QuatToRotation(X.q).transpose());
    Eigen::Matrix<double, 6, 1> e;
    e << p_des - X.p, rotation_weight_ * rotation.angle() * rotation.axis();
    r->position = e.head<3>().norm();
    r->angle = rotation.angle();
    return e;
  }

  double rotation_weight_;
  const mjModel* m_;
  sim::Data data_;
  const sim::Arm& arm_;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp_, jacr_;
  Matrix6Xd J_;
};

double Margin(const Eigen::VectorXd& q, const core::ArmLimits& limits, int* joint) {
  double margin = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double d = std::min(q(i) - limits.q_min(i), limits.q_max(i) - q(i));
    if (d < margin) {
      margin = d;
      *joint = static_cast<int>(i);
    }
  }
  return margin;
}

// the wrist flipped (w0 ± π, −w1, w2 ± π: the same hand orientation for a Baxter-like wrist, up
// to its 1 cm offset, which the IK then removes), toward the middle of each range
Eigen::VectorXd WristFlip(Eigen::VectorXd q) {
  if (q.size() != 7) return q;
  q(4) += q(4) > 0 ? -std::numbers::pi : std::numbers::pi;
  q(5) = -q(5);
  q(6) += q(6) > 0 ? -std::numbers::pi : std::numbers::pi;
  return q;
}

// the hint and seeded perturbations of it
std::vector<Eigen::VectorXd> Starts(const Eigen::VectorXd& hint) {
  std::vector<Eigen::VectorXd> starts = {hint};
  std::mt19937 rng(20261222);
  std::normal_distribution<double> spread(0.0, kSeedSpread);
  for (int s = 0; s < kPostureSeeds; ++s) {
    Eigen::VectorXd q = hint;
    for (Eigen::Index i = 0; i < q.size(); ++i) q(i) += spread(rng);
    starts.push_back(q);
  }
  return starts;
}

// one branch continued along the path; given a reached path to beat (`rival`), it stops as soon
// as it cannot win (its margin below the rival's, or a sample missed): the result is then marked
// unreached
JointPath Continue(Ik* ik, const sim::Arm& arm, const std::vector<double>& t,
                   const std::vector<core::Pose>& path, Eigen::VectorXd q,
                   const JointPath* rival = nullptr) {
  JointPath out;
  out.t = t;
  out.min_margin_rad = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (rival != nullptr &&
        (out.min_margin_rad <= rival->min_margin_rad || out.worst_position_m > kReachPosition ||
         out.worst_angle_rad > kReachAngle)) {
      out.worst_position_m = std::numeric_limits<double>::infinity();
      return out;
    }
    const Residual r = ik->Solve(path[i], kSampleIterations, &q);
    out.worst_position_m = std::max(out.worst_position_m, r.position);
    out.worst_angle_rad = std::max(out.worst_angle_rad, r.angle);
    int joint = -1;
    const double margin = Margin(q, arm.limits(), &joint);
    if (margin < out.min_margin_rad) {
      out.min_margin_rad = margin;
      out.margin_joint = joint;
    }
    out.q.push_back(q);
  }
  return out;
}

bool Reached(const JointPath& p) {
  return p.worst_position_m <= kReachPosition && p.worst_angle_rad <= kReachAngle;
}

// a reached path beats one that is not; among reached ones the larger margin, among the others
// the smaller residual
bool Better(const JointPath& a, const JointPath& b) {
  if (Reached(a) != Reached(b)) return Reached(a);
  if (Reached(a)) return a.min_margin_rad > b.min_margin_rad;
  return a.worst_position_m + kRotationWeight * a.worst_angle_rad <
         b.worst_position_m + kRotationWeight * b.worst_angle_rad;
}

}  // namespace

JointPath SolveJointPath(const sim::Model& model, const sim::Arm& arm, const std::vector<double>& t,
                         const std::vector<core::Pose>& path, const Eigen::VectorXd& q_hint,
                         bool search) {
  if (path.empty() || t.size() != path.size())
    throw std::invalid_argument("SolveJointPath(): t and path must be non-empty and of one size");
  if (q_hint.size() != arm.dof())
    throw std::invalid_argument("SolveJointPath(): q_hint needs one entry per joint");
  Ik ik(model, arm);
  const core::ArmLimits& limits = arm.limits();
  std::vector<Eigen::VectorXd> branches;
  JointPath best;
  bool have_best = false;
  // every start solved on the first pose, and each new solution's wrist flip as a start of its own
  std::vector<Eigen::VectorXd> starts = search ? Starts(q_hint) : std::vector{q_hint};
  for (std::size_t k = 0; k < starts.size(); ++k) {
    Eigen::VectorXd q = starts[k].cwiseMax(limits.q_min).cwiseMin(limits.q_max);
    const Residual r = ik.Solve(path.front(), kFirstIterations, &q);
    if (!r.reached()) continue;
    const bool known = std::any_of(branches.begin(), branches.end(), [&](const Eigen::VectorXd& b) {
      return (b - q).norm() < kSameBranch;
    });
    if (known) continue;
    branches.push_back(q);
    if (search) starts.push_back(WristFlip(q));
    JointPath candidate =
        Continue(&ik, arm, t, path, q, have_best && Reached(best) ? &best : nullptr);
    if (!have_best || Better(candidate, best)) {
      best = std::move(candidate);
      have_best = true;
    }
  }
  if (!have_best) best = Continue(&ik, arm, t, path, q_hint);  // nothing reached: the hint's
  best.branches = static_cast<int>(branches.size());
  return best;
}

// position-only IK (the orientation free): its workspace's state is set from q before every
// evaluation, so one workspace serves any number of calls with the same results
struct ReachChecker::Impl {
  Impl(const sim::Model& model, const sim::Arm& arm) : ik(model, arm, 0.0), limits(arm.limits()) {}
  Ik ik;
  const core::ArmLimits& limits;
};

ReachChecker::ReachChecker(const sim::Model& model, const sim::Arm& arm)
    : impl_(std::make_unique<Impl>(model, arm)) {}

ReachChecker::~ReachChecker() = default;

double ReachChecker::Distance(const core::Pose& X, const Eigen::VectorXd& q_hint) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& start : Starts(q_hint)) {
    Eigen::VectorXd q = start.cwiseMax(impl_->limits.q_min).cwiseMin(impl_->limits.q_max);
    const Residual r = impl_->ik.Solve(X, kFirstIterations, &q);
    if (r.position <= kReachPosition) return r.position;
    best = std::min(best, r.position);
  }
  return best;
}

double ReachResidual(const sim::Model& model, const sim::Arm& arm, const core::Pose& X,
                     const Eigen::VectorXd& q_hint) {
  return ReachChecker(model, arm).Distance(X, q_hint);
}

void JointPathAt(const JointPath& path, double time, Eigen::VectorXd* q) {
  const std::vector<double>& t = path.t;
  if (time <= t.front()) {
    *q = path.q.front();
    return;
  }
  if (time >= t.back()) {
    *q = path.q.back();
    return;
  }
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
  const double u = (time - t[i]) / (t[i + 1] - t[i]);
  *q = (1.0 - u) * path.q[i] + u * path.q[i + 1];
}

RecordedPostures SolveRecordedPostures(const sim::Model& model, const sim::Arm& master,
                                       const sim::Arm& remote, const teleop::ClutchMap& clutch,
                                       const std::filesystem::path& recording,
                                       const Eigen::VectorXd& master_hint,
                                       const Eigen::VectorXd& remote_hint) {
  const operators::Recording rec = operators::ReadRecording(recording);
  std::vector<core::Pose> master_path;
  master_path.reserve(rec.pose.size());
  for (const core::Pose& X : rec.pose) master_path.push_back(clutch.RemoteToMaster(X));
  RecordedPostures out;
  out.remote = SolveJointPath(model, remote, rec.t, rec.pose, remote_hint);
  out.master = SolveJointPath(model, master, rec.t, master_path, master_hint);
  return out;
}

std::string PostureDetail(const JointPath& path) {
  return fmt::format(
      "from the recorded path ({} IK branches of its first pose): smallest joint-limit margin "
      "(rad) along it, at joint {}; IK residual up to {:.2g} m, {:.2g} deg",
      path.branches, path.margin_joint + 1, path.worst_position_m,
      path.worst_angle_rad * 180.0 / std::numbers::pi);
}

std::string GripDetail(const operators::DerivedGrip& grip) {
  return "recording time (s) the gripper closes (the hand's dwell at frame 1); it opens at " +
         core::FormatNumber(grip.open_t) + " s (the end of its dwell at frame 2)";
}

}  // namespace teleassist::experiments::internal
