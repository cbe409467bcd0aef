#include "media/detail/canvas.h"

#include <cstdint>
#include <cstring>

#include "rig/vocab/errors.h"

namespace oris::media::detail {
namespace {

// Cairo's RGB24 pixel: a native-endian 32-bit word 0x00RRGGBB.
std::uint32_t pack(const std::uint8_t* rgb) {
    return (std::uint32_t{rgb[0]} << 16) | (std::uint32_t{rgb[1]} << 8) | std::uint32_t{rgb[2]};
}

}  // namespace

Canvas::Canvas(int width, int height, double grey) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
    cr_ = cairo_create(surface_);
    cairo_set_source_rgb(cr_, grey, grey, grey);
    cairo_paint(cr_);
}

Canvas::Canvas(const render::Image& image) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
    cairo_surface_flush(surface_);
    unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    if (data)
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const std::uint32_t p = pack(
                    &image.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                                static_cast<std::size_t>(x)) *
                               3]);
                std::memcpy(data + static_cast<std::ptrdiff_t>(y) * stride + x * 4, &p, 4);
            }
    cairo_surface_mark_dirty(surface_);
    cr_ = cairo_create(surface_);
}

Canvas::~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
}

render::Image Canvas::image() const {
    if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS)
        throw IoError(std::string("drawing: ") + cairo_status_to_string(cairo_status(cr_)));
    cairo_surface_flush(surface_);
    render::Image img;
    img.width = cairo_image_surface_get_width(surface_);
    img.height = cairo_image_surface_get_height(surface_);
    img.rgb.resize(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 3);
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            std::uint32_t p = 0;
            std::memcpy(&p, data + static_cast<std::ptrdiff_t>(y) * stride + x * 4, 4);
            auto* o = &img.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                                static_cast<std::size_t>(x)) *
                               3];
            o[0] = static_cast<std::uint8_t>(p >> 16);
            o[1] = static_cast<std::uint8_t>(p >> 8);
            o[2] = static_cast<std::uint8_t>(p);
        }
    return img;
}

void Canvas::font(double size_px, bool bold) const {
    cairo_select_font_face(cr_,
                           "DejaVu Sans",
                           CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size_px);
    // grey antialiasing with slight hinting: stems stay crisp, small glyphs keep their shapes
    // (full hinting merges the dot of an "i" into its stem at 11 px)
    cairo_font_options_t* options = cairo_font_options_create();
    cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
    cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_SLIGHT);
    cairo_set_font_options(cr_, options);
    cairo_font_options_destroy(options);
}

double Canvas::text_width(const std::string& text) const {
    cairo_text_extents_t e;
    cairo_text_extents(cr_, text.c_str(), &e);
    return e.x_advance;
}

void Canvas::text(double x, double y, const std::string& text, double align) const {
    cairo_move_to(cr_, x - align * text_width(text), y);
    cairo_show_text(cr_, text.c_str());
}

}  // namespace oris::media::detail
