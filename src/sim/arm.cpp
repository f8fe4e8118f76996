#include "teleassist/sim/arm.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "teleassist/core/error.hpp"
#include "teleassist/sim/simulation.hpp"

namespace teleassist::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void Fail(const mjModel* m, const std::string& problem) {
  throw core::FileFormatError(ModelLabel(m), "", problem);
}

}  // namespace

const std::vector<std::string>& Arm::BaxterJoints() {
  static const std::vector<std::string> kJoints = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  return kJoints;
}

Arm::Arm(const mjModel* m, const std::string& prefix, const std::string& site)
    : Arm(m, prefix, site, BaxterJoints()) {}

Arm::Arm(const mjModel* m, const std::string& prefix, const std::string& site,
         const std::vector<std::string>& joints)
    : prefix_(prefix), nv_(m->nv), nbody_(m->nbody) {
  const int n = static_cast<int>(joints.size());
  if (n == 0) throw std::invalid_argument("sim::Arm(): empty joint list");
  site_id_ = mj_name2id(m, mjOBJ_SITE, site.c_str());
  if (site_id_ < 0) {
    Fail(m, "arm '" + prefix + "': no end-effector site '" + site +
                "' (sites: " + ObjectNames(m, mjOBJ_SITE) + ")");
  }
  limits_.q_min.resize(n);
  limits_.q_max.resize(n);
  limits_.qd_max.resize(n);
  limits_.tau_max.resize(n);
  ctrl_per_torque_.resize(n);
  for (int i = 0; i < n; ++i) {
    const std::string name = prefix + joints[i];
    // the joint: one dof, hinge or slide
    const int joint = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (joint < 0) {
      Fail(m, "arm '" + prefix + "': no joint '" + name +
                  "' (joints: " + ObjectNames(m, mjOBJ_JOINT) + ")");
    }
    if (m->jnt_type[joint] != mjJNT_HINGE && m->jnt_type[joint] != mjJNT_SLIDE) {
      Fail(m, "arm '" + prefix + "': joint '" + name + "' is not a hinge or slide joint");
    }
    joint_ids_.push_back(joint);
    dof_ids_.push_back(m->jnt_dofadr[joint]);
    qpos_ids_.push_back(m->jnt_qposadr[joint]);
    limits_.q_min(i) = m->jnt_limited[joint] ? m->jnt_range[2 * joint] : -kInf;
    limits_.q_max(i) = m->jnt_limited[joint] ? m->jnt_range[2 * joint + 1] : kInf;

    // the actuator: a motor of the same name on that joint, force = gear · gain · ctrl
    const int actuator = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    if (actuator < 0) {
      Fail(m, "arm '" + prefix + "': no actuator '" + name +
                  "' (actuators: " + ObjectNames(m, mjOBJ_ACTUATOR) + ")");
    }
    if (m->actuator_trntype[actuator] != mjTRN_JOINT || m->actuator_trnid[2 * actuator] != joint) {
      Fail(m, "arm '" + prefix + "': actuator '" + name + "' does not act on joint '" + name + "'");
    }
    const double gear = m->actuator_gear[6 * actuator];
    const double gain = m->actuator_gainprm[mjNGAIN * actuator];
    if (m->actuator_dyntype[actuator] != mjDYN_NONE ||
        m->actuator_gaintype[actuator] != mjGAIN_FIXED ||
        m->actuator_biastype[actuator] != mjBIAS_NONE || gear * gain == 0.0) {
      Fail(m, "arm '" + prefix + "': actuator '" + name +
                  "' is not a torque motor (expected <motor>: no dynamics, fixed nonzero gain, "
                  "no bias)");
    }
    actuator_ids_.push_back(actuator);
    ctrl_per_torque_(i) = 1.0 / (gear * gain);
    double tau_max = kInf;
    if (m->actuator_ctrllimited[actuator]) {
      const double lo = m->actuator_ctrlrange[2 * actuator];
      const double hi = m->actuator_ctrlrange[2 * actuator + 1];
      tau_max = std::abs(gear * gain) * std::min(std::abs(lo), std::abs(hi));
    }
    if (m->actuator_forcelimited[actuator]) {
      const double lo = m->actuator_forcerange[2 * actuator];
      const double hi = m->actuator_forcerange[2 * actuator + 1];
      tau_max = std::min(tau_max, std::abs(gear) * std::min(std::abs(lo), std::abs(hi)));
    }
    limits_.tau_max(i) = tau_max;

    // the speed limit: MJCF has none, so an optional custom numeric carries it
    const std::string numeric = name + "_qd_max";
    const int id = mj_name2id(m, mjOBJ_NUMERIC, numeric.c_str());
    limits_.qd_max(i) =
        id >= 0 && m->numeric_size[id] >= 1 ? m->numeric_data[m->numeric_adr[id]] : kInf;
  }
  jacp_.setZero(3, nv_);
  jacr_.setZero(3, nv_);
  mass_adr_.resize(static_cast<std::size_t>(n * n));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i)
      mass_adr_[static_cast<std::size_t>(j * n + i)] = MassAddress(m, i, j);
  }
}

// where M(dof a, dof b) of two of the arm's dofs is in qM, or −1 for a structural zero: qM holds,
// from dof_Madr[i] on, row i at i and at its ancestors in dof_parentid order, as mj_fullM reads it
int Arm::MassAddress(const mjModel* m, int a, int b) const {
  int i = dof_ids_[a], j = dof_ids_[b];
  if (i < j) std::swap(i, j);  // a dof's ancestors have smaller indices
  int adr = m->dof_Madr[i];
  for (int k = i; k > j; k = m->dof_parentid[k]) {
    if (m->dof_parentid[k] < j) return -1;  // j is not an ancestor of i
    ++adr;
  }
  return adr;
}

