#pragma once
/// @file
/// What a sweep worker keeps between the trials it runs (docs/ARCHITECTURE.md, section Sweeps): the
/// composed and compiled scenes, the TP-HSMM model files and the recordings, each read once and
/// then shared read-only. A trial run with a cache gives byte-identical outputs to one run without
/// (tests/sweep checks it for every assistance mode): the cache only skips work whose result
/// depends on nothing but its inputs' content.
///
/// - Scenes are keyed by SceneKey(): the FNV-1a 64 hash of the composer's input files' content
///   (stage, arm and torso URDFs, tool fragment) and of every robot::ComposeOptions field. A hit
///   skips composition and mj_loadXML; each trial still runs on its own copy of the compiled model
///   (the grasp toggles `eq_active` and writes `eq_data`, which live in mjModel in MuJoCo 2.2.2)
///   and its own fresh mjData.
/// - Model files and recordings are keyed by path and revalidated by their content's hash on every
///   request, so a file rewritten between two trials is read again.
/// - Each kind holds a bounded number of entries, the least recently used leaving first, so a sweep
/// over a
///   scene key (e.g. the valve's initial angle, which is composed into the scene) keeps a worker's
///   memory bounded.
///
/// Not thread-safe: one cache per worker process.

#include <cstddef>
#include <filesystem>
#include <list>
#include <memory>
#include <optional>
#include <string>

#include "teleassist/hsmm/tp_hsmm.hpp"
#include "teleassist/operators/recorded_operator.hpp"
#include "teleassist/robot/workcell.hpp"
#include "teleassist/sim/model.hpp"

namespace teleassist::experiments {

/// One composed scene: its MJCF text and, once a trial compiled it, the const model.
struct CachedScene {
  std::string key;                  ///< SceneKey() of the composition inputs
  std::string mjcf;                 ///< robot::ComposeWorkcell's text (every trial's scene.xml)
  std::optional<sim::Model> model;  ///< compiled on first use; trials run on a copy
};

/// The hash a scene is cached by: 16 hex digits of FNV-1a 64 over a canonical text of every
/// ComposeOptions field and the content of the files it names.
/// @throws core::MissingInputError when a named file cannot be read (as the composer would).
std::string SceneKey(const robot::ComposeOptions& compose);

class TrialCache {
 public:
  /// At most `scene_capacity` scenes and `file_capacity` model files and recordings each.
  explicit TrialCache(std::size_t scene_capacity = 4, std::size_t file_capacity = 16);

  /// The composed scene of `compose` (composition on a miss). @throws as robot::ComposeWorkcell.
  std::shared_ptr<CachedScene> Compose(const robot::ComposeOptions& compose);
  /// The compiled model of `scene` (mj_loadXML on first use, errors naming `scene_file`).
  /// @throws as sim::Model::FromString.
  const sim::Model& Compile(CachedScene* scene, const std::string& scene_file);
  /// hsmm::LoadModel(file), once per content. @throws as hsmm::LoadModel.
  std::shared_ptr<const hsmm::TpHsmm> Model(const std::filesystem::path& file);
  /// operators::ReadRecording(file), once per content. @throws as operators::ReadRecording.
  std::shared_ptr<const operators::Recording> Recording(const std::filesystem::path& file);

  /// What was served from the cache (hits) and what had to be done (misses), per kind.
  struct Counts {
    long scene_hits = 0, scene_misses = 0, compilations = 0;
    long model_hits = 0, model_misses = 0, recording_hits = 0, recording_misses = 0;
  };
  const Counts& counts() const { return counts_; }

 private:
  template <class T>
  struct File {
    std::filesystem::path path;
    std::string content_hash;
    std::shared_ptr<const T> value;
  };
  template <class T, class Read>
  std::shared_ptr<const T> Lookup(std::list<File<T>>* files, const std::filesystem::path& path,
                                  Read read, long* hits, long* misses);

  std::size_t scene_capacity_, file_capacity_;
  std::list<std::shared_ptr<CachedScene>> scenes_;  // most recently used first
  std::list<File<hsmm::TpHsmm>> models_;
  std::list<File<operators::Recording>> recordings_;
  Counts counts_;
};

}  // namespace teleassist::experiments
