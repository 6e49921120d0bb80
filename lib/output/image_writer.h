#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/image.h"

namespace faceanim::output {

enum class ImageFormat : std::uint8_t {
  kPng,  ///< 8-bit sRGB, straight (unassociated) alpha
  kExr,  ///< linear half float, premultiplied alpha (OpenEXR's convention)
};

struct WriteOptions {
  /// Write the alpha channel (RGBA); otherwise RGB, composited as rendered.
  bool alpha = false;
  /// zlib level 0..9 for PNG. 1 costs about half of OIIO's default 6, for larger
  /// files (docs/performance.md, "Image writing").
  int pngCompression = 1;
};

/// The format a path's extension names (".png" or ".exr", any case); throws
/// core::InputError for any other extension.
ImageFormat formatFromPath(const std::filesystem::path& path);

/// "png" or "exr".
std::string_view extension(ImageFormat format);

/// Writes `image` (linear, premultiplied RGBA floats) to `path` in the format its
/// extension names. The image is encoded in memory and written by
/// core::writeFileAtomically: to a new, locked temporary in the same folder (never through a
/// symlink), every write and the close checked, then renamed, so `path` is either absent,
/// the old file, or the whole new one. A failure (a full disk, say) throws core::IoError
/// naming the path and the reason (OIIO's error text for encoding) and leaves no
/// temporary file behind.
void writeImage(const std::filesystem::path& path, const core::Image& image,
                const WriteOptions& options);

/// What a finished frame holds: its size and channel count (3, or 4 with alpha).
struct FrameShape {
  int width = 0;
  int height = 0;
  int channels = 3;
};

/// True when `path` is a complete frame of `shape` in the format its extension names, as
/// writeImage writes them: a regular file (a symlink is not), a PNG whose header matches and
/// that ends with its IEND chunk, or a single-part scanline EXR whose header matches and
/// every chunk of which lies inside the file. Cheap: reads the header and a few bytes per
/// EXR chunk, decodes no pixels. `say --resume` renders again the frames that fail it.
bool isCompleteFrame(const std::filesystem::path& path, const FrameShape& shape);

/// "frame_00001.png" for frame 1 of up to 99999; the zero padding grows to the digits
/// of `frameCount` when it has more than five ("frame_000001.png" for 100000 frames), so
/// names sort and ffmpeg's "frame_%05d.png" (or %06d, ...) reads them. `ext` without a
/// dot, e.g. "png". `index1Based` ≥ 1.
std::string frameFileName(long long index1Based, long long frameCount, std::string_view ext);

/// The ffmpeg input pattern matching frameFileName: "frame_%05d.png".
std::string framePattern(long long frameCount, std::string_view ext);

/// Linear → sRGB transfer function (IEC 61966-2-1), for one channel in [0, 1].
float linearToSrgb(float linear);

}  // namespace faceanim::output
