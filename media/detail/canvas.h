#pragma once
//! \file Internal to oris_media (never included from its public headers): a Cairo drawing surface
//! over a render::Image, and text in one typeface (DejaVu Sans, Debian's fonts-dejavu-core).

#include <cairo.h>

#include <string>

#include "render/render.h"

namespace oris::media::detail {

class Canvas {
public:
    //! A width x height surface filled with `grey` (0..1).
    Canvas(int width, int height, double grey);
    //! A surface holding a copy of `image`'s pixels.
    explicit Canvas(const render::Image& image);
    ~Canvas();
    Canvas(const Canvas&) = delete;
    Canvas& operator=(const Canvas&) = delete;

    cairo_t* cr() const { return cr_; }
    //! The drawing so far as an RGB image. \throw oris::IoError when Cairo reports an error.
    render::Image image() const;

    //! Selects the typeface at `size_px` pixels (em size).
    void font(double size_px, bool bold = false) const;
    //! Advance width of `text` in the current font, in pixels.
    double text_width(const std::string& text) const;
    //! Draws `text` with its baseline starting at (x, y); `align` 0 = left, 0.5 = centred,
    //! 1 = right of x.
    void text(double x, double y, const std::string& text, double align = 0) const;

private:
    cairo_surface_t* surface_ = nullptr;
    cairo_t* cr_ = nullptr;
};

}  // namespace oris::media::detail
