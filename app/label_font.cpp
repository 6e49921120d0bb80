#include "app/label_font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <string>
#include <system_error>

#include "core/utf8.h"

namespace faceanim::app {

struct LabelFont::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
};

LabelFont::LabelFont(const std::filesystem::path& fontFile) : impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->library) != 0) {
    impl_->library = nullptr;
    return;
  }
  std::vector<std::filesystem::path> candidates;
  if (!fontFile.empty()) candidates.push_back(fontFile);
  candidates.emplace_back("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf");
  candidates.emplace_back("/usr/share/fonts/TTF/DejaVuSans.ttf");
  candidates.emplace_back("/usr/share/fonts/dejavu/DejaVuSans.ttf");
  for (const auto& p : candidates) {
    std::error_code ec;
    if (!std::filesystem::exists(p, ec)) continue;
    if (FT_New_Face(impl_->library, p.c_str(), 0, &impl_->face) == 0) return;
    impl_->face = nullptr;
  }
}

LabelFont::~LabelFont() {
  if (impl_->face) FT_Done_Face(impl_->face);
  if (impl_->library) FT_Done_FreeType(impl_->library);
}

bool LabelFont::hasFont() const { return impl_->face != nullptr; }

int LabelFont::width(std::string_view text, int pixelSize) const {
  if (!hasFont()) return static_cast<int>(text.size()) * pixelSize * 6 / 10;
  FT_Set_Pixel_Sizes(impl_->face, 0, static_cast<FT_UInt>(pixelSize));
  long advance = 0;
  for (char32_t c : core::decodeLossy(text)) {
    if (FT_Load_Char(impl_->face, c, FT_LOAD_DEFAULT) != 0) continue;
    advance += impl_->face->glyph->advance.x;
  }
  return static_cast<int>(advance / 64);
}

int LabelFont::draw(OIIO::ImageBuf& dst, int x, int y, std::string_view text, int pixelSize,
                    std::array<float, 3> rgb) const {
  if (!hasFont()) {
    std::string ascii;
    for (char32_t c : core::decodeLossy(text)) ascii += (c < 0x80) ? static_cast<char>(c) : '?';
    const int channels = dst.nchannels();
    std::vector<float> colour(static_cast<size_t>(channels), 1.0f);
    for (int i = 0; i < std::min(channels, 3); ++i) colour[static_cast<size_t>(i)] = rgb[static_cast<size_t>(i)];
    OIIO::ImageBufAlgo::render_text(dst, x, y, ascii, pixelSize, "", colour);
    return width(text, pixelSize);
  }
  FT_Face face = impl_->face;
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixelSize));
  const OIIO::ROI roi = dst.roi();
  const int channels = dst.nchannels();
  std::vector<float> px(static_cast<size_t>(channels));
  long penX = static_cast<long>(x) * 64;
  for (char32_t c : core::decodeLossy(text)) {
    if (FT_Load_Char(face, c, FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot g = face->glyph;
    const FT_Bitmap& bm = g->bitmap;
    const int left = static_cast<int>(penX / 64) + g->bitmap_left;
    const int top = y - g->bitmap_top;
    for (unsigned row = 0; row < bm.rows; ++row) {
      for (unsigned col = 0; col < bm.width; ++col) {
        const int px0 = left + static_cast<int>(col);
        const int py0 = top + static_cast<int>(row);
        if (px0 < roi.xbegin || px0 >= roi.xend || py0 < roi.ybegin || py0 >= roi.yend) continue;
        const float a = static_cast<float>(bm.buffer[static_cast<long>(row) * bm.pitch + col]) / 255.0f;
        if (a <= 0.0f) continue;
        dst.getpixel(px0, py0, px.data(), channels);
        for (int ch = 0; ch < std::min(channels, 3); ++ch)
          px[static_cast<size_t>(ch)] = px[static_cast<size_t>(ch)] * (1.0f - a) + rgb[static_cast<size_t>(ch)] * a;
        if (channels > 3) px[3] = std::max(px[3], a);
        dst.setpixel(px0, py0, px.data(), channels);
      }
    }
    penX += g->advance.x;
  }
  return static_cast<int>(penX / 64) - x;
}

}  // namespace faceanim::app
