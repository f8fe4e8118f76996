#pragma once
/// @file
/// RAII owners of MuJoCo's model and data, with loading errors turned into teleassist errors.

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <string>

#include "teleassist/sim/handlers.hpp"

namespace teleassist::sim {

/// Owns an mjModel (movable, not copyable). Loading installs the MuJoCo handlers (handlers.hpp).
class Model {
 public:
  /// Loads an MJCF (or URDF) file.
  /// @throws core::MissingInputError when the file does not exist or is a folder;
  ///         core::FileFormatError(file, line, MuJoCo's message) when MuJoCo rejects it.
  static Model FromFile(const std::filesystem::path& xml);
  /// Loads MJCF text held in memory (through a one-file MuJoCo VFS); `name_for_errors` is the
  /// file name used in messages. Relative include/mesh paths resolve against the working folder.
  /// @throws core::FileFormatError(name_for_errors, line, MuJoCo's message).
  static Model FromString(const std::string& xml, const std::string& name_for_errors);

  Model(Model&&) noexcept = default;
  Model& operator=(Model&&) noexcept = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  ~Model() = default;

  const mjModel* get() const { return model_.get(); }
  mjModel* get_mutable() { return model_.get(); }
  /// The file name given at loading, for messages.
  const std::string& name() const { return name_; }
  /// A deep copy (mj_copyModel), e.g. for a trial that toggles eq_active.
  Model Copy() const;

 private:
  struct Deleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  Model(mjModel* model, std::string name) : model_(model), name_(std::move(name)) {}

  std::unique_ptr<mjModel, Deleter> model_;
  std::string name_;
};

/// Owns an mjData for one Model (movable, not copyable: use CopyFrom for an exact restart).
class Data {
 public:
  /// @throws MujocoError when MuJoCo cannot allocate the data.
  explicit Data(const Model& model);

  Data(Data&&) noexcept = default;
  Data& operator=(Data&&) noexcept = default;
  Data(const Data&) = delete;
  Data& operator=(const Data&) = delete;
  ~Data() = default;

  mjData* get() { return data_.get(); }
  const mjData* get() const { return data_.get(); }

  /// Copies every field of `other` (mj_copyData, including qacc_warmstart and the warning
  /// counters), so that stepping both gives bit-identical trajectories. Copying qpos/qvel/time
  /// alone is not an exact restart (the solver warm start differs).
  /// @pre both were made for `model` (or a model of identical sizes).
  void CopyFrom(const Model& model, const Data& other);
  /// mj_resetData: qpos0, zero velocity and controls, time 0, warnings cleared.
  void Reset(const Model& model);

 private:
  struct Deleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::unique_ptr<mjData, Deleter> data_;
};

}  // namespace teleassist::sim
