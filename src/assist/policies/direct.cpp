// Direct control (DC): the operator's pose passes through, tracked with the trial's tracking σ.
#include "teleassist/assist/policy_support.hpp"
#include "teleassist/assist/registry.hpp"
#include "teleassist/core/yaml_writer.hpp"

namespace teleassist::assist {
namespace {

class DirectPolicy : public Policy {
 public:
  struct Options : PolicyOptions {
    static Options Parse(const core::ConfigNode* section) {
      if (section != nullptr) section->ExpectKeys(std::vector<std::string>{});
      return {};
    }
    void Emit(core::YamlWriter&) const override {}
  };

  DirectPolicy(const PolicyContext& context, const Options&)
      : covariance_(context.direct_covariance) {}

  core::Status Step(const PolicyInput& in, PolicyOutput* out) override {
    // a command that is not finite is no reference (the engine falls back, holding the arm)
    if (!CommandFinite(in.command)) return core::Status::kNotFinite;
    out->kind = ReferenceKind::kPose;
    out->mu << in.command.X.p, in.command.X.q;
    out->Sigma = covariance_;
    out->V_ff = in.command.V;
    out->gripper = -1;
    out->bounded = false;
    return core::Status::kOk;
  }

 private:
  Matrix7d covariance_;
};

}  // namespace

PolicyRegistration DirectPolicyRegistration() {
  return RegisterPolicy<DirectPolicy>("dc", "direct control: the operator's pose passes through");
}

}  // namespace teleassist::assist
