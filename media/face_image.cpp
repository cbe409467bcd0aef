#include "media/face_image.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "media/detail/canvas.h"

namespace oris::media {

render::Image render_face(render::Renderer& renderer,
                          const rig::RiggedFace& face,
                          const std::vector<glm::dvec3>& positions,
                          render::View view,
                          bool show_muscles) {
    render::RenderMesh rm;
    rm.positions = positions;
    rm.triangles = rig::triangulate(face.mesh);
    rm.regions.reserve(positions.size());
    for (auto r : face.rig.labels.region) rm.regions.push_back(static_cast<render::Region>(r));
    // A mesh whose mouth is an open hole (no interior geometry) gets a dark backdrop disc behind
    // the lips, so the opening reads as a mouth cavity and not as a view through the head.
    const bool has_interior = std::any_of(face.rig.labels.region.begin(), face.rig.labels.region.end(),
                                          [](unsigned char r) { return r == 2; });
    if (!has_interior) {
        const auto& oo = face.rig.orbicularis;
        const auto& fr = face.rig.frame;
        const double s = face.rig.face_scale_mm;
        const glm::dvec3 c = oo.centre - 0.14 * s * fr.z - 0.3 * oo.semi_axes.y * fr.y;
        const int first = static_cast<int>(rm.positions.size());
        constexpr int kSegments = 32;
        rm.positions.push_back(c);
        rm.regions.push_back(render::Region::Interior);
        for (int i = 0; i < kSegments; ++i) {
            const double t = 2 * std::numbers::pi * i / kSegments;
            rm.positions.push_back(c + 0.55 * oo.semi_axes.x * std::cos(t) * fr.x +
                                   1.5 * oo.semi_axes.y * std::sin(t) * fr.y);
            rm.regions.push_back(render::Region::Interior);
        }
        for (int i = 0; i < kSegments; ++i)
            rm.triangles.push_back({first, first + 1 + i, first + 1 + (i + 1) % kSegments});
    }
    render::RenderOptions opt;
    opt.view = view;
    const auto& lm = face.rig.landmarks;
    const auto& rest = face.mesh.positions;
    const glm::dvec3 eyes = 0.5 * (rest[static_cast<std::size_t>(lm[36])] + rest[static_cast<std::size_t>(lm[45])]);
    const glm::dvec3 chin = rest[static_cast<std::size_t>(lm[8])];
    opt.target = 0.5 * (eyes + chin);
    opt.radius = 0.95 * face.rig.face_scale_mm;
    if (show_muscles) {
        for (const auto& m : face.rig.linear) {
            const bool mouth = m.lip_side != rig::LipSide::Upper || m.name.rfind("levator", 0) == 0;
            opt.segments.push_back({m.attachment, m.insertion,
                                    mouth ? glm::vec3(0.95f, 0.25f, 0.2f) : glm::vec3(0.25f, 0.55f, 1.0f)});
        }
        // The sphincter as its ellipse in the face plane.
        const auto& oo = face.rig.orbicularis;
        const auto& fr = face.rig.frame;
        constexpr int kSteps = 32;
        for (int i = 0; i < kSteps; ++i) {
            const double t0 = 2 * std::numbers::pi * i / kSteps, t1 = 2 * std::numbers::pi * (i + 1) / kSteps;
            auto pt = [&](double t) {
                return oo.centre + oo.semi_axes.x * std::cos(t) * fr.x + oo.semi_axes.y * std::sin(t) * fr.y;
            };
            opt.segments.push_back({pt(t0), pt(t1), glm::vec3(1.0f, 0.8f, 0.2f)});
        }
    }
    return renderer.render(rm, opt);
}

void label_image(render::Image& image, const std::string& text) {
    detail::Canvas canvas(image);
    cairo_t* cr = canvas.cr();
    double size = std::max(13.0, 0.12 * std::min(image.width, image.height));
    canvas.font(size, size >= 16);  // bold closes up the small sizes
    // a long name on a small tile: smaller type, so that the whole label stays on the tile
    const double fits = (image.width - 0.8 * size) / (canvas.text_width(text) + 0.6 * size);
    if (fits < 1) {
        size *= fits;
        canvas.font(size, size >= 16);
    }
    const double pad = std::round(0.3 * size), margin = std::round(0.25 * size);
    cairo_font_extents_t fe;
    cairo_font_extents(cr, &fe);
    const double w = canvas.text_width(text) + 2 * pad, h = fe.ascent + fe.descent + pad;
    const double r = 0.25 * size;
    // the plate: a rounded rectangle at the corner
    cairo_new_sub_path(cr);
    cairo_arc(cr, margin + w - r, margin + r, r, -std::numbers::pi / 2, 0);
    cairo_arc(cr, margin + w - r, margin + h - r, r, 0, std::numbers::pi / 2);
    cairo_arc(cr, margin + r, margin + h - r, r, std::numbers::pi / 2, std::numbers::pi);
    cairo_arc(cr, margin + r, margin + r, r, std::numbers::pi, 1.5 * std::numbers::pi);
    cairo_close_path(cr);
    cairo_set_source_rgba(cr, 0.05, 0.06, 0.08, 0.62);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.98, 0.98, 0.98);
    canvas.text(margin + pad, margin + pad / 2 + fe.ascent, text);
    image = canvas.image();
}

render::Image contact_sheet(const std::vector<render::Image>& images, int columns) {
    render::Image sheet;
    if (images.empty()) return sheet;
    const int w = images[0].width, h = images[0].height, gap = 4;
    const int n = static_cast<int>(images.size());
    const int rows = (n + columns - 1) / columns;
    sheet.width = columns * w + (columns + 1) * gap;
    sheet.height = rows * h + (rows + 1) * gap;
    sheet.rgb.assign(static_cast<std::size_t>(sheet.width) * sheet.height * 3, 235);
    for (int i = 0; i < n; ++i) {
        const int ox = gap + (i % columns) * (w + gap), oy = gap + (i / columns) * (h + gap);
        for (int y = 0; y < h; ++y)
            std::copy_n(&images[static_cast<std::size_t>(i)].rgb[static_cast<std::size_t>(y) * w * 3], w * 3,
                        &sheet.rgb[(static_cast<std::size_t>(oy + y) * sheet.width + ox) * 3]);
    }
    return sheet;
}

}  // namespace oris::media
