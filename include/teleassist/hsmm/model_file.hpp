#pragma once
/// @file
/// The model file: a learned TpHsmm as JSON (`"format": "teleassist-tphsmm"`, docs/FORMATS.md).
///
/// Numbers are written in their shortest round-trip form, so LoadModel(SaveModel(m)) gives every
/// parameter bit for bit and saving the loaded model again gives the same text. Loading validates
/// every key and names the place as a JSON pointer (0-based indices):
///
///   model.json:/states/3/frames/1/covariance: not symmetric (max |Σ − Σᵀ| = 0.02, ...)
///   model.json:4:17: malformed JSON: syntax error while parsing object key - ...
///   model.json: format_version 2 is newer than this teleassist reads (1); upgrade teleassist

#include <filesystem>
#include <optional>
#include <string>

#include "teleassist/hsmm/tp_hsmm.hpp"

namespace teleassist::hsmm {

/// Value of the "format" key.
inline constexpr const char* kModelFormatName = "teleassist-tphsmm";
/// The newest "format_version" this build reads and the one it writes.
inline constexpr int kModelFormatVersion = 2;

/// Largest accepted |Σ_k p_k − 1| of the initial, mixing and transition-row probabilities: files
/// written by other tools with ~7 significant digits must load, a mistyped value must not.
inline constexpr double kModelProbabilitySumTolerance = 1e-6;
/// Largest accepted max|Σ − Σᵀ| relative to max|Σ|: the learner re-symmetrises exactly, other
/// writers with full precision stay within a few ulps of rounding.
inline constexpr double kModelSymmetryTolerance = 1e-9;

/// The first violated invariant of a model: where (a JSON pointer into the model file layout, e.g.
/// `/states/3/frames/1/covariance`) and what.
struct ModelProblem {
  std::string place;
  std::string problem;
};

/// Checks every invariant of the parameters: sizes (K, P, D, D_in and the D variable names), finite
/// numbers, initial and mixing non-negative and summing to 1, transition non-negative with a zero
/// diagonal and rows summing to 1 (or all zero for a final state), durations positive, covariances
/// symmetric (kModelSymmetryTolerance) and positive definite (Cholesky), s_max >= 1, dt > 0,
/// non-negative regularisation, a known init method.
/// @return nothing when the model is valid, otherwise the first problem found.
std::optional<ModelProblem> FindModelProblem(const TpHsmm& model);

/// The model file text (JSON, 2-space indent, one line per vector and per matrix row).
/// @throws std::invalid_argument naming the place when FindModelProblem() finds a problem: a
///         model that cannot be read back is never written.
std::string SerializeModel(const TpHsmm& model);

/// Writes SerializeModel(model) to `path` through core::AtomicFile.
/// @throws std::invalid_argument (invalid model), IoError (cannot write).
void SaveModel(const std::filesystem::path& path, const TpHsmm& model);

/// Parses and validates a model file's text; `name` is used in messages.
/// @throws FileFormatError naming name:place: malformed JSON (line:column), a wrong "format", a
///         newer "format_version", a missing or unknown key, a duplicate key, a wrong type, a size
///         (expected vs got), or any invariant of FindModelProblem().
TpHsmm ParseModel(const std::string& text, const std::string& name);

/// Reads and parses a model file. @throws MissingInputError when it cannot be read,
/// FileFormatError.
TpHsmm LoadModel(const std::filesystem::path& path);

}  // namespace teleassist::hsmm
