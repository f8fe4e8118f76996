#pragma once
// A test-only assistance policy, registered at run time (assist::AddPolicy) by every test
// executable that includes this header, and nowhere else: it shows that a mode added by
// registration alone is covered by the policy contract suite (policy_contract_test.cpp) and by
// the engine's per-tick checks (no_alloc_test.cpp), with no list to edit. It is written as a user
// would write one with the helper layer (policy_support.hpp): a per-task workspace, the no-model
// error, the model site ↔ tracked site mapping and a state's output pose.
//
// Mode `test_probe`: the reference is the operator's pose moved `weight` of the way toward the
// output pose of the filter's most likely state (positions linearly, orientations by normalised
// lerp in one hemisphere), with direct control's covariance and (1 − weight) of the command's
// twist.
#include <string>

#include "teleassist/assist/policy_support.hpp"
#include "teleassist/assist/registry.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/yaml_writer.hpp"

namespace teleassist::assist::test {

class ProbePolicy : public Policy {
 public:
  struct Options : PolicyOptions {
    double weight = 0.5;  ///< of the state's pose against the operator's, in [0, 1]
    static Options Parse(const core::ConfigNode* section) {
      Options o;
      if (section == nullptr) return o;
      section->ExpectKeys({"weight"});
      o.weight = section->GetDouble("weight", o.weight);
      if (!(o.weight >= 0.0 && o.weight <= 1.0)) section->Child("weight").Fail("must be in [0, 1]");
      return o;
    }
    void Emit(core::YamlWriter& w) const override {
      w.Number("weight", weight, "of the most likely state's pose against the operator's");
    }
  };

  ProbePolicy(const PolicyContext& context, const Options& options)
      : options_(options),
        covariance_(context.direct_covariance),
        tasks_(PerTaskWorkspaces<Workspace>(context, ModelNeed::kPose, "the probe needs",
                                            [](const TaskModel&) { return Workspace{true}; })) {}

  core::Status Step(const PolicyInput& in, PolicyOutput* out) override {
    if (!tasks_[static_cast<std::size_t>(in.task_index)].serves) return core::Status::kNoSupport;
    if (!CommandFinite(in.command)) return core::Status::kNotFinite;
    const core::Pose& X = in.command.X;
    const int state = in.task->filter_started ? in.task->belief.state : 0;
    Vector7d s = StateOutputPose(*in.task->adapted, state);
    ToTrackedSite(in.task->site_offset, &s);
    const double w = options_.weight;
    core::Quat4 q = s.tail<4>();
    if (q.dot(X.q) < 0.0) q = -q;
    out->kind = ReferenceKind::kPose;
    out->mu.head<3>() = (1.0 - w) * X.p + w * s.head<3>();
    out->mu.tail<4>() = ((1.0 - w) * X.q + w * q).normalized();
    out->Sigma = covariance_;
    out->V_ff = (1.0 - w) * in.command.V;
    out->gripper = -1;
    out->alpha = w;
    return core::Status::kOk;
  }

 private:
  struct Workspace {
    bool serves = false;  // the task has a pose model
  };
  Options options_;
  Matrix7d covariance_;
  std::vector<Workspace> tasks_;
};

/// Its registry index (registered once per executable, before main, by this initialiser).
inline const int kProbePolicy = AddPolicy(RegisterPolicy<ProbePolicy>(
    "test_probe", "test only: the operator's pose moved toward the most likely state's"));

}  // namespace teleassist::assist::test
