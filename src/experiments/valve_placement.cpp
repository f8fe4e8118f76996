// The valve angle toward a recorded point (valve_placement.hpp).
#include "teleassist/experiments/valve_placement.hpp"

#include <mujoco/mujoco.h>

#include <cmath>

#include "teleassist/core/error.hpp"
#include "teleassist/sim/model.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::experiments {

double ValveAngleToward(const robot::ComposeOptions& compose, const Eigen::Vector3d& p) {
  robot::ComposeOptions c = compose;
  c.workcell.valve_angle = 0.0;
  const sim::Model model = sim::Model::FromString(robot::ComposeWorkcell(c), "valve_angle.xml");
  const mjModel* m = model.get();
  sim::Data data(model);
  mjData* d = data.get();
  const int hinge = sim::ObjectId(m, mjOBJ_JOINT, "valve_hinge");
  d->qpos[m->jnt_qposadr[hinge]] = 0.0;
  mj_kinematics(m, d);
  const Eigen::Vector3d axis = Eigen::Vector3d(d->xaxis + 3 * hinge).normalized();
  const Eigen::Vector3d anchor(d->xanchor + 3 * hinge);
  const core::Pose X_handle = sim::SitePose(m, d, "valve_handle");
  // both directions projected on the plane normal to the axis; the angle about the axis from the
  // handle at θ = 0 to p, in the hinge's (right-handed) sense
  const auto project = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3d v = x - anchor;
    return Eigen::Vector3d(v - v.dot(axis) * axis);
  };
  const Eigen::Vector3d from = project(X_handle.p), to = project(p);
  if (!(to.norm() > 1e-9)) {
    throw core::FileFormatError(compose.stage.string(), "valve_hinge",
                                "the point lies on the valve axis: no angle points at it");
  }
  return std::atan2(axis.dot(from.cross(to)), from.dot(to));
}

}  // namespace teleassist::experiments
