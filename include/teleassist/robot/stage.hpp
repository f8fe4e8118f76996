#pragma once
/// @file
/// What a trial config needs to know of a stage MJCF before anything is composed: its physics
/// timestep, which bounds every rate and period of the trial loop (control, streams, log, video).

#include <filesystem>

namespace teleassist::robot {

/// MuJoCo's timestep when `<option timestep>` is absent (mjModel default).
constexpr double kMujocoDefaultTimestep = 0.002;

/// The physics timestep of a stage (`<mujoco><option timestep="...">`, else MuJoCo's default).
/// Remembered per file while its size and modification time stay (a sweep asks once per trial).
/// @throws core::MissingInputError when the stage cannot be read; core::FileFormatError
///         (`stage.xml:34: <option timestep> ...`) for malformed XML or a timestep that is not a
///         finite number > 0.
double StageTimestep(const std::filesystem::path& stage);

}  // namespace teleassist::robot
