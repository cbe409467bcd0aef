// The ARKit shapes a face's muscles can make, fitted to transferred ICT scans (author/arkit.h).

#include "author/arkit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "rig/deform.h"
#include "rig/measure.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/format.h"
#include "rig/vocab/json_io.h"
#include "rig/vocab/json_utf8.h"

namespace oris::author {
namespace {

// The ICT scan name of an ARKit name: mouthSmileLeft -> mouthSmile_L (a pair's base name, for a
// name without a side, is the combined pair of add_combined_pairs).
std::string scan_name(std::string_view arkit) {
    const std::string n(arkit);
    if (n.ends_with("Left")) return n.substr(0, n.size() - 4) + "_L";
    if (n.ends_with("Right")) return n.substr(0, n.size() - 5) + "_R";
    return n;
}

// ARKit names whose defining action no actuator of the rig performs (docs/model.md 6.5): left
// out whatever their lips do, since a fit would make only a side effect of the shape.
struct NoActuator {
    std::string_view prefix, why;
};
constexpr std::array<NoActuator, 5> kNoActuator = {{
    {"eye", "the rig has no eyelids and no eye rotation (AU 5, 7; docs/model.md 6.5)"},
    {"cheekSquint", "the rig has no orbicularis oculi, the cheek raiser (AU 6)"},
    {"cheekPuff", "the rig has no buccinator and no cheek volume to inflate"},
    {"jawForward", "the rig's jaw only turns about its hinge (docs/model.md 4)"},
    {"tongue", "the rig has no tongue"},
}};

// The dimension of a target with the largest |value|, as "name value mm".
std::string worst(const fit::ShapeTarget& t) {
    double best = -1;
    std::string out;
    for (int i = 0; i < kLipDimCount; ++i)
        if (const auto& v = t.lips.mm[static_cast<std::size_t>(i)]; v && std::abs(*v) > best) {
            best = std::abs(*v);
            out = std::string(kLipDimNames[static_cast<std::size_t>(i)]) + " " + fixed(*v, 2) + " mm";
        }
    for (int i = 0; i < kBrowDimCount; ++i)
        if (const auto& v = t.brows.mm[static_cast<std::size_t>(i)]; v && std::abs(*v) > best) {
            best = std::abs(*v);
            out = std::string(kBrowDimNames[static_cast<std::size_t>(i)]) + " " + fixed(*v, 2) + " mm";
        }
    return out;
}

}  // namespace

ArkitSource read_arkit_source(const std::filesystem::path& rig_path, const std::filesystem::path& shapes_dir) {
    ArkitSource s{rig::load_rigged_face(rig_path), {}};
    s.scans = read_scan_set(shapes_dir, s.face);
    add_combined_pairs(s.scans, s.face.mesh.positions);
    return s;
}

double ArkitShape::residual_mm() const { return fit.usable ? fit.max_residual_mm() : fit.max_rest_residual_mm(); }

std::vector<library::MorphEntry> ArkitShapes::made() const {
    std::vector<library::MorphEntry> out;
    for (const auto& s : shapes)
        if (s.made) out.push_back({s.name, s.contractions, {}, {}});
    return out;
}

std::vector<const ArkitShape*> ArkitShapes::left_out() const {
    std::vector<const ArkitShape*> out;
    for (const auto& s : shapes)
        if (!s.made) out.push_back(&s);
    return out;
}

std::string ArkitShapes::json() const {
    nlohmann::ordered_json made_list = nlohmann::ordered_json::array(), left = nlohmann::ordered_json::array();
    for (const auto& s : shapes) {
        nlohmann::ordered_json e = {{"name", s.name}};
        if (!s.scan.empty()) {
            e["scan"] = s.scan;
            e["residual_mm"] = s.residual_mm();
            e["rest_residual_mm"] = s.fit.max_rest_residual_mm();
        }
        if (s.made) {
            made_list.push_back(e);
        } else {
            e["reason"] = s.reason;
            left.push_back(e);
        }
    }
    const nlohmann::ordered_json j = {{"tolerance_mm", tolerance_mm},
                                      {"relative_tolerance", relative_tolerance},
                                      {"made", made_list},
                                      {"left_out", left}};
    jsonio::check_utf8(j, "ARKit shapes");  // the scans' paths
    return j.dump();
}

ArkitShapes make_arkit_shapes(const rig::RiggedFace& face, const ArkitSource& source, const ArkitOptions& options) {
    options.fit.validate();
    if (!std::isfinite(options.tolerance_mm) || options.tolerance_mm <= 0)
        throw InvalidInput("ARKit shapes: tolerance " + general(options.tolerance_mm) + " mm: expected > 0");
    if (!std::isfinite(options.relative_tolerance) || options.relative_tolerance < 0 || options.relative_tolerance >= 1)
        throw InvalidInput("ARKit shapes: relative tolerance " + general(options.relative_tolerance) +
                           ": expected 0 <= r < 1");
    const auto& src = source.face;
    const auto& src_rest = src.mesh.positions;
    const LipDimensions src_neutral = rig::measure_lips(src.rig, src_rest, src_rest);
    const LipDimensions here_neutral = rig::measure_lips(face.rig, face.mesh.positions, face.mesh.positions);
    const double scale = face.rig.face_scale_mm / src.rig.face_scale_mm;
    const rig::Deformer deformer(face.rig, face.mesh);
    const fit::ShapeTarget rest = fit::measure_shape(deformer, Activations{});

    ArkitShapes out;
    out.tolerance_mm = options.tolerance_mm;
    out.relative_tolerance = options.relative_tolerance;
    for (const auto name : library::kArkitNames) {
        ArkitShape s;
        s.name = std::string(name);
        if (const auto* no = std::find_if(kNoActuator.begin(), kNoActuator.end(),
                                          [&](const NoActuator& n) { return name.starts_with(n.prefix); });
            no != kNoActuator.end()) {
            s.reason = "no muscle acts on it: " + std::string(no->why);
            out.shapes.push_back(std::move(s));
            continue;
        }
        const ScanShape* scan = source.scans.find(std::string(name));
        if (!scan) scan = source.scans.find(scan_name(name));
        if (!scan) {
            s.reason = "no scan named " + scan_name(name) + " in " + source.scans.dir.string();
            out.shapes.push_back(std::move(s));
            continue;
        }
        s.scan = scan->name;
        // Transfer (docs/model.md 0.3): X = X0_here + s_here * (X_scan - X0_scan) / s_scan.
        const LipDimensions lips = rig::measure_lips(src.rig, scan->positions, src_rest);
        const BrowDimensions brows = rig::measure_brows(src.rig, scan->positions, src_rest);
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto d = static_cast<LipDim>(i);
            if (!lips[d]) continue;
            const double x0 = lip_dim_is_relative(d) ? 0.0 : *src_neutral[d];
            const double h0 = lip_dim_is_relative(d) ? 0.0 : *here_neutral[d];
            s.target_mm.lips[d] = h0 + scale * (*lips[d] - x0);
        }
        for (int i = 0; i < kBrowDimCount; ++i) {
            const auto d = static_cast<BrowDim>(i);
            if (brows[d] && rest.brows[d]) s.target_mm.brows[d] = scale * *brows[d];
        }
        // What the rest face leaves: a scan that moves nothing measured by more than the
        // tolerance is nothing the muscles could be shown to make.
        for (int i = 0; i < kLipDimCount; ++i) {
            const auto d = static_cast<LipDim>(i);
            if (s.target_mm.lips[d]) s.fit.rest_residual.lips[d] = *rest.lips[d] - *s.target_mm.lips[d];
        }
        for (int i = 0; i < kBrowDimCount; ++i) {
            const auto d = static_cast<BrowDim>(i);
            if (s.target_mm.brows[d]) s.fit.rest_residual.brows[d] = *rest.brows[d] - *s.target_mm.brows[d];
        }
        const double motion = s.fit.max_rest_residual_mm();
        s.allowed_mm = std::max(options.tolerance_mm, options.relative_tolerance * motion);
        if (motion <= options.tolerance_mm) {
            s.reason = "the scan moves no lip, brow or nose dimension by more than " + fixed(options.tolerance_mm, 2) +
                       " mm (largest: " + worst(s.fit.rest_residual) + "): no muscle of the rig makes what it does";
            out.shapes.push_back(std::move(s));
            continue;
        }
        Activations a;
        s.fit = fit::fit_shape(deformer, s.target_mm, options.fit, a);
        if (!s.fit.usable) {
            s.reason = "the fit failed: " + s.fit.message;
        } else if (s.fit.max_residual_mm() > s.allowed_mm) {
            s.reason = "the muscles leave " + worst(s.fit.residual) + " off (allowed " + fixed(s.allowed_mm, 2) +
                       " mm of the scan's " + fixed(motion, 2) + " mm motion)";
        } else {
            s.made = true;
            s.contractions = a;
        }
        out.shapes.push_back(std::move(s));
    }
    return out;
}

}  // namespace oris::author
