#pragma once
/// @file
/// The policies this build knows, by name. The list is src/assist/policies/policies.def, one
/// TELEASSIST_POLICY(Name) line per policy; the policy's own file defines
/// `PolicyRegistration Name##Registration()`, usually as `return RegisterPolicy<Name>("name",
/// "summary");` (docs/EXTENDING.md). The first four are the paper's modes in teleop::Mode order, so
/// that an uplink mode request int(Mode) and a registry index agree.
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "teleassist/assist/policy.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/teleop/packets.hpp"

namespace teleassist::assist {

/// How to read a policy's options and build it.
struct PolicyRegistration {
  std::string_view name;     ///< mode name in configs and logs, e.g. "sc"
  std::string_view summary;  ///< one line for --print-defaults and docs
  /// Reads the `assistance.<name>:` section; nullptr: the defaults.
  /// @throws core::ConfigError naming the key on an unknown key or a bad value.
  std::shared_ptr<const PolicyOptions> (*parse)(const core::ConfigNode* section) = nullptr;
  /// Builds the policy for a trial. @throws core::ConfigError (through the context's messages)
  /// or std::invalid_argument when the task models cannot serve it (e.g. no phase model).
  std::unique_ptr<Policy> (*make)(const PolicyContext& context,
                                  const PolicyOptions& options) = nullptr;
};

/// A registration for policy class P, whose nested P::Options derives from PolicyOptions and has
/// `static P::Options Parse(const core::ConfigNode* section)`, and whose constructor is
/// P(const PolicyContext&, const P::Options&).
template <class P>
PolicyRegistration RegisterPolicy(std::string_view name, std::string_view summary) {
  PolicyRegistration r;
  r.name = name;
  r.summary = summary;
  r.parse = [](const core::ConfigNode* section) -> std::shared_ptr<const PolicyOptions> {
    return std::make_shared<typename P::Options>(P::Options::Parse(section));
  };
  r.make = [](const PolicyContext& context,
              const PolicyOptions& options) -> std::unique_ptr<Policy> {
    return std::make_unique<P>(context, static_cast<const typename P::Options&>(options));
  };
  return r;
}

/// Every registered policy: those of policies.def in its order, then those added with AddPolicy
/// (the index is the mode number in logs and in an uplink mode request).
std::span<const PolicyRegistration> Policies();
/// Registers a policy at run time, after policies.def's, and returns its index: for a program or a
/// test that brings its own mode without editing policies.def (the contract suite,
/// tests/assist/policy_contract_test.cpp, covers it as it does the built-in ones). Call it before
/// any engine is built and before Policies() is iterated, from one thread (e.g. at static
/// initialisation); the name must be new, and name and summary must live as long as the program
/// (string literals). @throws std::invalid_argument on a duplicate or empty
/// name or a registration without parse or make.
int AddPolicy(const PolicyRegistration& registration);
/// Index of the policy named `name`, −1 when there is none.
int FindPolicy(std::string_view name);
/// "dc, sc, ac, vfc, ..." for messages.
std::string PolicyNames();
/// Every registered policy's name in registry order: the modes an operator may request by name
/// (teleop::ModeNames, which the operators' schedules and the uplink's index use).
teleop::ModeNames PolicyModeNames();

}  // namespace teleassist::assist
