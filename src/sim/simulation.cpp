#include "teleassist/sim/simulation.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>

#include "teleassist/sim/handlers.hpp"

namespace teleassist::sim {
namespace {

constexpr std::array<int, 4> kDivergenceWarnings = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC,
                                                    mjWARN_BADCTRL};

const char* TypeName(mjtObj type) {
  switch (type) {
    case mjOBJ_BODY:
      return "body";
    case mjOBJ_JOINT:
      return "joint";
    case mjOBJ_SITE:
      return "site";
    case mjOBJ_CAMERA:
      return "camera";
    case mjOBJ_ACTUATOR:
      return "actuator";
    case mjOBJ_GEOM:
      return "geom";
    case mjOBJ_EQUALITY:
      return "equality";
    default:
      return "object";
  }
}

int CountOf(const mjModel* m, mjtObj type) {
  switch (type) {
    case mjOBJ_BODY:
      return m->nbody;
    case mjOBJ_JOINT:
      return m->njnt;
    case mjOBJ_SITE:
      return m->nsite;
    case mjOBJ_CAMERA:
      return m->ncam;
    case mjOBJ_ACTUATOR:
      return m->nu;
    case mjOBJ_GEOM:
      return m->ngeom;
    case mjOBJ_EQUALITY:
      return m->neq;
    default:
      return 0;
  }
}

[[noreturn]] void ThrowDivergence(const mjData* d, double time_before, int warning) {
  const std::string time = fmt::format("{:.9g}", time_before);
  if (warning < 0) {
    throw DivergenceError(time_before, -1, -1,
                          "simulation diverged at t = " + time +
                              " s: MuJoCo reset the data (time went back to " +
                              fmt::format("{:.9g}", d->time) + " s)");
  }
  const int info = d->warning[warning].lastinfo;
  throw DivergenceError(time_before, warning, info,
                        "simulation diverged at t = " + time + " s: " + WarningName(warning) +
                            " (" + mju_warningText(warning, info) + ")");
}

}  // namespace

namespace {

using StepPhase = void (*)(const mjModel*, mjData*);

// runs one phase of a step (mj_step, mj_step1 or mj_step2) under the error guard and turns a
// divergence (warning raised, data reset) into DivergenceError
void RunCheckedPhase(const mjModel* m, mjData* d, StepPhase phase, const char* name,
                     bool advances_time) {
  // record what a divergence would hide: the time and the warning counters before the step
  const double time_before = d->time;
  std::array<int, kDivergenceWarnings.size()> before{};
  for (std::size_t k = 0; k < kDivergenceWarnings.size(); ++k) {
    before[k] = d->warning[kDivergenceWarnings[k]].number;
  }
  const int pstack = d->pstack;
  char message[1024];
  struct Args {
    const mjModel* m;
    mjData* d;
    StepPhase phase;
  } args{m, d, phase};
  const bool ok = internal::CallWithErrorGuard(
      [](void* context) {
        Args* a = static_cast<Args*>(context);
        a->phase(a->m, a->d);
      },
      &args, message, sizeof(message));
  if (!ok) {
    d->pstack = pstack;  // the longjmp skipped the phase's stack release
    throw MujocoError(fmt::format("{} at t = {:.9g} s: {}", name, time_before, message));
  }
  // a divergence raises a warning and resets the data (the counter restarts from zero and
  // is incremented again, so compare for inequality, and watch the time as well)
  for (std::size_t k = 0; k < kDivergenceWarnings.size(); ++k) {
    if (d->warning[kDivergenceWarnings[k]].number != before[k]) {
      ThrowDivergence(d, time_before, kDivergenceWarnings[k]);
    }
  }
  const bool time_ok = advances_time ? d->time > time_before : d->time == time_before;
  if (!time_ok) {
    for (int warning : kDivergenceWarnings) {
      if (d->warning[warning].number > 0) ThrowDivergence(d, time_before, warning);
    }
    ThrowDivergence(d, time_before, -1);
  }
}

}  // namespace

void Step(const mjModel* m, mjData* d, int n) {
  if (n < 0)
    throw std::invalid_argument("sim::Step(): n = " + std::to_string(n) + ", expected >= 0");
  for (int i = 0; i < n; ++i) {
    RunCheckedPhase(
        m, d, [](const mjModel* mm, mjData* dd) { mj_step(mm, dd); }, "mj_step", true);
  }
}

void Step1(const mjModel* m, mjData* d) {
  RunCheckedPhase(
      m, d, [](const mjModel* mm, mjData* dd) { mj_step1(mm, dd); }, "mj_step1", false);
}

