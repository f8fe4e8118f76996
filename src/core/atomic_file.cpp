#include "teleassist/core/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <system_error>

#include "teleassist/core/error.hpp"

namespace teleassist::core {

std::filesystem::path TemporaryNameFor(const std::filesystem::path& target) {
  std::filesystem::path folder = target.parent_path();
  std::string name = ".";  // built stepwise: gcc 12 warns falsely (-Wrestrict) on "." + string
  name += target.filename().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  return folder.empty() ? std::filesystem::path(name) : folder / name;
}

AtomicFile::AtomicFile(std::filesystem::path target, bool binary)
    : target_(std::move(target)), temporary_(TemporaryNameFor(target_)) {
  std::ios::openmode mode = std::ios::out | std::ios::trunc;
  if (binary) mode |= std::ios::binary;
  out_.open(temporary_, mode);
  if (!out_) {
    throw IoError(target_.string(),
                  std::string("cannot create output file (") + std::strerror(errno) + ")");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void AtomicFile::Commit() {
  out_.flush();
  const bool write_ok = static_cast<bool>(out_);
  out_.close();
  if (!write_ok || out_.fail()) {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
    throw IoError(target_.string(), "write failed (disk full or I/O error)");
  }
  std::error_code ec;
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) {
    std::filesystem::remove(temporary_, ec);
    throw IoError(target_.string(),
                  "cannot rename the finished output into place: " + ec.message());
  }
  committed_ = true;
}

void WriteFileAtomically(const std::filesystem::path& target, std::string_view content) {
  AtomicFile out(target, /*binary=*/true);
  out.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  out.Commit();
}

std::string ReadFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw MissingInputError(path.string(), "no such file");
  if (std::filesystem::is_directory(path, ec)) {
    throw MissingInputError(path.string(), "is a folder, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw MissingInputError(path.string(), std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace teleassist::core
