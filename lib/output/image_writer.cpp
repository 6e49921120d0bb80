#include "output/image_writer.h"

#include <Imath/half.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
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

  // The encoded file (declared before the writer, which must not outlive it).
  thread_local std::vector<unsigned char> encoded;
  encoded.clear();
  OIIO::Filesystem::IOVecOutput proxy(encoded);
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

  // Encoded in memory, then written by core::writeFileAtomically: OIIO 2.4's PNG writer
  // does not report a full disk (its file's writes and close go unchecked), and our own
  // write creates the temporary without following symlinks and checks every byte.
  if (!out->supports("ioproxy") || !out->set_ioproxy(&proxy)) {
    throw core::InternalError(
        fmt::format("{}: OpenImageIO cannot write this format to memory", path.string()));
  }
  const OIIO::TypeDesc type = format == ImageFormat::kPng ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::HALF;
  if (!out->open(path.string(), spec)) {
    throw core::IoError(
        fmt::format("{}: cannot encode the image: {}", path.string(), oiioError(out.get())));
  }
  if (!out->write_image(type, data)) {
    const std::string e = oiioError(out.get());
    out->close();
    throw core::IoError(fmt::format("{}: cannot encode the image: {}", path.string(), e));
  }
  if (!out->close()) {
    throw core::IoError(fmt::format("{}: cannot finish encoding the image: {}", path.string(),
                                    oiioError(out.get())));
  }
  core::writeFileAtomically(
      path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

namespace {

/// Reads `n` bytes at `offset`; false when the file is shorter or the read fails.
bool readAt(int fd, void* buf, std::size_t n, std::uint64_t offset) {
  auto* p = static_cast<char*>(buf);
  while (n > 0) {
    const ssize_t got = ::pread(fd, p, n, static_cast<off_t>(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    p += got;
    n -= static_cast<std::size_t>(got);
    offset += static_cast<std::uint64_t>(got);
  }
  return true;
}

std::uint32_t bigEndian32(const unsigned char* b) {
  return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) |
         b[3];
}

std::uint64_t littleEndian(const unsigned char* b, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | b[i];
  return v;
}

/// PNG (ISO/IEC 15948): the signature, IHDR first (8-bit, RGB or RGBA, our size), IEND last.
bool isCompletePng(int fd, std::uint64_t size, const FrameShape& shape) {
  constexpr std::size_t kHead = 8 + 8 + 13;  // signature, IHDR's length and type, its data
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  static constexpr unsigned char kIend[12] = {0,   0,   0,    0,    'I',  'E',
                                              'N', 'D', 0xae, 0x42, 0x60, 0x82};
  if (size < kHead + 4 + sizeof kIend) return false;
  unsigned char head[kHead];
  unsigned char tail[sizeof kIend];
  if (!readAt(fd, head, sizeof head, 0) || !readAt(fd, tail, sizeof tail, size - sizeof tail))
    return false;
  const unsigned char colourType = shape.channels == 4 ? 6 : 2;
  return std::equal(kSignature, kSignature + 8, head) && bigEndian32(head + 8) == 13 &&
         std::equal(head + 12, head + 16, "IHDR") &&
         bigEndian32(head + 16) == static_cast<std::uint32_t>(shape.width) &&
         bigEndian32(head + 20) == static_cast<std::uint32_t>(shape.height) && head[24] == 8 &&
         head[25] == colourType && std::equal(kIend, kIend + sizeof kIend, tail);
}

/// OpenEXR (openexr.com, "OpenEXR File Layout"): magic, version without the tiled, deep or
/// multi-part bits, the attributes (dataWindow, compression, channels), then the offset
/// table; every chunk (int y, int size, data) must lie inside the file.
bool isCompleteExr(int fd, std::uint64_t size, const FrameShape& shape) {
  constexpr std::size_t kMaxHeader = 65536;
  std::vector<unsigned char> h(static_cast<std::size_t>(std::min<std::uint64_t>(size, kMaxHeader)));
  if (h.size() < 8 || !readAt(fd, h.data(), h.size(), 0)) return false;
  if (littleEndian(h.data(), 4) != 20000630) return false;
  const std::uint64_t version = littleEndian(h.data() + 4, 4);
  if ((version & 0xff) != 2 || (version & (0x200 | 0x800 | 0x1000)) != 0) return false;
  std::size_t pos = 8;
  auto cString = [&](std::string& out) {
    const auto end = std::find(h.begin() + static_cast<std::ptrdiff_t>(pos), h.end(), 0);
    if (end == h.end()) return false;
    out.assign(h.begin() + static_cast<std::ptrdiff_t>(pos), end);
    pos = static_cast<std::size_t>(end - h.begin()) + 1;
    return true;
  };
  long long width = -1, height = -1;
  int channels = -1;
  int compression = -1;
  for (;;) {
    std::string name, type;
    if (!cString(name)) return false;
    if (name.empty()) break;
    if (!cString(type) || pos + 4 > h.size()) return false;
    const std::size_t length = littleEndian(h.data() + pos, 4);
    pos += 4;
    if (length > h.size() - pos) return false;
    const unsigned char* value = h.data() + pos;
    if (name == "dataWindow" && type == "box2i" && length == 16) {
      auto at = [&](int i) { return static_cast<std::int32_t>(littleEndian(value + 4 * i, 4)); };
      width = static_cast<long long>(at(2)) - at(0) + 1;
      height = static_cast<long long>(at(3)) - at(1) + 1;
    } else if (name == "compression" && type == "compression" && length == 1) {
      compression = value[0];
    } else if (name == "channels" && type == "chlist") {
      channels = 0;  // each: name, NUL, 16 bytes; a NUL ends the list
      for (std::size_t i = 0; i < length && value[i] != 0; ++channels) {
        while (i < length && value[i] != 0) ++i;
        i += 1 + 16;
      }
    }
    pos += length;
  }
  // Scan lines per chunk of each compression (OpenEXR's table; 8, 9 are DWAA, DWAB).
  static constexpr int kLines[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
  if (width != shape.width || height != shape.height || channels != shape.channels ||
      compression < 0 || compression > 9) {
    return false;
  }
  const int lines = kLines[compression];
  const std::uint64_t chunks = (static_cast<std::uint64_t>(height) + lines - 1) / lines;
  const std::uint64_t tableEnd = pos + 8 * chunks;
  if (tableEnd > size) return false;
  std::vector<unsigned char> table(static_cast<std::size_t>(8 * chunks));
  if (!readAt(fd, table.data(), table.size(), pos)) return false;
  for (std::uint64_t c = 0; c < chunks; ++c) {
    const std::uint64_t offset = littleEndian(table.data() + 8 * c, 8);
    unsigned char chunk[8];
    if (offset < tableEnd || offset > size - 8 || !readAt(fd, chunk, sizeof chunk, offset))
      return false;
    const std::uint64_t dataSize = littleEndian(chunk + 4, 4);
    if (dataSize > size - offset - 8) return false;
  }
  return true;
}

}  // namespace

bool isCompleteFrame(const std::filesystem::path& path, const FrameShape& shape) {
  ImageFormat format{};
  try {
    format = formatFromPath(path);
  } catch (const core::InputError&) {
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  struct stat st {};
  bool complete = false;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    const auto size = static_cast<std::uint64_t>(st.st_size);
    complete = format == ImageFormat::kPng ? isCompletePng(fd, size, shape)
                                           : isCompleteExr(fd, size, shape);
  }
  ::close(fd);
  return complete;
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
