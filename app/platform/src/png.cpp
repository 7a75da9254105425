// PNG encoding through libstb (its implementation lives in libstb; never define
// STB_IMAGE_WRITE_IMPLEMENTATION here) into the project's atomic file writer.
#include <stb_image_write.h>
#include <string>

#include "ramanbench/platform/window.hpp"
#include "ramanbench/base/atomic_file.hpp"

namespace ramanbench::platform {

Result<void> write_png(const std::filesystem::path& path, const RgbaImage& image) {
  if (image.width <= 0 || image.height <= 0) return fail(Errc::invalid_argument, path.string() + ": empty image");
  std::string bytes;
  auto sink = [](void* ctx, void* data, int size) {
    static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
  };
  if (stbi_write_png_to_func(sink, &bytes, image.width, image.height, 4, image.rgba.data(), image.width * 4) == 0)
    return fail(Errc::io_error, path.string() + ": PNG encoding failed");
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
  }
  return write_file_atomic(path, bytes);
}

}  // namespace ramanbench::platform