void Step2(const mjModel* m, mjData* d) {
  RunCheckedPhase(
      m, d, [](const mjModel* mm, mjData* dd) { mj_step2(mm, dd); }, "mj_step2", true);
}

void Forward(const mjModel* m, mjData* d) {
  // a bare mj_forward in 2.2.2 writes two inputs of the next mj_step: it renormalises the
  // quaternions in qpos in place and overwrites qacc_warmstart with its solution, which changes
  // the trajectory by round-off from the next contact on. Keep both, so that reading the state
  // never changes the trajectory (the copies live on mjData's own stack: no allocation).
  const int pstack = d->pstack;
  try {
    CallMujoco("mj_forward", [m, d] {
      mjtNum* qpos = mj_stackAlloc(d, m->nq);
      mjtNum* warmstart = mj_stackAlloc(d, m->nv);
      mju_copy(qpos, d->qpos, m->nq);
      mju_copy(warmstart, d->qacc_warmstart, m->nv);
      mj_forward(m, d);
      mju_copy(d->qpos, qpos, m->nq);
      mju_copy(d->qacc_warmstart, warmstart, m->nv);
    });
  } catch (const MujocoError&) {
    d->pstack = pstack;
    throw;
  }
  d->pstack = pstack;
}

const char* WarningName(int warning) {
  switch (warning) {
    case mjWARN_INERTIA:
      return "INERTIA";
    case mjWARN_CONTACTFULL:
      return "CONTACTFULL";
    case mjWARN_CNSTRFULL:
      return "CNSTRFULL";
    case mjWARN_VGEOMFULL:
      return "VGEOMFULL";
    case mjWARN_BADQPOS:
      return "BADQPOS";
    case mjWARN_BADQVEL:
      return "BADQVEL";
    case mjWARN_BADQACC:
      return "BADQACC";
    case mjWARN_BADCTRL:
      return "BADCTRL";
    default:
      return "UNKNOWN";
  }
}

std::string ModelLabel(const mjModel* m) {
  const char* name = m->names;  // the model's own name comes first in the name buffer
  if (name == nullptr || name[0] == '\0') return "model";
  return std::string("model '") + name + "'";
}

std::string ObjectNames(const mjModel* m, mjtObj type) {
  std::string out;
  const int count = CountOf(m, type);
  for (int i = 0; i < count; ++i) {
    const char* name = mj_id2name(m, type, i);
    if (name == nullptr || name[0] == '\0') continue;
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out.empty() ? "none" : out;
}

int ObjectId(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    throw core::FileFormatError(ModelLabel(m), "",
                                std::string("no ") + TypeName(type) + " '" + name + "' (" +
                                    TypeName(type) + "s: " + ObjectNames(m, type) + ")");
  }
  return id;
}

mjvCamera ModelCamera(const mjModel* m, const std::string& name) {
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  if (name.empty()) {
    mjv_defaultFreeCamera(m, &camera);
  } else {
    camera.type = mjCAMERA_FIXED;
    camera.fixedcamid = ObjectId(m, mjOBJ_CAMERA, name);
  }
  return camera;
}

core::Pose SitePose(const mjData* d, int site_id) {
  core::Pose pose;
  pose.p = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site_id);
  mjtNum quat[4];
  mju_mat2Quat(quat, d->site_xmat + 9 * site_id);
  pose.q = core::Quat4(quat[0], quat[1], quat[2], quat[3]);
  return pose;
}

core::Pose SitePose(const mjModel* m, const mjData* d, const std::string& site) {
  return SitePose(d, ObjectId(m, mjOBJ_SITE, site));
}

core::Pose BodyPose(const mjData* d, int body_id) {
  core::Pose pose;
  pose.p = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body_id);
  pose.q = Eigen::Map<const Eigen::Vector4d>(d->xquat + 4 * body_id);
  return pose;
}

core::Pose BodyPose(const mjModel* m, const mjData* d, const std::string& body) {
  return BodyPose(d, ObjectId(m, mjOBJ_BODY, body));
}

void SetMocapPose(const mjModel* m, mjData* d, const std::string& body, const core::Pose& X_WB) {
  const int id = ObjectId(m, mjOBJ_BODY, body);
  const int mocap = m->body_mocapid[id];
  if (mocap < 0) {
    throw core::FileFormatError(ModelLabel(m), "", "body '" + body + "' is not a mocap body");
  }
  Eigen::Map<Eigen::Vector3d>(d->mocap_pos + 3 * mocap) = X_WB.p;
  Eigen::Map<Eigen::Vector4d>(d->mocap_quat + 4 * mocap) = core::QuatNormalized(X_WB.q);
}

}  // namespace teleassist::sim
