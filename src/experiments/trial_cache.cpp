// A sweep worker's cache of composed and compiled scenes, model files and recordings
// (trial_cache.hpp).
#include "teleassist/experiments/trial_cache.hpp"

#include <algorithm>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/csv.hpp"
#include "teleassist/core/hash.hpp"
#include "teleassist/hsmm/model_file.hpp"

namespace teleassist::experiments {
namespace {

// A new ComposeOptions (or WorkcellOptions, ArmPlacement) field must be added to SceneKey, or
// two trials that differ in it would share a scene: these sizes stop the build until it is.
static_assert(sizeof(robot::ComposeOptions) == 576 && sizeof(robot::WorkcellOptions) == 176 &&
                  sizeof(robot::ArmPlacement) == 72,
              "robot::ComposeOptions changed: add the new field to SceneKey(), then update the "
              "sizes here");

void AddText(std::string* key, const char* name, const std::string& value) {
  key->append(name).append("=").append(std::to_string(value.size())).append(":");
  key->append(value).append("\n");
}

void AddNumbers(std::string* key, const char* name, const double* values, int n) {
  key->append(name).append("=");
  for (int i = 0; i < n; ++i) key->append(i ? " " : "").append(core::FormatNumber(values[i]));
  key->append("\n");
}

template <int N>
void AddOptional(std::string* key, const char* name,
                 const std::optional<Eigen::Matrix<double, N, 1>>& v) {
  if (v) {
    AddNumbers(key, name, v->data(), N);
  } else {
    key->append(name).append("=none\n");
  }
}

// a named input file: its path (the composer writes absolute asset paths) and its content
void AddFile(std::string* key, const char* name, const std::filesystem::path& file) {
  AddText(key, name, file.string());
  if (!file.empty()) AddText(key, "content", core::ReadFile(file));
}

}  // namespace

std::string SceneKey(const robot::ComposeOptions& c) {
  std::string key = "teleassist-scene/1\n";
  AddFile(&key, "stage", c.stage);
  AddFile(&key, "arm_urdf", c.arm_urdf);
  AddFile(&key, "torso_urdf", c.torso_urdf);
  AddFile(&key, "tool_mjcf", c.tool_mjcf);
  const robot::WorkcellOptions& w = c.workcell;
  AddOptional<3>(&key, "valve_position", w.valve_position);
  AddOptional<4>(&key, "valve_orientation", w.valve_orientation);
  if (w.valve_angle) {
    AddNumbers(&key, "valve_angle", &*w.valve_angle, 1);
  } else {
    key.append("valve_angle=none\n");
  }
  AddOptional<3>(&key, "target_position", w.target_position);
  AddOptional<4>(&key, "target_orientation", w.target_orientation);
  for (const robot::ArmPlacement& arm : c.arms) {
    AddText(&key, "arm.prefix", arm.prefix);
    AddText(&key, "arm.mount_frame", arm.mount_frame);
    AddText(&key, "arm.carries_tool", arm.carries_tool ? "1" : "0");
  }
  AddNumbers(&key, "armature", &c.armature, 1);
  AddText(&key, "exclude_joint_distance", std::to_string(c.exclude_joint_distance));
  AddText(&key, "collide_from_joint", std::to_string(c.collide_from_joint));
  for (const std::string& g : c.obstacle_geoms) AddText(&key, "obstacle_geom", g);
  AddText(&key, "arm_contacts", c.arm_contacts ? "1" : "0");
  AddText(&key, "all_contacts", c.all_contacts ? "1" : "0");
  AddNumbers(&key, "grasp_offset", &c.grasp_offset, 1);
  AddText(&key, "torso_body", c.torso_body);
  AddText(&key, "grasp_prefix", c.grasp_prefix);
  AddText(&key, "grasp_body", c.grasp_body);
  AddText(&key, "grasp_weld", c.grasp_weld);
  AddText(&key, "tool_tip_site", c.tool_tip_site);
  return core::Fnv1a64(key);
}

TrialCache::TrialCache(std::size_t scene_capacity, std::size_t file_capacity)
    : scene_capacity_(std::max<std::size_t>(scene_capacity, 1)),
      file_capacity_(std::max<std::size_t>(file_capacity, 1)) {}

std::shared_ptr<CachedScene> TrialCache::Compose(const robot::ComposeOptions& compose) {
  const std::string key = SceneKey(compose);
  const auto hit =
      std::find_if(scenes_.begin(), scenes_.end(),
                   [&key](const std::shared_ptr<CachedScene>& s) { return s->key == key; });
  if (hit != scenes_.end()) {
    ++counts_.scene_hits;
    scenes_.splice(scenes_.begin(), scenes_, hit);
    return scenes_.front();
  }
  ++counts_.scene_misses;
  auto scene = std::make_shared<CachedScene>();
  scene->key = key;
  scene->mjcf = robot::ComposeWorkcell(compose);
  scenes_.push_front(scene);
  if (scenes_.size() > scene_capacity_)
    scenes_.pop_back();  // a running trial keeps its own reference
  return scene;
}

const sim::Model& TrialCache::Compile(CachedScene* scene, const std::string& scene_file) {
  if (!scene->model) {
    ++counts_.compilations;
    scene->model.emplace(sim::Model::FromString(scene->mjcf, scene_file));
  }
  return *scene->model;
}

template <class T, class Read>
std::shared_ptr<const T> TrialCache::Lookup(std::list<File<T>>* files,
                                            const std::filesystem::path& path, Read read,
                                            long* hits, long* misses) {
  const std::string text = core::ReadFile(path);  // MissingInputError as the readers give
  const std::string hash = core::Fnv1a64(text);
  const auto hit = std::find_if(files->begin(), files->end(), [&](const File<T>& f) {
    return f.path == path && f.content_hash == hash;
  });
  if (hit != files->end()) {
    ++*hits;
    files->splice(files->begin(), *files, hit);
    return files->front().value;
  }
  ++*misses;
  files->remove_if([&path](const File<T>& f) { return f.path == path; });  // an older content
  files->push_front({path, hash, std::make_shared<const T>(read(text, path.string()))});
  if (files->size() > file_capacity_) files->pop_back();
  return files->front().value;
}

std::shared_ptr<const hsmm::TpHsmm> TrialCache::Model(const std::filesystem::path& file) {
  return Lookup(&models_, file, hsmm::ParseModel, &counts_.model_hits, &counts_.model_misses);
}

std::shared_ptr<const operators::Recording> TrialCache::Recording(
    const std::filesystem::path& file) {
  return Lookup(&recordings_, file, operators::ParseRecording, &counts_.recording_hits,
                &counts_.recording_misses);
}

}  // namespace teleassist::experiments
