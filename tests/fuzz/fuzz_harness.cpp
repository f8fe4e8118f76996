#include "fuzz_harness.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

namespace teleassist::fuzz {
namespace {

std::filesystem::path MakeScratchDir() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern =
      std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/teleassist-fuzz-XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) {
    std::perror("fuzz: mkdtemp");
    std::abort();
  }
  return pattern;
}

struct Scratch {
  std::filesystem::path dir = MakeScratchDir();
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

}  // namespace

const std::filesystem::path& ScratchDir() {
  static const Scratch scratch;
  return scratch.dir;
}

std::filesystem::path WriteInput(const std::filesystem::path& relative, const std::uint8_t* data,
                                 std::size_t size) {
  const std::filesystem::path path = ScratchDir() / relative;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) Violation("harness", "cannot write " + path.string());
  return path;
}

void Stage(const std::filesystem::path& from, const std::filesystem::path& relative) {
  const std::filesystem::path to = ScratchDir() / relative;
  std::filesystem::create_directories(to.parent_path());
  std::error_code ec;
  std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) Violation("harness", "cannot copy " + from.string() + ": " + ec.message());
}

std::filesystem::path SourceDir() { return TELEASSIST_SOURCE_DIR; }

void Violation(std::string_view target, std::string_view what) {
  std::fprintf(stderr, "fuzz %.*s: contract broken: %.*s\n", static_cast<int>(target.size()),
               target.data(), static_cast<int>(what.size()), what.data());
  std::fflush(stderr);
  std::abort();
}

}  // namespace teleassist::fuzz
