#include "media/face_image.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include "media/detail/canvas.h"
#include "rig/lip_regions.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/landmarks68.h"

namespace oris::media {

ExtraParts extra_parts(const rig::MouthParts& parts, const std::vector<glm::dvec3>& posed) {
    ExtraParts e;
    e.positions = posed;
    e.triangles = parts.triangles;
    e.regions.reserve(parts.kind.size());
    for (const auto k : parts.kind) {
        switch (k) {
        case rig::PartKind::UpperTeeth:
        case rig::PartKind::LowerTeeth: e.regions.push_back(render::Region::Teeth); break;
        case rig::PartKind::UpperGum: e.regions.push_back(render::Region::Gum); break;
        case rig::PartKind::LowerMouth: e.regions.push_back(render::Region::Tongue); break;
        case rig::PartKind::Sclera: e.regions.push_back(render::Region::Eye); break;
        case rig::PartKind::Iris: e.regions.push_back(render::Region::Iris); break;
        }
    }
    return e;
}

std::pair<glm::dvec3, double> face_framing(const rig::RiggedFace& face) {
    const auto& lm = face.rig.landmarks;
    const auto& rest = face.mesh.positions;
    const auto& fr = face.rig.frame;
    const double s = face.rig.face_scale_mm;
    const glm::dvec3 eyes = 0.5 * (rest[static_cast<std::size_t>(lm[36])] + rest[static_cast<std::size_t>(lm[45])]);
    const glm::dvec3 chin = rest[static_cast<std::size_t>(lm[8])];
    // heights along the frame's up axis, measured from the eye line
    const double top = kForeheadAboveEyes * s;
    const double bottom = glm::dot(chin - eyes, fr.y) - kMarginBelowChin * s;
    const double half = 0.5 * (top - bottom);
    // the face's half width (cheek to cheek ~ 0.8 s) must fit too
    const double radius = std::max(half, 0.8 * s);
    const glm::dvec3 centre = eyes + 0.5 * (top + bottom) * fr.y + glm::dot(chin - eyes, fr.z) * 0.5 * fr.z;
    return {centre, radius};
}

std::vector<float> lip_border_distances(const rig::RiggedFace& face) {
    const auto& rig = face.rig;
    const auto border = rig::vermilion_border(face.mesh, rig.landmarks, rig.frame);
    std::vector<float> out(face.mesh.positions.size());
    for (std::size_t v = 0; v < out.size(); ++v) {
        const unsigned char r = v < rig.labels.region.size() ? rig.labels.region[v] : 0;
        if (r == 2) {  // the interior meets the lips
            out[v] = 1.0f;
        } else if (r == 0 || r == 1) {
            const glm::dvec3 d = face.mesh.positions[v] - rig.frame.origin;
            const glm::dvec2 p(glm::dot(d, rig.frame.x), glm::dot(d, rig.frame.y));
            const double dist = rig::distance_to_loop(p, border);
            const bool inside = rig::inside_loop(p, border);
            // a lip vertex by its signed distance; skin inside the curve is lip where the lips
            // wrap back at the corners (MakeHuman: to 0.16 s behind P62), skin farther back
            const double depth = glm::dot(face.mesh.positions[v] - face.mesh.positions[static_cast<std::size_t>(
                                                                      rig.landmarks[62])], rig.frame.z);
            const bool wrap = depth > -rig::kLipDepthFraction * rig.face_scale_mm;
            out[v] = static_cast<float>(r == 1 || (inside && wrap) ? (inside ? dist : -dist) : (inside ? -1.0 : -dist));
        } else {
            out[v] = -1.0f;  // the eyes meet skin
        }
    }
    return out;
}

namespace {

// What render_face draws: the mesh with its regions (parts, backdrop) and the camera's options.
std::pair<render::RenderMesh, render::RenderOptions> face_scene(const rig::RiggedFace& face,
                                                                const std::vector<glm::dvec3>& positions,
                                                                render::View view,
                                                                bool show_muscles,
                                                                const ExtraParts* parts) {
    render::RenderMesh rm;
    rm.positions = positions;
    rm.triangles = rig::triangulate(face.mesh);
    rm.regions.reserve(positions.size());
    for (auto r : face.rig.labels.region) rm.regions.push_back(static_cast<render::Region>(r));
    rm.lip_border_mm = lip_border_distances(face);
    double backdrop_depth = 0.14 * face.rig.face_scale_mm;  // behind the lip centre, mm
    if (parts != nullptr) {
        // the parts replace a modelled mouth cavity: every triangle touching it goes (those that
        // join it to the lip line stretch into wedges in front of the tongue when the jaw opens);
        // the backdrop disc goes behind the tongue instead
        const auto& region = face.rig.labels.region;
        std::erase_if(rm.triangles, [&](const std::array<int, 3>& t) {
            return region[static_cast<std::size_t>(t[0])] == 2 || region[static_cast<std::size_t>(t[1])] == 2 ||
                   region[static_cast<std::size_t>(t[2])] == 2;
        });
        for (std::size_t i = 0; i < parts->positions.size(); ++i)
            if (parts->regions[i] == render::Region::Tongue || parts->regions[i] == render::Region::Gum)
                backdrop_depth = std::max(backdrop_depth, glm::dot(face.rig.orbicularis.centre - parts->positions[i],
                                                                   face.rig.frame.z) + 1.0);
        const int first = static_cast<int>(rm.positions.size());
        rm.positions.insert(rm.positions.end(), parts->positions.begin(), parts->positions.end());
        rm.regions.insert(rm.regions.end(), parts->regions.begin(), parts->regions.end());
        rm.lip_border_mm.insert(rm.lip_border_mm.end(), parts->positions.size(), -1.0f);
        for (const auto& t : parts->triangles) rm.triangles.push_back({first + t[0], first + t[1], first + t[2]});
    }
    // A mesh whose mouth is an open hole (no interior geometry) gets a dark backdrop disc behind
    // the lips, so the opening reads as a mouth cavity and not as a view through the head.
    const bool has_interior = std::any_of(face.rig.labels.region.begin(), face.rig.labels.region.end(),
                                          [](unsigned char r) { return r == 2; }) &&
                              parts == nullptr;
    if (!has_interior) {
        const auto& oo = face.rig.orbicularis;
        const auto& fr = face.rig.frame;
        const glm::dvec3 c = oo.centre - backdrop_depth * fr.z - 0.3 * oo.semi_axes.y * fr.y;
        const int first = static_cast<int>(rm.positions.size());
        constexpr int kSegments = 32;
        rm.positions.push_back(c);
        rm.regions.push_back(render::Region::Interior);
        rm.lip_border_mm.insert(rm.lip_border_mm.end(), kSegments + 1, 1.0f);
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
    opt.lighting = render::Lighting::Portrait;
    std::tie(opt.target, opt.radius) = face_framing(face);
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
    return {std::move(rm), std::move(opt)};
}

}  // namespace

render::Image render_face(render::Renderer& renderer,
                          const rig::RiggedFace& face,
                          const std::vector<glm::dvec3>& positions,
                          render::View view,
                          bool show_muscles,
                          const ExtraParts* parts) {
    const auto [rm, opt] = face_scene(face, positions, view, show_muscles, parts);
    return renderer.render(rm, opt);
}

MouthPicture render_mouth(render::Renderer& renderer,
                          const rig::RiggedFace& face,
                          const std::vector<glm::dvec3>& positions,
                          const ExtraParts* parts) {
    auto [rm, opt] = face_scene(face, positions, render::View::Front, false, parts);
    const auto& lm = face.rig.landmarks;
    const auto& rest = face.mesh.positions;
    // Framed like a video mouth crop (capture/mouth_crops.h): the lips at rest with their width
    // again as margin, so the crop's side is about twice the mouth's width.
    const glm::dvec3 left = rest[static_cast<std::size_t>(lm[lm68::kOuterCornerL])];
    const glm::dvec3 right = rest[static_cast<std::size_t>(lm[lm68::kOuterCornerR])];
    opt.target = 0.5 * (left + right);
    opt.radius = glm::length(left - right);
    MouthPicture out;
    out.image = renderer.render(rm, opt);
    std::vector<glm::dvec3> points;
    for (int i = 0; i < kMouthPointCount; ++i) points.push_back(positions[static_cast<std::size_t>(lm[lm68::kMouthFirst + i])]);
    points.push_back(rest[static_cast<std::size_t>(lm[lm68::kEyeOuterR])]);
    points.push_back(rest[static_cast<std::size_t>(lm[lm68::kEyeOuterL])]);
    const auto px = render::project_to_pixels(rm, opt, out.image.width, out.image.height, points);
    for (int i = 0; i < kMouthPointCount; ++i) out.mouth_px[static_cast<std::size_t>(i)] = px[static_cast<std::size_t>(i)];
    out.face_scale_px = glm::length(px[kMouthPointCount] - px[kMouthPointCount + 1]);
    return out;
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

namespace {

constexpr int kSheetGap = 4;

// Caption type size for a cell `width` pixels wide: legible on a 96-pixel tile, not shouting
// on a 480-pixel one.
double caption_font_px(int width) { return std::clamp(0.075 * width, 10.0, 20.0); }

}  // namespace

int caption_strip_height(int width) {
    return static_cast<int>(std::lround(2.7 * caption_font_px(width)));
}

std::array<int, 2> labelled_cell_origin(int index, int columns, int width, int height) {
    const int cell_h = height + caption_strip_height(width);
    return {kSheetGap + (index % columns) * (width + kSheetGap), kSheetGap + (index / columns) * (cell_h + kSheetGap)};
}

render::Image labelled_sheet(const std::vector<SheetCell>& cells, int columns) {
    if (columns < 1) throw InvalidInput("contact sheet: columns = " + std::to_string(columns) + ", expected >= 1");
    if (cells.empty()) return {};
    const int w = cells[0].image.width, h = cells[0].image.height;
    for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i].image.width != w || cells[i].image.height != h)
            throw InvalidInput("contact sheet: cell " + std::to_string(i) + " is " + std::to_string(cells[i].image.width) +
                               "x" + std::to_string(cells[i].image.height) + ", cell 0 is " + std::to_string(w) + "x" +
                               std::to_string(h));
    const int strip = caption_strip_height(w);
    const int n = static_cast<int>(cells.size());
    columns = std::min(columns, n);
    const int rows = (n + columns - 1) / columns;
    const int sheet_w = columns * w + (columns + 1) * kSheetGap;
    const int sheet_h = rows * (h + strip) + (rows + 1) * kSheetGap;
    detail::Canvas canvas(sheet_w, sheet_h, 235.0 / 255.0);
    render::Image pasted = canvas.image();
    for (int i = 0; i < n; ++i) {
        const auto [ox, oy] = labelled_cell_origin(i, columns, w, h);
        for (int y = 0; y < h; ++y)
            std::copy_n(&cells[static_cast<std::size_t>(i)].image.rgb[static_cast<std::size_t>(y) * w * 3], w * 3,
                        &pasted.rgb[(static_cast<std::size_t>(oy + y) * sheet_w + ox) * 3]);
    }
    detail::Canvas out(pasted);
    cairo_t* cr = out.cr();
    const double f = caption_font_px(w);
    for (int i = 0; i < n; ++i) {
        const auto [ox, oy] = labelled_cell_origin(i, columns, w, h);
        const double top = oy + h;
        cairo_rectangle(cr, ox, top, w, strip);
        cairo_set_source_rgb(cr, kCaptionStripRgb[0] / 255.0, kCaptionStripRgb[1] / 255.0, kCaptionStripRgb[2] / 255.0);
        cairo_fill(cr);
        // each line shrunk to the cell's width, less a margin
        const double cell_x = ox;  // (a structured binding: clang 14 cannot capture it)
        auto line = [&](const std::string& text, double size, bool bold, double baseline, double grey) {
            if (text.empty()) return;
            out.font(size, bold);
            const double room = w - 0.6 * f;
            const double tw = out.text_width(text);
            if (tw > room) out.font(size * room / tw, bold);
            cairo_set_source_rgb(cr, grey, grey, grey);
            out.text(cell_x + 0.5 * w, baseline, text, 0.5);
        };
        const auto& c = cells[static_cast<std::size_t>(i)];
        line(c.title, f, true, top + 1.15 * f, 1.0);
        line(c.detail, 0.85 * f, false, top + 2.3 * f, 0.78);
    }
    return out.image();
}

}  // namespace oris::media
