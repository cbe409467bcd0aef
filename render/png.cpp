// PNG output through libpng's simplified API.

#include <png.h>

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "render/render.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"

namespace oris::render {

std::vector<std::uint8_t> encode_png(const Image& image) {
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != static_cast<std::size_t>(image.width) *
                                static_cast<std::size_t>(image.height) * 3)
        throw InvalidInput("image is " + std::to_string(image.width) + "x" +
                           std::to_string(image.height) + " with " +
                           std::to_string(image.rgb.size()) + " bytes, expected width*height*3");

    // The simplified API reports errors as return values (no longjmp across C++ frames).
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(image.width);
    png.height = static_cast<png_uint_32>(image.height);
    png.format = PNG_FORMAT_RGB;
    png.flags = PNG_IMAGE_FLAG_FAST;  // animation frames: speed over a few percent of size
    std::vector<std::uint8_t> encoded(PNG_IMAGE_PNG_SIZE_MAX(png));
    png_alloc_size_t size = encoded.size();
    const png_int_32 row_stride = static_cast<png_int_32>(image.width) * 3;
    if (png_image_write_to_memory(&png, encoded.data(), &size, 0, image.rgb.data(), row_stride,
                                  nullptr) == 0) {
        const std::string message = png.message;
        png_image_free(&png);
        throw IoError("PNG encoding failed: " + message);
    }
    encoded.resize(size);
    return encoded;
}

void write_png(const std::filesystem::path& path, const Image& image) {
    // Encode to memory first: the file is only touched once the whole PNG exists.
    std::vector<std::uint8_t> encoded;
    try {
        encoded = encode_png(image);
    } catch (const InvalidInput& e) {
        throw InvalidInput(path.string() + ": " + e.what());
    } catch (const IoError& e) {
        throw IoError(path.string() + ": " + e.what());
    }
    write_file_atomically(
        path,
        [&](std::ostream& out) {
            out.write(reinterpret_cast<const char*>(encoded.data()),
                      static_cast<std::streamsize>(encoded.size()));
        },
        true);
}

Image read_png(const std::filesystem::path& path) {
    png_image png{};
    png.version = PNG_IMAGE_VERSION;
    if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
        const std::string message = png.message;
        png_image_free(&png);
        throw IoError(path.string() + ": cannot read as PNG: " + message);
    }
    png.format = PNG_FORMAT_RGB;
    Image image;
    image.width = static_cast<int>(png.width);
    image.height = static_cast<int>(png.height);
    image.rgb.resize(PNG_IMAGE_SIZE(png));
    const png_color black{0, 0, 0};
    if (png_image_finish_read(&png, &black, image.rgb.data(), 0, nullptr) == 0) {
        const std::string message = png.message;
        png_image_free(&png);
        throw IoError(path.string() + ": PNG decoding failed: " + message);
    }
    return image;
}

}  // namespace oris::render
