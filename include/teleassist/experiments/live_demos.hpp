#pragma once
/// @file
/// `teleassist demos --from <live-run>...`: live runs (teleassist live) as training
/// demonstrations in the format `teleassist learn` reads (docs/FORMATS.md). The demonstration of
/// a run is the person's command, operator.csv (what they did: the skill, free of the delay and
/// the assistance the remote side added), sampled every `sample_period_s` like `teleassist
/// demos`: the first control tick at or after each grid point t₀ + k·period, times from
/// `period` on (as demonstration.csv), quaternions each in the hemisphere of the previous, the
/// gripper and mode columns kept as annotations. The task frames come from the run's own scene
/// (scene.xml) and resolved config (config.yaml): the handle at the initial and the open angle,
/// or the target (the true scene, not the operator's perception of it).
#include <filesystem>
#include <vector>

#include "teleassist/experiments/trial.hpp"

namespace teleassist::experiments {

/// Writes out_dir/demo_<i>.csv (run i of `runs`, 1-based) and out_dir/frames.csv. Every run must
/// be of the same task kind (one model learns one task).
/// @throws core::MissingInputError (66) for a folder that does not exist or is not a live run
///         (no operator.csv, config.yaml or scene.xml; the message says which);
///         core::FileFormatError (65) naming file:line for a bad operator.csv, a config that does
///         not parse, runs of different tasks, or a recording shorter than two samples;
///         core::UsageError (64) for no runs or a non-positive period; core::IoError (74).
DemosResult ConvertLiveRuns(const std::vector<std::filesystem::path>& runs,
                            const std::filesystem::path& source_dir,
                            const std::filesystem::path& out_dir, double sample_period_s);

}  // namespace teleassist::experiments
