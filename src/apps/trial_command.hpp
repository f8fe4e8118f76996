#pragma once
// What `teleassist trial` and a sweep worker (`teleassist sweep-worker`) share: how a trial's
// options come from its config and flags, and the summary printed after it.
#include <string>
#include <vector>

#include "teleassist/experiments/trial.hpp"

namespace teleassist::apps {

/// The options `teleassist trial <config> [--set ...] [--seed S] [--video] [--quiet]` runs.
/// @throws as experiments::LoadTrialConfig; core::UsageError for a malformed --set or --seed.
experiments::TrialOptions TrialOptionsFor(const std::string& config,
                                          const std::vector<std::string>& set,
                                          const std::string& seed, bool video, bool quiet);

/// The summary `teleassist trial` prints on stdout after a trial (outputs in `out`).
void PrintTrialSummary(const experiments::TrialOptions& options, const experiments::TrialResult& r,
                       const std::string& out);

}  // namespace teleassist::apps
