#pragma once

#include <OpenImageIO/imagebuf.h>

#include <array>
#include <filesystem>
#include <memory>
#include <string_view>

namespace faceanim::app {

/// Draws text labels into images (the contact sheet's captions).
///
/// OpenImageIO 2.4.7's ImageBufAlgo::render_text decodes UTF-8 wrongly (Debian 12's
/// version draws "ş" as a box: Strutil::utf8_to_unicode keeps only the last six bits),
/// so Turkish letters are drawn here with FreeType, the library OIIO itself uses, and a
/// DejaVu Sans font (Debian's fonts-dejavu-core). When neither is found, ASCII labels
/// fall back to render_text and other characters to '?'.
class LabelFont {
 public:
  /// Opens `fontFile`, or the first DejaVu Sans found in the usual Debian places.
  explicit LabelFont(const std::filesystem::path& fontFile = {});
  ~LabelFont();
  LabelFont(const LabelFont&) = delete;
  LabelFont& operator=(const LabelFont&) = delete;

  /// Whether a FreeType font was found (otherwise the render_text fallback is used).
  bool hasFont() const;

  /// Draws UTF-8 `text` with its baseline at (x, y) of `dst` (RGB or RGBA float),
  /// `pixelSize` pixels high, blending `rgb` over the image by the glyph coverage.
  /// Returns the advance in pixels.
  int draw(OIIO::ImageBuf& dst, int x, int y, std::string_view text, int pixelSize,
           std::array<float, 3> rgb) const;

  /// The advance of `text` in pixels at `pixelSize` (for centring).
  int width(std::string_view text, int pixelSize) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace faceanim::app
