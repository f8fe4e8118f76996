#pragma once
/// @file
/// Building a registered policy in a test: from its name, a task model and the text of its
/// `assistance.<name>:` section.
#include <memory>
#include <string>

#include "teleassist/assist/registry.hpp"
#include "teleassist/core/config.hpp"

namespace teleassist::assist::test {

/// The policy `name` built through the registry (its Parse and its factory), over `tasks`.
/// `options_yaml` is the section's text, e.g. "{K_sigma: 5}"; empty: the defaults.
inline std::unique_ptr<Policy> MakePolicy(const std::string& name, const PolicyContext& context,
                                          const std::string& options_yaml = "") {
  const int index = FindPolicy(name);
  if (index < 0) return nullptr;
  const PolicyRegistration& r = Policies()[static_cast<std::size_t>(index)];
  std::shared_ptr<const PolicyOptions> options;
  if (options_yaml.empty()) {
    options = r.parse(nullptr);
  } else {
    const core::ConfigNode section = core::ConfigNode::Parse(options_yaml, "test.yaml");
    options = r.parse(&section);
  }
  return r.make(context, *options);
}

}  // namespace teleassist::assist::test