void Arm::CheckModel(const mjModel* m, const char* caller) const {
  if (m->nv != nv_ || m->nbody != nbody_) {
    throw std::invalid_argument(std::string("sim::Arm::") + caller +
                                "(): model has nv = " + std::to_string(m->nv) + ", the arm '" +
                                prefix_ + "' was built for nv = " + std::to_string(nv_));
  }
}

void Arm::Read(const mjModel* m, const mjData* d, core::ArmState* state,
               BiasTerms bias_terms) const {
  CheckModel(m, "Read");
  const int n = dof();
  if (state->dof() != n || state->J.cols() != n || state->M.rows() != n ||
      state->bias.size() != n) {
    throw std::invalid_argument("sim::Arm::Read(): state is sized for " +
                                std::to_string(state->dof()) + " joints, expected " +
                                std::to_string(n) + " (call ArmState::Resize)");
  }
  state->time = d->time;

  // joint positions, velocities and bias forces: M q̈ = τ + qfrc_passive − qfrc_bias (+ constraint
  // forces), so the complete bias is qfrc_bias − qfrc_passive
  const bool passive = bias_terms == BiasTerms::kComplete;
  for (int i = 0; i < n; ++i) {
    const int dof = dof_ids_[i];
    state->q(i) = d->qpos[qpos_ids_[i]];
    state->qd(i) = d->qvel[dof];
    state->bias(i) = passive ? d->qfrc_bias[dof] - d->qfrc_passive[dof] : d->qfrc_bias[dof];
  }

  // site pose
  state->X_WE = SitePose(d, site_id_);

  // site Jacobian on the arm's dofs
  mj_jacSite(m, d, jacp_.data(), jacr_.data(), site_id_);
  for (int i = 0; i < n; ++i) {
    state->J.block<3, 1>(0, i) = jacp_.col(dof_ids_[i]);
    state->J.block<3, 1>(3, i) = jacr_.col(dof_ids_[i]);
  }

  // arm block of the joint-space mass matrix, read from MuJoCo's sparse qM (the entries mj_fullM
  // would copy, without filling the whole nv × nv matrix for each arm)
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int adr = mass_adr_[static_cast<std::size_t>(j * n + i)];
      state->M(i, j) = adr >= 0 ? d->qM[adr] : 0.0;
    }
  }

  // velocity-product spatial acceleration of the site's body, [rot; lin] at the subtree com:
  // Σ over the chain's dofs of cdof_dot · qvel (cacc with qacc = 0 and no gravity)
  const int body = m->site_bodyid[site_id_];
  mjtNum cacc[6] = {0, 0, 0, 0, 0, 0};
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    for (int k = 0; k < m->body_dofnum[b]; ++k) {
      const int dof = m->body_dofadr[b] + k;
      for (int r = 0; r < 6; ++r) cacc[r] += d->cdof_dot[6 * dof + r] * d->qvel[dof];
    }
  }
  // move acceleration and velocity to the site point (world orientation)
  const mjtNum* site_pos = d->site_xpos + 3 * site_id_;
  const mjtNum* com = d->subtree_com + 3 * m->body_rootid[body];
  mjtNum acc[6], vel[6];
  mju_transformSpatial(acc, cacc, 0, site_pos, com, nullptr);
  mju_transformSpatial(vel, d->cvel + 6 * body, 0, site_pos, com, nullptr);
  // classical linear acceleration of the point: spatial + ω × v
  mjtNum correction[3];
  mju_cross(correction, vel, vel + 3);
  for (int r = 0; r < 3; ++r) {
    state->Jdot_qd(r) = acc[3 + r] + correction[r];
    state->Jdot_qd(3 + r) = acc[r];
    state->V_WE(r) = vel[3 + r];
    state->V_WE(3 + r) = vel[r];
  }
}

void Arm::WriteTorques(mjData* d, const Eigen::Ref<const Eigen::VectorXd>& tau) const {
  if (tau.size() != dof()) {
    throw std::invalid_argument("sim::Arm::WriteTorques(): tau has " + std::to_string(tau.size()) +
                                " entries, expected " + std::to_string(dof()));
  }
  for (int i = 0; i < dof(); ++i) d->ctrl[actuator_ids_[i]] = tau(i) * ctrl_per_torque_(i);
}

void Arm::SetPositions(const mjModel* m, mjData* d,
                       const Eigen::Ref<const Eigen::VectorXd>& q) const {
  CheckModel(m, "SetPositions");
  if (q.size() != dof()) {
    throw std::invalid_argument("sim::Arm::SetPositions(): q has " + std::to_string(q.size()) +
                                " entries, expected " + std::to_string(dof()));
  }
  for (int i = 0; i < dof(); ++i) d->qpos[qpos_ids_[i]] = q(i);
}

void Arm::SetVelocities(const mjModel* m, mjData* d,
                        const Eigen::Ref<const Eigen::VectorXd>& qd) const {
  CheckModel(m, "SetVelocities");
  if (qd.size() != dof()) {
    throw std::invalid_argument("sim::Arm::SetVelocities(): qd has " + std::to_string(qd.size()) +
                                " entries, expected " + std::to_string(dof()));
  }
  for (int i = 0; i < dof(); ++i) d->qvel[dof_ids_[i]] = qd(i);
}

}  // namespace teleassist::sim
