#include "text/source.h"

#include <fmt/format.h>

#include <algorithm>
#include <system_error>

#include "core/error.h"
#include "core/file_io.h"

namespace faceanim::text {

SourceBuffer::SourceBuffer(std::string fileName, std::string bytes)
    : fileName_(std::move(fileName)), bytes_(std::move(bytes)) {
  lineStarts_.push_back(0);
  for (std::size_t i = 0; i < bytes_.size(); ++i) {
    if (isLineBreak(bytes_, i)) lineStarts_.push_back(i + 1);
  }
}

std::string_view SourceBuffer::lineView(int line) const {
  if (line < 1 || line > lineCount()) return {};
  const std::size_t begin = lineStarts_[static_cast<std::size_t>(line - 1)];
  std::size_t end = line < lineCount() ? lineStarts_[static_cast<std::size_t>(line)] - 1
                                       : bytes_.size();
  if (end > begin && bytes_[end - 1] == '\r') --end;
  return std::string_view(bytes_).substr(begin, end - begin);
}

core::Excerpt SourceBuffer::excerpt(int line, std::size_t byteOffset, int width) const {
  const std::string_view text = lineView(line);
  if (text.empty()) return {};
  const std::size_t begin = lineStarts_[static_cast<std::size_t>(line - 1)];
  const std::size_t caret = byteOffset < begin ? 0 : byteOffset - begin;
  return core::makeExcerpt(text, std::min(caret, text.size()), width);
}

std::string readInputFile(const std::filesystem::path& path, core::Diagnostics& diags,
                          const std::string& displayName) {
  const std::string name = displayName.empty() ? path.string() : displayName;
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxInputBytes) {
      diags.error({name, 1, 1},
                  fmt::format("file is too large: {} bytes; faceanim reads at most {} bytes "
                              "(1 MiB) of text",
                              size, kMaxInputBytes));
      return {};
    }
  }
  // At most one byte past the limit, so a pipe or device cannot exhaust memory.
  std::string bytes;
  try {
    bytes = core::readFile(path, kMaxInputBytes);
  } catch (const core::IoError& e) {
    if (displayName.empty()) throw;
    throw core::IoError(fmt::format("cannot read {}: {}", name, e.reason()), e.path(), e.reason());
  }
  if (bytes.size() > kMaxInputBytes) {
    diags.error({name, 1, 1}, fmt::format("file is too large: more than {} bytes; faceanim "
                                          "reads at most {} bytes (1 MiB) of text",
                                          kMaxInputBytes, kMaxInputBytes));
    return {};
  }
  return bytes;
}

}  // namespace faceanim::text
