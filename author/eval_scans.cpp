// Example shapes of a face measured against its rig (docs/model.md 12.4).

#include "author/eval_scans.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "author/detail/face_entries.h"
#include "rig/measure.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/landmarks68.h"

namespace oris::author {
namespace {

// The stem of a mesh file name ("mouthSmile_L.obj.gz" -> "mouthSmile_L"), or "" if not a mesh.
std::string mesh_stem(const std::filesystem::path& p) {
    std::string name = p.filename().string();
    if (name.size() > 3 && name.ends_with(".gz")) name.resize(name.size() - 3);
    for (const char* ext : {".obj", ".ply", ".off", ".stl"}) {
        const std::string e(ext);
        if (name.size() > e.size() && name.ends_with(e)) return name.substr(0, name.size() - e.size());
    }
    return "";
}

bool starts_with_any(const std::string& name, const std::vector<std::string>& prefixes) {
    if (prefixes.empty()) return true;
    return std::any_of(prefixes.begin(), prefixes.end(),
                       [&](const std::string& p) { return name.starts_with(p); });
}

}  // namespace

const ScanShape* ScanSet::find(const std::string& name) const {
    for (const auto& s : shapes)
        if (s.name == name) return &s;
    return nullptr;
}

ScanSet read_scan_set(const std::filesystem::path& dir,
                      const rig::RiggedFace& face,
                      const std::vector<std::string>& names) {
    if (!std::filesystem::is_directory(dir)) throw IoError(dir.string() + ": not a folder of shapes");
    std::map<std::string, std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (!entry.is_regular_file()) continue;
        const std::string stem = mesh_stem(entry.path());
        if (stem.empty()) continue;
        if (files.count(stem))
            throw InvalidInput(entry.path().string() + ": a second file for shape '" + stem + "' (also " +
                               files[stem].filename().string() + ")");
        files[stem] = entry.path();
    }
    for (const auto& n : names)
        if (!files.count(n)) throw InvalidInput(dir.string() + ": no mesh file for shape '" + n + "'");
    ScanSet set;
    set.dir = dir;
    for (const auto& [stem, path] : files) {
        if (!names.empty() && std::find(names.begin(), names.end(), stem) == names.end()) continue;
        const rig::Mesh original = rig::read_mesh(path, face.rig.unit);
        if (original.vertex_count() != face.rig.original_vertex_count)
            throw InvalidInput(path.string() + ": topology differs from the rig's mesh: " +
                               std::to_string(original.vertex_count()) + " vertices, the rig's mesh has " +
                               std::to_string(face.rig.original_vertex_count));
        const rig::Mesh cut = rig::apply_lip_cut(original, face.rig);
        if (cut.faces != face.mesh.faces)
            throw InvalidInput(path.string() + ": topology differs from the rig's mesh: same " +
                               std::to_string(original.vertex_count()) +
                               " vertices but different faces (" + std::to_string(cut.face_count()) +
                               " faces, the rig's mesh has " + std::to_string(face.mesh.face_count()) + ")");
        set.shapes.push_back({stem, {stem}, cut.positions});
    }
    if (set.shapes.empty()) throw InvalidInput(dir.string() + ": no mesh files (.obj, .obj.gz, .ply, .off, .stl)");
    return set;
}

void add_combined_pairs(ScanSet& set, const std::vector<glm::dvec3>& rest) {
    std::vector<ScanShape> added;
    for (const auto& l : set.shapes) {
        if (!l.name.ends_with("_L") || l.parts.size() != 1) continue;
        const std::string base = l.name.substr(0, l.name.size() - 2);
        const ScanShape* r = set.find(base + "_R");
        if (!r || set.find(base)) continue;
        ScanShape c{base, {l.name, r->name}, rest};
        for (std::size_t v = 0; v < rest.size(); ++v)
            c.positions[v] = l.positions[v] + r->positions[v] - rest[v];
        added.push_back(std::move(c));
    }
    for (auto& a : added) set.shapes.push_back(std::move(a));
    std::sort(set.shapes.begin(), set.shapes.end(),
              [](const ScanShape& a, const ScanShape& b) { return a.name < b.name; });
}

