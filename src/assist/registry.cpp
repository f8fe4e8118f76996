// The policy registry: the list in policies/policies.def (registry.hpp).
#include "teleassist/assist/registry.hpp"

#include <vector>

namespace teleassist::assist {

#define TELEASSIST_POLICY(name) PolicyRegistration name##Registration();
#include "policies/policies.def"
#undef TELEASSIST_POLICY

std::span<const PolicyRegistration> Policies() {
  static const std::vector<PolicyRegistration> policies = {
#define TELEASSIST_POLICY(name) name##Registration(),
#include "policies/policies.def"
#undef TELEASSIST_POLICY
  };
  return policies;
}

int FindPolicy(std::string_view name) {
  const auto policies = Policies();
  for (std::size_t i = 0; i < policies.size(); ++i) {
    if (policies[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string PolicyNames() {
  std::string names;
  for (const PolicyRegistration& r : Policies()) {
    if (!names.empty()) names += ", ";
    names += r.name;
  }
  return names;
}

}  // namespace teleassist::assist
