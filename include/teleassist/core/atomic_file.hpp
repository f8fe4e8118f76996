#pragma once
/// @file
/// Outputs are written to a temporary name beside the target and renamed on Commit(), so a reader
/// never sees a half-written file and an interrupted run leaves no truncated result behind.

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace teleassist::core {

/// A text or binary output file written atomically.
///
///   AtomicFile out("results/log.csv");
///   out.stream() << "t,x\n";
///   out.Commit();   // flush, check, rename; throws IoError on any failure
///
/// Destroyed without Commit() (an exception unwound past it), the temporary file is removed.
class AtomicFile {
 public:
  /// @throws IoError when the temporary file cannot be created (missing folder, read-only disk).
  explicit AtomicFile(std::filesystem::path target, bool binary = false);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return temporary_; }

  /// Flushes, checks that every write succeeded, and renames onto the target.
  /// @throws IoError naming the target when a write or the rename failed (e.g. disk full).
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Writes `content` to `target` atomically. @throws IoError.
void WriteFileAtomically(const std::filesystem::path& target, std::string_view content);

/// Reads a whole file. @throws MissingInputError when it does not exist or cannot be read.
std::string ReadFile(const std::filesystem::path& path);

/// The temporary name used for `target`: same folder, `.<name>.tmp.<pid>`.
std::filesystem::path TemporaryNameFor(const std::filesystem::path& target);

}  // namespace teleassist::core
