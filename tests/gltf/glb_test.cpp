// glTF export read back with tinygltf: every morph target at weight 1 equals `oris pose` of its
// entry (library::posture on the rig's Deformer) within 1e-4 mm, on both bundled faces; names,
// vertex order, normals, regions, sparse targets, the jaw joint, and an animation's samplers.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "author/arkit.h"
#include "gltf/glb.h"
#include "library/morph_targets.h"
#include "library/posture.h"
#include "library/eyes.h"
#include "library/starter.h"
#include "library/tongue.h"
#include "speech/transcript.h"
#include "library/viseme_library.h"
#include "gltf_support.h"
#include "rig/deform.h"
#include "rig/eyelids.h"
#include "rig/mouth_parts.h"
#include "rig/rig_io.h"
#include "rig/vocab/errors.h"
#include "support/run_oris.h"

namespace {

namespace fs = std::filesystem;
using namespace oris;

//! The issue's round-trip tolerance: target at weight 1 against the posed mesh.
constexpr double kRoundTripTolMm = 1e-4;
//! Unit normals in float.
constexpr double kUnitTol = 1e-5;

fs::path work() {
    static const fs::path p = test::scratch_dir("oris_glb_test");
    return p;
}

struct Face {
    std::string name;
    rig::RiggedFace face;
    library::VisemeLibrary lib;
};

const std::vector<Face>& faces() {
    static const std::vector<Face> f = [] {
        std::vector<Face> out;
        for (const char* name : {"makehuman", "mediapipe"}) {
            const fs::path dir = fs::path(ORIS_SAMPLES_DIR) / name;
            out.push_back({name, rig::load_rigged_face(dir / "rig.json"), library::read_library(dir / "starter_library.json")});
        }
        return out;
    }();
    return f;
}

gltf::GlbRequest all_targets(const Face& f, bool muscles) {
    gltf::GlbRequest r;
    r.targets = library::named_entries(library::NameSet::All, f.lib, f.face.rig);
    if (muscles) {
        for (auto& e : library::muscle_entries(f.face.rig)) r.targets.push_back(e);
        for (auto& e : library::channel_entries()) r.targets.push_back(e);
        r.jaw_joint = true;
    }
    return r;
}

// The face of a target as `oris pose` poses it: the muscles, then the eyelid and cheek channels.
std::vector<glm::dvec3> posed_entry(const rig::Deformer& deformer, const rig::Eyelids& lids,
                                    const library::MorphEntry& e) {
    auto posed = deformer.pose(e.contractions);
    rig::pose_eyelids(lids, e.eyes, posed);
    return posed;
}

// The largest |rest + target delta - posed entry| over every target, vertex and coordinate (mm).
double worst_target_error(const tinygltf::Model& model, const Face& f, const gltf::GlbRequest& request) {
    const auto& prim = model.meshes[0].primitives.at(0);
    const auto rest = test::read_floats(model, prim.attributes.at("POSITION"));
    const rig::Deformer deformer(f.face.rig, f.face.mesh);
    const auto lids = rig::make_eyelids(f.face.rig, f.face.mesh.positions, request.parts);
    const std::size_t n = f.face.mesh.positions.size();
    double worst = 0;
    for (std::size_t t = 0; t < request.targets.size(); ++t) {
        const auto delta = test::read_floats(model, prim.targets[t].at("POSITION"));
        const auto posed = posed_entry(deformer, lids, request.targets[t]);
        for (std::size_t v = 0; v < n; ++v)
            for (int k = 0; k < 3; ++k) {
                const double mm = 1000.0 * (static_cast<double>(rest[3 * v + k]) + static_cast<double>(delta[3 * v + k]));
                worst = std::max(worst, std::abs(mm - posed[v][k]));
            }
    }
    return worst;
}

TEST(GlbTest, EveryTargetAtWeightOneIsThePosedEntry) {
    for (const auto& f : faces()) {
        SCOPED_TRACE(f.name);
        const auto request = all_targets(f, true);
        const fs::path out = work() / (f.name + "_all.glb");
        const auto report = gltf::write_glb(out, f.face, request);
        const auto model = test::load_glb(out.string());
        ASSERT_EQ(model.meshes.size(), 1u);
        const auto names = test::target_names(model);
        ASSERT_EQ(names.size(), request.targets.size());
        ASSERT_EQ(names.size(), 56u + 6u + 15u + 26u + 5u + 4u);
        EXPECT_EQ(names.front(), "_");
        EXPECT_EQ(names[56], "sadness");
        EXPECT_EQ(names[62], "viseme_sil");
        EXPECT_EQ(names[76], "viseme_U");
        EXPECT_EQ(names[77 + 25], "mentalis_r");
        EXPECT_EQ(names[77 + 26], "blink_l");
        EXPECT_EQ(names[77 + 26 + 4], "lip_tuck");
        EXPECT_EQ(names.back(), "tongue_low");
        EXPECT_GT(report.sparse_targets, 0u);

        const auto& prim = model.meshes[0].primitives.at(0);
        const auto rest = test::read_floats(model, prim.attributes.at("POSITION"));
        const auto normals = test::read_floats(model, prim.attributes.at("NORMAL"));
        const std::size_t n = f.face.mesh.positions.size();
        ASSERT_EQ(rest.size(), 3 * n);
        // vertex order kept, metres
        for (std::size_t v = 0; v < n; ++v) {
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(1000.0 * rest[3 * v + k], f.face.mesh.positions[v][k], kRoundTripTolMm) << "vertex " << v;
            const double len = std::hypot(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
            ASSERT_NEAR(len, 1.0, kUnitTol);
        }
        // every primitive shares the attributes and carries every target
        for (const auto& p : model.meshes[0].primitives) {
            EXPECT_EQ(p.attributes.at("POSITION"), prim.attributes.at("POSITION"));
            EXPECT_EQ(p.targets.size(), names.size());
        }
        EXPECT_GE(model.meshes[0].primitives.size(), 2u);  // skin and lip at least
        const double worst = worst_target_error(model, f, request);
        EXPECT_LT(worst, kRoundTripTolMm);
        RecordProperty(f.name + "_worst_mm", std::to_string(worst));
    }
}

TEST(GlbTest, ArkitTargetsAtWeightOneAreTheirFittedPoses) {
    const auto source = author::read_arkit_source(fs::path(ORIS_SAMPLES_DIR) / "ict" / "rig.json",
                                                  fs::path(ORIS_SAMPLES_DIR) / "ict" / "shapes");
    for (const auto& f : faces()) {
        SCOPED_TRACE(f.name);
        const auto shapes = author::make_arkit_shapes(f.face, source);
        gltf::GlbRequest request;
        request.targets = shapes.made();
        ASSERT_FALSE(request.targets.empty());
        request.mesh_extras_json = R"({"arkit": )" + shapes.json() + "}";
        const fs::path out = work() / (f.name + "_arkit.glb");
        (void)gltf::write_glb(out, f.face, request);
        const auto model = test::load_glb(out.string());
        const auto names = test::target_names(model);
        ASSERT_EQ(names.size(), request.targets.size());
        for (std::size_t t = 0; t < names.size(); ++t) {
            EXPECT_EQ(names[t], request.targets[t].name);
            EXPECT_GE(library::arkit_index(names[t]), 0);
        }
        const double worst = worst_target_error(model, f, request);
        EXPECT_LT(worst, kRoundTripTolMm);
        RecordProperty(f.name + "_arkit_worst_mm", std::to_string(worst));
        std::printf("%s: %zu ARKit targets, worst vertex coordinate %.6f mm from the posed mesh\n", f.name.c_str(),
                    names.size(), worst);
        const auto& left = model.meshes[0].extras.Get("arkit").Get("left_out");
        EXPECT_EQ(static_cast<std::size_t>(left.ArrayLen()), shapes.left_out().size());
        // mesh.extras keeps targetNames beside it, and refuses a second one
        gltf::GlbRequest bad = request;
        bad.mesh_extras_json = R"({"targetNames": []})";
        EXPECT_THROW((void)gltf::write_glb(work() / "bad.glb", f.face, bad), InvalidInput);
    }
}

TEST(GlbTest, DectalkEntriesAreWhatOrisPosePoses) {
    // `oris pose --library L --viseme CODE` and `--emotion NAME` pose library::posture
    for (const auto& f : faces()) {
        const auto entries = library::dectalk_entries(f.lib, f.face.rig);
        ASSERT_EQ(entries.size(), 62u);
        for (int code = 0; code < library::kVisemeCount; ++code) {
            EXPECT_EQ(entries[static_cast<std::size_t>(code)].name, library::kVisemeCodes[static_cast<std::size_t>(code)]);
            const auto a = library::posture(f.lib, f.face.rig, code, {}, 1.0);
            for (int i = 0; i < kActuatorCount; ++i) EXPECT_EQ(entries[static_cast<std::size_t>(code)].contractions[i], a[i]);
        }
        const auto mood = library::parse_emotion("happiness");
        const auto a = library::posture(f.lib, f.face.rig, 0, mood, 1.0);
        for (int i = 0; i < kActuatorCount; ++i) EXPECT_EQ(entries[56 + 4].contractions[i], a[i]);
        // with the tongue posture of each viseme and the eye channels of each emotion
        EXPECT_EQ(entries[static_cast<std::size_t>(library::viseme_index("th"))].tongue, library::tongue_posture(library::viseme_index("th")));
        EXPECT_EQ(entries[56 + 4].eyes, library::emotion_eyes(4));
        // and the lip tuck of /f v/
        EXPECT_EQ(entries[static_cast<std::size_t>(library::viseme_index("f"))].eyes[rig::kLipTuck], 1.0);
        EXPECT_EQ(entries[static_cast<std::size_t>(library::viseme_index("p"))].eyes[rig::kLipTuck], 0.0);
        const auto oculus = library::oculus_entries(f.lib, f.face.rig);
        EXPECT_EQ(oculus[2].name, "viseme_FF");
        EXPECT_EQ(oculus[2].eyes[rig::kLipTuck], 1.0);
    }
}

// With the mouth parts: their own primitives carry every target, each the parts posed with the
// entry's contractions and tongue postures (the jaw turns the lower teeth and tongue); the eye
// and cheek channels move the face's lids and cheeks as rig::pose_eyelids does.
TEST(GlbTest, MouthPartsAndEyeChannelsAreTargetsLikeTheMuscles) {
    for (const auto& f : faces()) {
        SCOPED_TRACE(f.name);
        const auto parts = rig::place_mouth_parts(
            f.face.rig, f.face.mesh,
            rig::read_parts_asset(rig::bundled_parts_asset(ORIS_SAMPLES_DIR), rig::parse_unit("cm")));
        gltf::GlbRequest request;
        for (auto& e : library::dectalk_entries(f.lib, f.face.rig))
            if (e.name == "th" || e.name == "k" || e.name == "aa" || e.name == "surprise") request.targets.push_back(e);
        for (auto& e : library::channel_entries()) request.targets.push_back(e);
        request.parts = &parts;
        request.jaw_joint = true;
        const fs::path out = work() / (f.name + "_parts.glb");
        const auto report = gltf::write_glb(out, f.face, request);
        EXPECT_EQ(report.part_vertices, parts.rest.size());
        const auto model = test::load_glb(out.string());
        const auto& face_prim = model.meshes[0].primitives.at(0);
        const rig::Deformer deformer(f.face.rig, f.face.mesh);
        // the face: every target (the eye channels too) is the posed entry
        EXPECT_LT(worst_target_error(model, f, request), kRoundTripTolMm);
        // the parts: primitives over their own vertices, named by material
        std::set<std::string> materials;
        int part_position = -1;
        for (const auto& p : model.meshes[0].primitives) {
            ASSERT_EQ(p.targets.size(), request.targets.size());
            if (p.attributes.at("POSITION") == face_prim.attributes.at("POSITION")) continue;
            materials.insert(model.materials.at(static_cast<std::size_t>(p.material)).name);
            if (part_position >= 0) {
                EXPECT_EQ(p.attributes.at("POSITION"), part_position);
            }
            part_position = p.attributes.at("POSITION");
            EXPECT_TRUE(p.attributes.count("JOINTS_0"));
        }
        EXPECT_EQ(materials, (std::set<std::string>{"gum", "iris", "sclera", "teeth", "tongue"}));
        ASSERT_GE(part_position, 0);
        const auto rest = test::read_floats(model, part_position);
        ASSERT_EQ(rest.size(), 3 * parts.rest.size());
        const auto& prim = *std::find_if(model.meshes[0].primitives.begin(), model.meshes[0].primitives.end(),
                                         [&](const auto& p) { return p.attributes.at("POSITION") == part_position; });
        double worst = 0, tongue_moved = 0;
        for (std::size_t t = 0; t < request.targets.size(); ++t) {
            const auto& e = request.targets[t];
            const auto want = rig::pose_mouth_parts(parts, deformer, e.contractions, e.tongue);
            const auto delta = test::read_floats(model, prim.targets[t].at("POSITION"));
            for (std::size_t v = 0; v < parts.rest.size(); ++v)
                for (int k = 0; k < 3; ++k) {
                    const double mm = 1000.0 * (static_cast<double>(rest[3 * v + k]) + static_cast<double>(delta[3 * v + k]));
                    worst = std::max(worst, std::abs(mm - want[v][k]));
                    if (e.name.rfind("tongue_", 0) == 0) tongue_moved = std::max(tongue_moved, 1000.0 * std::abs(delta[3 * v + k]));
                }
        }
        EXPECT_LT(worst, kRoundTripTolMm);
        EXPECT_GT(tongue_moved, 1.0) << "the tongue postures move the tongue";
        // a blink closes the lid: the blink_l target moves the face by about the eye opening
        const auto names = test::target_names(model);
        const auto blink = std::find(names.begin(), names.end(), "blink_l") - names.begin();
        const auto d = test::read_floats(model, face_prim.targets.at(static_cast<std::size_t>(blink)).at("POSITION"));
        double most = 0;
        for (float x : d) most = std::max(most, 1000.0 * std::abs(static_cast<double>(x)));
        EXPECT_GT(most, 0.03 * f.face.rig.face_scale_mm) << "blink_l moves the lid";
        // the lip tuck draws the lower lip back: its target moves the face
        const auto tuck = std::find(names.begin(), names.end(), "lip_tuck") - names.begin();
        ASSERT_LT(static_cast<std::size_t>(tuck), names.size());
        const auto dt = test::read_floats(model, face_prim.targets.at(static_cast<std::size_t>(tuck)).at("POSITION"));
        double tucked = 0;
        for (float x : dt) tucked = std::max(tucked, 1000.0 * std::abs(static_cast<double>(x)));
        EXPECT_GT(tucked, 0.3) << "lip_tuck moves the lower lip";
    }
}

TEST(GlbTest, OculusVisemesAreTheirClassMeans) {
    const auto& f = faces().front();
    const auto entries = library::oculus_entries(f.lib, f.face.rig);
    ASSERT_EQ(entries.size(), 15u);
    // viseme_PP: p b m
    const auto& pp = entries[1];
    EXPECT_EQ(pp.name, "viseme_PP");
    for (int i = 0; i < kActuatorCount; ++i) {
        double mean = 0;
        for (const char* c : {"p", "b", "m"}) mean += f.lib.visemes[static_cast<std::size_t>(library::viseme_index(c))].contractions[i];
        const auto r = f.face.rig.clamp(i);
        EXPECT_NEAR(pp.contractions[i], std::clamp(mean / 3, r[0], r[1]), 1e-12);
    }
}

std::vector<unsigned char> read_joints(const tinygltf::Model& m) {
    const auto& a = m.accessors.at(static_cast<std::size_t>(m.meshes[0].primitives[0].attributes.at("JOINTS_0")));
    const unsigned char* d = test::view_data(m, a.bufferView, a.byteOffset);
    return {d, d + 4 * a.count};
}

TEST(GlbTest, JawJointSkinsTheJawWeights) {
    const auto& f = faces().front();
    const fs::path out = work() / "jaw.glb";
    gltf::GlbRequest request;
    request.targets = library::muscle_entries(f.face.rig);
    request.jaw_joint = true;
    gltf::write_glb(out, f.face, request);
    const auto model = test::load_glb(out.string());
    ASSERT_EQ(model.skins.size(), 1u);
    ASSERT_EQ(model.skins[0].joints.size(), 2u);
    const auto& jaw = model.nodes.at(static_cast<std::size_t>(model.skins[0].joints[1]));
    EXPECT_EQ(jaw.name, "jaw");
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(jaw.translation.at(static_cast<std::size_t>(k)) * 1000, f.face.rig.jaw.pivot[k], 1e-9);
    const auto w = test::read_floats(model, model.meshes[0].primitives[0].attributes.at("WEIGHTS_0"));
    const auto j = read_joints(model);
    // the weight of joint 1 (the jaw) at vertex v
    auto jaw_weight = [&](std::size_t v) {
        double sum = 0;
        for (std::size_t c = 0; c < 4; ++c)
            if (j[4 * v + c] == 1) sum += w[4 * v + c];
        return sum;
    };
    const auto& rig = f.face.rig;
    for (std::size_t k = 0; k < rig.jaw.weight_vertices.size(); ++k) {
        const auto v = static_cast<std::size_t>(rig.jaw.weight_vertices[k]);
        EXPECT_NEAR(jaw_weight(v), std::clamp(rig.jaw.weight_values[k], 0.0, 1.0), 1e-6);
        EXPECT_NEAR(w[4 * v] + w[4 * v + 1], 1.0, 1e-6);
    }
}

TEST(GlbTest, AnimationSamplersHaveOneKeyPerFrame) {
    const auto& f = faces().front();
    gltf::GlbRequest request;
    request.targets = library::muscle_entries(f.face.rig);
    request.jaw_joint = true;
    gltf::Animation anim;
    anim.fps = 25;
    const std::size_t frames = 37;
    for (std::size_t i = 0; i < frames; ++i) {
        anim.weights.push_back(std::vector<double>(request.targets.size(), static_cast<double>(i) / frames));
        anim.jaw.push_back(0.5 * static_cast<double>(i) / frames);
    }
    request.animation = anim;
    const fs::path out = work() / "anim.glb";
    gltf::write_glb(out, f.face, request);
    const auto model = test::load_glb(out.string());
    ASSERT_EQ(model.animations.size(), 1u);
    const auto& a = model.animations[0];
    ASSERT_EQ(a.channels.size(), 2u);
    for (const auto& s : a.samplers) {
        const auto times = test::read_floats(model, s.input);
        ASSERT_EQ(times.size(), frames);
        for (std::size_t i = 0; i < frames; ++i) EXPECT_NEAR(times[i], static_cast<double>(i) / anim.fps, 1e-6);
    }
    const auto weights = test::read_floats(model, a.samplers[0].output);
    EXPECT_EQ(weights.size(), frames * request.targets.size());
    EXPECT_NEAR(weights[5 * request.targets.size() + 3], 5.0 / frames, 1e-6);
    const auto rot = test::read_floats(model, a.samplers[1].output);
    ASSERT_EQ(rot.size(), 4 * frames);
    const double half = 0.5 * 36.0 / frames * f.face.rig.jaw.max_angle_deg * M_PI / 180 / 2;
    EXPECT_NEAR(rot[4 * 36 + 3], std::cos(half), 1e-6);

    gltf::GlbRequest bad = request;
    bad.animation->weights[3].pop_back();
    EXPECT_THROW(gltf::write_glb(work() / "bad.glb", f.face, bad), InvalidInput);
}

}  // namespace

namespace {

// What a glTF viewer shows for a frame of an animation .glb: morph targets summed, then linear
// blend skinning with the jaw joint turned by c_jaw * max angle about its axis through the pivot.
std::vector<glm::dvec3> skinned_frame(const rig::Deformer& d, const Activations& clamped) {
    const auto& rig = d.rig();
    std::vector<glm::dvec3> p = d.rest();
    for (int id = 1; id < kActuatorCount; ++id) {
        const auto& b = d.basis(id);
        for (std::size_t k = 0; k < b.vertex.size(); ++k) p[static_cast<std::size_t>(b.vertex[k])] += clamped[id] * b.displacement[k];
    }
    const double phi = clamped[kJawId] * rig.jaw.max_angle_deg * M_PI / 180;
    const glm::dvec3 axis = glm::normalize(rig.jaw.axis);
    for (std::size_t k = 0; k < rig.jaw.weight_vertices.size(); ++k) {
        auto& v = p[static_cast<std::size_t>(rig.jaw.weight_vertices[k])];
        const double w = std::clamp(rig.jaw.weight_values[k], 0.0, 1.0);
        const glm::dvec3 r = v - rig.jaw.pivot;
        const glm::dvec3 rot = r * std::cos(phi) + glm::cross(axis, r) * std::sin(phi) + axis * (glm::dot(axis, r) * (1 - std::cos(phi)));
        v = rig.jaw.pivot + (1 - w) * r + w * rot;
    }
    return p;
}

}  // namespace

// The animation's jaw is a joint (glTF skins blend linearly), oris turns each vertex by its own
// weighted angle: the two differ where the jaw weight is between 0 and 1. The figure is measured
// here (README "glTF export") and bounded so that it cannot grow unnoticed.
TEST(GlbTest, AnimatedJawJointStaysCloseToThePose) {
    constexpr double kJawJointBoundMm = 1.0;  // measured 0.87 and 0.93 mm on 2026-12-22 (README)
    for (const auto& f : faces()) {
        const rig::Deformer d(f.face.rig, f.face.mesh);
        const auto timeline = speech::read_transcript(std::string(ORIS_TEST_DATA_DIR) + "/speech/hello.lab", {});
        library::AnimateOptions o;
        o.limits = library::rig_limits(f.face.rig);
        double worst = 0;
        for (const auto& frame : library::animate(timeline, f.lib, {}, o)) {
            const Activations c = d.clamped(frame.contractions);
            const auto want = d.pose(c), got = skinned_frame(d, c);
            for (std::size_t v = 0; v < want.size(); ++v) worst = std::max(worst, glm::length(want[v] - got[v]));
        }
        std::printf("%s: animated glb vs oris pose, worst vertex %.4f mm\n", f.name.c_str(), worst);
        RecordProperty(f.name + "_jaw_joint_worst_mm", std::to_string(worst));
        EXPECT_LT(worst, kJawJointBoundMm) << f.name;
    }
}
