#pragma once

#include <cstddef>
#include <vector>

namespace faceanim::core {

/// A rendered frame: linear-light RGBA floats, alpha premultiplied (associated), rows
/// top to bottom. Alpha is the pixel's coverage (1 everywhere over an opaque background).
/// The renderer fills it and lib/output writes it; neither depends on the other.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> pixels;  ///< width·height·4 floats

  void resize(int w, int h) {
    width = w;
    height = h;
    pixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4, 0.0f);
  }
  float* at(int x, int y) {
    return pixels.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(x)) * 4;
  }
  const float* at(int x, int y) const {
    return pixels.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(x)) * 4;
  }
};

}  // namespace faceanim::core
