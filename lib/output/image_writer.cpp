#include "output/image_writer.h"

#include <fmt/format.h>

#include <OpenImageIO/imageio.h>
#include <Imath/half.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "core/file_io.h"

namespace faceanim::output {

namespace {

constexpr int kPngFilterSub = 0x10;  // libpng's PNG_FILTER_SUB

float srgbToLinear(float s) {
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

/// Exact, fast linear → 8-bit sRGB: a coarse table gives a starting code, the
/// thresholds between codes (the linear values of code + 0.5) finish the rounding.
class SrgbEncoder {
 public:
  SrgbEncoder() {
    for (int k = 0; k < 255; ++k) {
      threshold_[static_cast<std::size_t>(k)] = srgbToLinear((static_cast<float>(k) + 0.5f) / 255.0f);
    }
    threshold_[255] = 2.0f;
    int code = 0;
    for (int i = 0; i < kTable; ++i) {
      const float lin = static_cast<float>(i) / static_cast<float>(kTable - 1);
      while (code < 255 && lin > threshold_[static_cast<std::size_t>(code)]) ++code;
      start_[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(code);
    }
  }

  std::uint8_t operator()(float lin) const {
    if (!(lin > 0.0f)) return 0;  // also NaN
    if (lin >= 1.0f) return 255;
    // start_[i] is the code of i/(kTable-1) ≤ lin, so only upward steps remain.
    auto code = static_cast<int>(start_[static_cast<std::size_t>(lin * static_cast<float>(kTable - 1))]);
    while (code < 255 && lin > threshold_[static_cast<std::size_t>(code)]) ++code;
    return static_cast<std::uint8_t>(code);
  }

 private:
  static constexpr int kTable = 4096;
  std::array<float, 256> threshold_{};
  std::array<std::uint8_t, kTable> start_{};
};

const SrgbEncoder& encoder() {
  static const SrgbEncoder e;
  return e;
}

std::string oiioError(const OIIO::ImageOutput* out) {
  std::string e = out != nullptr ? out->geterror() : std::string();
  if (e.empty()) e = OIIO::geterror();
  if (e.empty()) e = "unknown OpenImageIO error";
  return e;
}

}  // namespace

float linearToSrgb(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

ImageFormat formatFromPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".exr") return ImageFormat::kExr;
  throw core::InputError(fmt::format(
      "{}: cannot write images of type \"{}\" (use .png or .exr)", path.string(), ext));
}

std::string_view extension(ImageFormat format) {
  return format == ImageFormat::kPng ? "png" : "exr";
}

void writeImage(const std::filesystem::path& path, const core::Image& image,
                const WriteOptions& options) {
  const ImageFormat format = formatFromPath(path);
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) *
                                 static_cast<std::size_t>(image.height) * 4) {
    throw core::InternalError(fmt::format("writeImage: a {}x{} image with {} floats", image.width,
                                          image.height, image.pixels.size()));
  }
  if (options.pngCompression < 0 || options.pngCompression > 9) {
    throw core::InputError(
        fmt::format("PNG compression level {} is out of range (0 to 9)", options.pngCompression));
  }
  const int channels = options.alpha ? 4 : 3;
  const std::size_t count = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);

  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path.string());
  if (!out) {
    throw core::IoError(fmt::format("{}: cannot create an image writer: {}", path.string(),
                                    oiioError(nullptr)));
  }

  OIIO::ImageSpec spec;
  // Kept per thread (the FrameWriter's): no allocation and zeroing of 6 MB (1080p PNG)
  // or 12 MB (EXR) per frame; every element is overwritten below.
  thread_local std::vector<std::uint8_t> bytes;
  thread_local std::vector<Imath::half> halves;
  const void* data = nullptr;
  if (format == ImageFormat::kPng) {
    spec = OIIO::ImageSpec(image.width, image.height, channels, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("png:compressionLevel", options.pngCompression);
    // One fixed row filter (Sub) instead of libpng's adaptive choice among all five:
    // measured here at 1080p, level 1, it halves the time (23 against 54 ms) for a file
    // 2 % larger.
    spec.attribute("png:filter", kPngFilterSub);
    // We un-premultiply ourselves, before the sRGB encoding, as PNG wants.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    bytes.resize(count * static_cast<std::size_t>(channels));
    const SrgbEncoder& enc = encoder();
    const float* src = image.pixels.data();
    std::uint8_t* dst = bytes.data();
    for (std::size_t i = 0; i < count; ++i, src += 4, dst += channels) {
      float r = src[0], g = src[1], b = src[2];
      if (options.alpha) {
        const float a = src[3];
        if (a > 0.0f && a < 1.0f) {
          r /= a;
          g /= a;
          b /= a;
        }
        dst[3] = static_cast<std::uint8_t>(std::lround(std::clamp(a, 0.0f, 1.0f) * 255.0f));
      }
      dst[0] = enc(r);
      dst[1] = enc(g);
      dst[2] = enc(b);
    }
    data = bytes.data();
  } else {
    spec = OIIO::ImageSpec(image.width, image.height, channels, OIIO::TypeDesc::HALF);
    spec.attribute("oiio:ColorSpace", "Linear");
    spec.attribute("compression", "zip");
    // The colour goes out premultiplied, as rendered: OpenEXR defines RGB as
    // premultiplied by A, and OIIO reads it so. No attribute says it: OIIO 2.4's EXR
    // writer drops "oiio:UnassociatedAlpha" (and every other "oiio:" hint but a few),
    // and OpenEXR has no header field for it.
    // Converting to half here is far cheaper than handing OIIO floats (docs/render.md, "Frames").
    halves.resize(count * static_cast<std::size_t>(channels));
    const float* src = image.pixels.data();
    Imath::half* dst = halves.data();
    for (std::size_t i = 0; i < count; ++i, src += 4, dst += channels) {
      for (int c = 0; c < channels; ++c) dst[c] = Imath::half(src[c]);
    }
    data = halves.data();
  }

  // "frame_00001.png.tmp": the name output::isOurTempFileName knows (--resume).
  const std::filesystem::path tmp = path.parent_path() / (path.filename().string() + ".tmp");
  const OIIO::TypeDesc type = format == ImageFormat::kPng ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::HALF;
  core::writeFileAtomically(
      path,
      [&](const std::filesystem::path& file) {
        if (!out->open(file.string(), spec)) {
          throw core::IoError(fmt::format("{}: cannot open for writing: {}", file.string(), oiioError(out.get())));
        }
        if (!out->write_image(type, data)) {
          const std::string e = oiioError(out.get());
          out->close();
          throw core::IoError(fmt::format("{}: cannot write the image: {}", file.string(), e));
        }
        if (!out->close()) {
          throw core::IoError(fmt::format("{}: cannot finish writing: {}", file.string(), oiioError(out.get())));
        }
      },
      tmp);
}

std::string frameFileName(long long index1Based, long long frameCount, std::string_view ext) {
  int digits = 1;
  for (long long n = std::max(frameCount, index1Based); n >= 10; n /= 10) ++digits;
  digits = std::max(digits, 5);
  return fmt::format("frame_{:0{}d}.{}", index1Based, digits, ext);
}

std::string framePattern(long long frameCount, std::string_view ext) {
  int digits = 1;
  for (long long n = frameCount; n >= 10; n /= 10) ++digits;
  return fmt::format("frame_%0{}d.{}", std::max(digits, 5), ext);
}

}  // namespace faceanim::output