const std::vector<MuscleMatch>& arkit_muscle_matches() {
    // Muscle -> the ARKit shape that is its action (FACS, docs/model.md 6.5 and 12.4).
    static const std::vector<MuscleMatch> table = {
        {"zygomatic_major", "mouthSmile"},          // AU 12
        {"levator_labii_alaeque_nasi", "noseSneer"},  // AU 9
        {"orbicularis_oris", "mouthPucker"},        // AU 18
        {"risorius", "mouthStretch"},               // AU 20
        {"triangularis", "mouthFrown"},             // AU 15
        {"depressor_labii", "mouthLowerDown"},      // AU 16
        {"levator_labii_superioris", "mouthUpperUp"},  // AU 10
        {"mentalis", "mouthShrugLower"},            // AU 17
        {"frontalis_inner", "browInnerUp"},         // AU 1
        {"frontalis_outer", "browOuterUp"},         // AU 2
        {"corrugator", "browDown"},                 // AU 4
    };
    return table;
}

ScanEvaluation evaluate_scans(const rig::RiggedFace& face, const ScanSet& set, const ScanEvalOptions& options) {
    options.fit.validate();
    const detail::FaceModel here(face);
    const auto& rest = face.mesh.positions;
    ScanEvaluation out;
    out.rig_id = face.rig.id;
    out.options = options;

    fit::FitOptions fo = options.fit;
    fo.reach_tolerance_mm = options.tolerance_mm;
    for (const auto& s : set.shapes) {
        if (!starts_with_any(s.name, options.fit_prefixes)) continue;
        ShapeEval e;
        e.name = s.name;
        e.combined = s.parts.size() > 1;
        e.core = std::find(options.core.begin(), options.core.end(), s.name) != options.core.end();
        e.scan_mm = rig::measure_lips(face.rig, s.positions, rest);
        fit::FitTarget target;
        target.mm = e.scan_mm;
        try {
            e.fit = fit::fit_pose(here.model, target, fo, e.contractions);
        } catch (const InvalidInput& why) {
            // A shape no lip target can describe (rolled lips put 51 below 57): reported, not fitted.
            e.fit.usable = false;
            e.fit.message = why.what();
        }
        e.pass = e.fit.usable && e.fit.max_residual_mm() <= options.tolerance_mm;
        if (e.core) {
            ++out.core_count;
            out.core_passed += e.pass;
        }
        out.shapes.push_back(std::move(e));
    }

    // Landmark motions: every landmark the rig has.
    std::vector<int> lmv;
    for (int k = 0; k < lm68::kCount; ++k)
        if (face.rig.landmarks.has(k)) lmv.push_back(face.rig.landmarks[k]);
    std::vector<glm::dvec3> posed;
    for (const auto& m : options.matches) {
        MuscleRatio r;
        r.muscle = m.muscle;
        r.shape = m.shape;
        r.actuators = match_actuators(m.muscle, "muscle table");
        const ScanShape* s = set.find(m.shape);
        if (!s) {
            out.missing.push_back(m.muscle + " (no shape '" + m.shape + "')");
            continue;
        }
        Activations a;
        for (int id : r.actuators) a[id] = face.rig.clamp(id)[1];
        here.deformer.pose(a, posed);
        std::vector<glm::dvec3> dm, ds;
        double largest = 0;
        for (int v : lmv) {
            const auto i = static_cast<std::size_t>(v);
            dm.push_back(posed[i] - rest[i]);
            ds.push_back(s->positions[i] - rest[i]);
            largest = std::max(largest, glm::length(ds.back()));
        }
        double mm2 = 0, ss2 = 0, ms = 0, all_m2 = 0, all_s2 = 0, all_ms = 0;
        for (std::size_t k = 0; k < dm.size(); ++k) {
            all_m2 += glm::dot(dm[k], dm[k]);
            all_s2 += glm::dot(ds[k], ds[k]);
            all_ms += glm::dot(dm[k], ds[k]);
            if (largest > 0 && glm::length(ds[k]) >= options.moved_fraction * largest) {
                ++r.landmarks;
                mm2 += glm::dot(dm[k], dm[k]);
                ss2 += glm::dot(ds[k], ds[k]);
                ms += glm::dot(dm[k], ds[k]);
            }
        }
        if (r.landmarks > 0) {
            r.muscle_rms_mm = std::sqrt(mm2 / r.landmarks);
            r.scan_rms_mm = std::sqrt(ss2 / r.landmarks);
            r.ratio = ss2 > 0 ? std::sqrt(mm2 / ss2) : 0;
            r.along = ss2 > 0 ? ms / ss2 : 0;
        }
        r.cosine = all_m2 > 0 && all_s2 > 0 ? all_ms / std::sqrt(all_m2 * all_s2) : 0;
        r.pass = r.ratio >= options.ratio_low && r.ratio <= options.ratio_high;
        out.muscles_passed += r.pass;
        out.muscles.push_back(std::move(r));
    }
    return out;
}

}  // namespace oris::author
