#include "teleassist/sim/model.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <regex>
#include <system_error>

#include "teleassist/core/error.hpp"

namespace teleassist::sim {
namespace {

constexpr int kErrorBufferSize = 2048;

// MuJoCo's text on one line: trailing whitespace removed, line breaks joined with "; "
std::string OneLine(const char* text) {
  std::string out(text);
  while (!out.empty() && std::isspace(static_cast<unsigned char>(out.back()))) out.pop_back();
  std::string joined;
  for (char c : out) {
    if (c == '\n') {
      joined += "; ";
    } else {
      joined += c;
    }
  }
  return joined;
}

// the line number MuJoCo names in its text ("Line number=12" from the XML parser,
// "line = 12" from the compiler), or "" when it names none
std::string LineOf(const std::string& text) {
  static const std::regex kLine(R"((?:Line number=|line = )(\d+))");
  std::smatch match;
  if (std::regex_search(text, match, kLine) && match[1].str() != "0") return match[1].str();
  return "";
}

mjModel* LoadXml(const char* filename, const mjVFS* vfs, const std::string& name_for_errors) {
  InstallHandlers();
  char error[kErrorBufferSize] = "";
  // the XML compiler reports through `error` (it catches its own errors while compiling)
  mjModel* model = mj_loadXML(filename, vfs, error, kErrorBufferSize);
  if (model == nullptr) {
    const std::string text = error[0] != '\0' ? OneLine(error) : "MuJoCo could not load the model";
    throw core::FileFormatError(name_for_errors, LineOf(text), text);
  }
  if (error[0] != '\0') internal::RecordWarning(name_for_errors + ": " + OneLine(error));
  return model;
}

}  // namespace

Model Model::FromFile(const std::filesystem::path& xml) {
  std::error_code ec;
  if (!std::filesystem::exists(xml, ec))
    throw core::MissingInputError(xml.string(), "no such file");
  if (std::filesystem::is_directory(xml, ec)) {
    throw core::MissingInputError(xml.string(), "is a folder, expected an MJCF file");
  }
  return Model(LoadXml(xml.c_str(), nullptr, xml.string()), xml.string());
}

Model Model::FromString(const std::string& xml, const std::string& name_for_errors) {
  // a one-file VFS; mjVFS holds 2000 fixed-size names (about 2 MB), so it lives on the heap
  std::unique_ptr<mjVFS> vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  std::string vfs_name = std::filesystem::path(name_for_errors).filename().string();
  if (vfs_name.empty() || vfs_name.size() >= mjMAXVFSNAME) vfs_name = "inline.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), vfs_name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw core::InternalError("Model::FromString(" + name_for_errors +
                              "): cannot create MuJoCo's virtual file");
  }
  std::memcpy(vfs->filedata[vfs->nfile - 1], xml.data(), xml.size());
  mjModel* model = nullptr;
  try {
    model = LoadXml(vfs_name.c_str(), vfs.get(), name_for_errors);
  } catch (...) {
    mj_deleteVFS(vfs.get());
    throw;
  }
  mj_deleteVFS(vfs.get());
  return Model(model, name_for_errors);
}

Model Model::Copy() const {
  mjModel* copy = nullptr;
  const mjModel* source = model_.get();
  CallMujoco("mj_copyModel", [&copy, source] { copy = mj_copyModel(nullptr, source); });
  return Model(copy, name_);
}

Data::Data(const Model& model) {
  InstallHandlers();
  mjData* data = nullptr;
  const mjModel* m = model.get();
  CallMujoco("mj_makeData", [&data, m] { data = mj_makeData(m); });
  data_.reset(data);
}

void Data::CopyFrom(const Model& model, const Data& other) {
  mjData* dest = data_.get();
  const mjData* src = other.data_.get();
  const mjModel* m = model.get();
  CallMujoco("mj_copyData", [dest, m, src] { mj_copyData(dest, m, src); });
}

void Data::Reset(const Model& model) { mj_resetData(model.get(), data_.get()); }

}  // namespace teleassist::sim
