// The policy registry: the list in policies/policies.def (registry.hpp).
#include "teleassist/assist/registry.hpp"

#include <stdexcept>
#include <vector>

namespace teleassist::assist {

#define TELEASSIST_POLICY(name) PolicyRegistration name##Registration();
#include "policies/policies.def"
#undef TELEASSIST_POLICY

namespace {

std::vector<PolicyRegistration>& Registry() {
  static std::vector<PolicyRegistration> policies = {
#define TELEASSIST_POLICY(name) name##Registration(),
#include "policies/policies.def"
#undef TELEASSIST_POLICY
  };
  return policies;
}

}  // namespace

std::span<const PolicyRegistration> Policies() { return Registry(); }

int AddPolicy(const PolicyRegistration& registration) {
  if (registration.name.empty() || registration.parse == nullptr || registration.make == nullptr) {
    throw std::invalid_argument("AddPolicy: a registration needs a name, parse and make");
  }
  if (FindPolicy(registration.name) >= 0) {
    throw std::invalid_argument("AddPolicy: a policy named '" + std::string(registration.name) +
                                "' is already registered");
  }
  Registry().push_back(registration);
  return static_cast<int>(Registry().size()) - 1;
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

namespace teleassist::assist {

teleop::ModeNames PolicyModeNames() {
  teleop::ModeNames names;
  for (const PolicyRegistration& r : Policies()) names.emplace_back(r.name);
  return names;
}

}  // namespace teleassist::assist
