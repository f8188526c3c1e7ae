// An RGBA float image, top row first (x right, y down), as read back from GL and written out.
#pragma once

#include <cstddef>
#include <vector>

namespace shadecheck {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  // 4 floats per pixel

  Image() = default;
  Image(int w, int h, float fill = 0.0f)
      : width(w), height(h), rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4, fill) {}
  [[nodiscard]] std::size_t pixels() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  float* at(int x, int y) {
    return &rgba[4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x))];
  }
  [[nodiscard]] const float* at(int x, int y) const {
    return &rgba[4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x))];
  }
};

// What the GL side renders into (DESIGN.md): unclamped float, or what a real framebuffer stores.
enum class Target { rgba8, rgba32f };
const char* target_name(Target t);

}  // namespace shadecheck
