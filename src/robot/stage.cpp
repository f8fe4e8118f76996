#include "teleassist/robot/stage.hpp"

#include <tinyxml2.h>

#include <charconv>
#include <cmath>
#include <map>
#include <mutex>
#include <string>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/config.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::robot {

namespace {

double ReadStageTimestep(const std::filesystem::path& stage) {
  const std::string file = stage.string();
  const std::string text = core::ReadFile(stage);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw core::FileFormatError(file, std::to_string(doc.ErrorLineNum()),
                                std::string("malformed XML: ") + doc.ErrorName());
  }
  const tinyxml2::XMLElement* mujoco = doc.FirstChildElement("mujoco");
  if (mujoco == nullptr) throw core::FileFormatError(file, "", "no <mujoco> element");
  double timestep = kMujocoDefaultTimestep;
  for (const tinyxml2::XMLElement* option = mujoco->FirstChildElement("option"); option != nullptr;
       option = option->NextSiblingElement("option")) {
    const char* attribute = option->Attribute("timestep");
    if (attribute == nullptr) continue;
    const std::string value = attribute;
    const char* end = value.data() + value.size();
    const std::from_chars_result r = std::from_chars(value.data(), end, timestep);
    if (value.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(timestep) ||
        !(timestep > 0.0)) {
      throw core::FileFormatError(file, std::to_string(option->GetLineNum()),
                                  "<option timestep=\"" + core::EchoValue(value) +
                                      "\">: expected a finite number of seconds > 0");
    }
  }
  return timestep;
}

/// A stage file as last read: its timestep is known while size and modification time stay.
struct Seen {
  std::filesystem::file_time_type time;
  std::uintmax_t size = 0;
  double timestep = 0.0;
};

}  // namespace

double StageTimestep(const std::filesystem::path& stage) {
  // remembered per file: a sweep parses one trial config per trial, all on the same stage
  static std::mutex mutex;
  static std::map<std::filesystem::path, Seen> seen;
  std::error_code ec_time, ec_size;
  const std::filesystem::file_time_type time = std::filesystem::last_write_time(stage, ec_time);
  const std::uintmax_t size = std::filesystem::file_size(stage, ec_size);
  if (ec_time || ec_size) return ReadStageTimestep(stage);  // reports the missing file
  const std::lock_guard<std::mutex> lock(mutex);
  const auto it = seen.find(stage);
  if (it != seen.end() && it->second.time == time && it->second.size == size) {
    return it->second.timestep;
  }
  const double timestep = ReadStageTimestep(stage);
  seen[stage] = Seen{time, size, timestep};
  return timestep;
}

}  // namespace teleassist::robot
