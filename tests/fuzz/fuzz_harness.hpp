#pragma once
/// @file
/// What every fuzz target shares: a scratch folder for readers that take a path, and the contract
/// each reader is held to. On any input a reader either returns or throws a core::Error with exit
/// code 65 (bad data) or 66 (missing input, e.g. a file the input names); anything else it throws
/// (a library's exception, std::invalid_argument, an internal error) is a defect the user would
/// meet as exit 70, and the target aborts so that the fuzzer keeps the input. Crashes, leaks and
/// undefined behaviour are caught by the sanitizers, hangs by the fuzzer's timeout.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace teleassist::fuzz {

/// A folder of this process's own (created at first use under $TMPDIR, removed at exit).
const std::filesystem::path& ScratchDir();

/// Writes the input bytes to `ScratchDir() / relative` (creating folders) and returns the path.
std::filesystem::path WriteInput(const std::filesystem::path& relative, const std::uint8_t* data,
                                 std::size_t size);

/// Copies `from` (a file of the source folder) to `ScratchDir() / relative` once.
void Stage(const std::filesystem::path& from, const std::filesystem::path& relative);

/// The source folder (models/, scenes/, configs/ ...).
std::filesystem::path SourceDir();

/// Prints what broke the contract and aborts (a finding).
[[noreturn]] void Violation(std::string_view target, std::string_view what);

/// Runs `read` and enforces the contract above; `target` names the fuzz target in messages.
template <class Read>
void ExpectReadOrRefuse(std::string_view target, Read&& read);

}  // namespace teleassist::fuzz

#include "fuzz_harness_impl.hpp"
