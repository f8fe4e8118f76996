#include "teleassist/render/image.hpp"

#include <lodepng.h>

#include <stdexcept>
#include <string>
#include <string_view>

#include "teleassist/core/atomic_file.hpp"
#include "teleassist/core/error.hpp"

namespace teleassist::render {

void WritePng(const std::filesystem::path& path, const std::vector<std::uint8_t>& rgb, int width,
              int height) {
  if (width < 1 || height < 1 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
    throw std::invalid_argument("render::WritePng(" + path.string() +
                                "): " + std::to_string(rgb.size()) + " bytes for a " +
                                std::to_string(width) + "x" + std::to_string(height) +
                                " RGB image, expected width·height·3");
  }
  std::vector<unsigned char> png;
  const unsigned error = lodepng::encode(png, rgb.data(), static_cast<unsigned>(width),
                                         static_cast<unsigned>(height), LCT_RGB, 8);
  if (error != 0) {
    throw core::IoError(path.string(),
                        std::string("PNG encoding failed: ") + lodepng_error_text(error));
  }
  core::WriteFileAtomically(
      path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace teleassist::render
