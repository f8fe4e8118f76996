#pragma once
/// @file
/// PNG output of RGB images.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace teleassist::render {

/// Writes an 8-bit RGB image (w·h·3 bytes, top row first) as PNG, atomically (core::AtomicFile).
/// @throws std::invalid_argument when rgb.size() != w·h·3; core::IoError when it cannot be written.
void WritePng(const std::filesystem::path& path, const std::vector<std::uint8_t>& rgb, int width,
              int height);

}  // namespace teleassist::render
