// oris fit / refit / validate end to end: exit codes (0 ok, 1 failure, 2 usage, 3 validation
// failed), --json summaries, outputs that read back, errors that name the file and field.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fit/activation_track_io.h"
#include "fit_support.h"
#include "support/run_oris.h"
#include "rig/track_io.h"
#include "synthetic_track.h"

namespace oris::fit {
namespace {

namespace fs = std::filesystem;

struct Run : oris::test::Run {
    nlohmann::json json() const { return nlohmann::json::parse(out); }
};

fs::path work() {
    static const fs::path p = oris::test::scratch_dir("oris_fit_cli_test");
    return p;
}

Run oris(const std::string& args) { return Run{oris::test::run_oris(args, work())}; }

const std::string kSamples = ORIS_SAMPLES_DIR;
std::string data(const std::string& name) {
    return std::string(ORIS_TEST_DATA_DIR) + "/fit/" + name;
}

//! Rigs placed by the current code (the bundled rig.json files may predate it).
std::string rig(const std::string& face) {
    static std::map<std::string, std::string> cache;
    auto& p = cache[face];
    if (p.empty()) {
        p = (work() / (face + ".rig.json")).string();
        const std::string d = kSamples + "/" + face + "/";
        const std::string args =
            face == "mediapipe"
                ? "--mesh " + d + "canonical_face_model_open_mouth.obj --unit cm --landmarks " + d +
                      "landmarks.json"
                : "--mesh " + d + "makehuman_head_y5.9.obj --unit dm --landmarks " + d +
                      "landmarks.json --lip-line " + d + "lip_contact_ring_vertices_head.txt";
        const auto r = oris("rig place " + args + " --id " + face + " -o " + p);
        EXPECT_EQ(r.code, 0) << r.err;
    }
    return p;
}

//! A library of the face made in-process from seeded random speech contractions (with targets):
//! written by `oris refit` of the face onto itself from a targets-less file is circular, so the
//! library is written as JSON here in the documented format.
std::string random_library(const std::string& face) {
    const auto path = (work() / (face + ".random_library.json")).string();
    const auto& m = test::model(face);
    std::mt19937 rng(77);
    nlohmann::ordered_json visemes = nlohmann::ordered_json::object();
    for (const char* code :
         {"_",  "iy", "ih", "ey", "eh", "ae", "aa", "ay", "aw", "ah", "ao", "ow", "oy", "uh",
          "uw", "rr", "yu", "ax", "ix", "ir", "er", "ar", "or", "ur", "w",  "y",  "r",  "ll",
          "hx", "rx", "lx", "m",  "n",  "nx", "el", "dz", "en", "f",  "v",  "th", "dh", "s",
          "z",  "sh", "zh", "p",  "b",  "t",  "d",  "k",  "g",  "dx", "tx", "q",  "ch", "jh"}) {
        std::array<double, kParamCount> c{};
        do c = test::random_speech(m, rng, true, 0.0, 0.5);
        while (*lip_dimensions(m, c)[LipDim::Openness] < 0);
        nlohmann::ordered_json con = nlohmann::ordered_json::object(),
                               mm = nlohmann::ordered_json::object(),
                               nn = nlohmann::ordered_json::object();
        for (int i = 0; i < kParamCount; ++i)
            con[std::string(kActuatorNames[static_cast<std::size_t>(i)])] =
                c[static_cast<std::size_t>(i)];
        const auto d = lip_dimensions(m, c);
        const auto dn = normalise(d, m);
        for (int i = 0; i < kLipDimCount; ++i) {
            mm[std::string(kLipDimNames[static_cast<std::size_t>(i)])] =
                *d.mm[static_cast<std::size_t>(i)];
            nn[std::string(kLipDimNames[static_cast<std::size_t>(i)])] =
                *dn.mm[static_cast<std::size_t>(i)];
        }
        visemes[code] = {{"contractions", con}, {"targets", {{"mm", mm}, {"normalised", nn}}}};
    }
    nlohmann::ordered_json emotions = nlohmann::ordered_json::object();
    for (const char* e : {"sadness", "fear", "contempt", "surprise", "happiness", "anger"})
        emotions[e] = {{"contractions", {{"frontalis_inner_l", 0.5}, {"frontalis_inner_r", 0.5}}}};
    nlohmann::ordered_json lib = {{"format", "oris-viseme-library"},
                                  {"version", 1},
                                  {"rig", {{"id", face}, {"face_scale_mm", m.face_scale_mm}}},
                                  {"visemes", visemes},
                                  {"emotions", emotions}};
    std::ofstream(path) << lib.dump(1);
    return path;
}

TEST(FitCli, EveryCommandHasHelp) {
    for (const char* c : {"fit", "refit", "validate"}) {
        const auto r = oris(std::string(c) + " --help");
        EXPECT_EQ(r.code, 0) << c;
        EXPECT_NE(r.out.find("--rig"), std::string::npos) << c;
    }
}

TEST(FitCli, UsageErrorsExitTwo) {
    EXPECT_EQ(oris("fit --rig " + rig("mediapipe") + " -o x.json").code,
              2);  // neither --track nor --targets
    EXPECT_EQ(oris("fit --rig " + rig("mediapipe") + " --targets " + data("targets_ok.json") +
                   " --track " + data("targets_ok.json") + " -o x.json")
                  .code,
              2);
    EXPECT_EQ(oris("refit --library " + data("targets_ok.json")).code, 2);
    EXPECT_EQ(oris("validate --rig " + rig("mediapipe")).code, 2);
}

TEST(FitCli, TargetsBecomeALibrary) {
    const auto out = (work() / "fitted_library.json").string();
    const auto r = oris("fit --rig " + rig("mediapipe") + " --targets " + data("targets_ok.json") +
                        " -o " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = r.json();
    EXPECT_EQ(j["fitted"], 3);
    EXPECT_EQ(j["uncovered"].size(), 53u);
    EXPECT_EQ(j["uncovered_from"], "rest");
    std::ifstream in(out);
    const auto lib = nlohmann::json::parse(in);
    EXPECT_EQ(lib["format"], "oris-viseme-library");
    EXPECT_EQ(lib["visemes"]["uw"]["provenance"]["method"], "fit");
    EXPECT_EQ(lib["visemes"]["aa"]["provenance"]["frames"], nlohmann::json({12, 40, 77}));
    EXPECT_TRUE(lib["visemes"]["uw"]["contractions"].contains(
        "orbicularis_oris"));  // rounded: the sphincter
    // Validated on their own rig with fit's budget, exactly the entries fit listed out of reach
    // fail (the hand-written targets are not all reachable on this face).
    const auto v = oris("validate --library " + out + " --rig " + rig("mediapipe") +
                        " --tolerance-mm 0.500001 --json");
    EXPECT_EQ(v.code, j["out_of_reach"].empty() ? 0 : 3) << v.out << v.err;
    EXPECT_EQ(v.json()["failed"], j["out_of_reach"].size());
    EXPECT_EQ(v.json()["checked"], 3);
}

TEST(FitCli, FitNeutralReportsThePostureAndShiftAndIsForTargetsOnly) {
    const auto out = (work() / "fitted_neutral.json").string();
    const auto r = oris("fit --rig " + rig("mediapipe") + " --targets " + data("targets_ok.json") +
                        " --fit-neutral -o " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = r.json();
    ASSERT_TRUE(j.contains("neutral")) << r.out;
    EXPECT_GE(j["neutral"]["rounds"].get<int>(), 1);
    EXPECT_TRUE(j["neutral"]["contractions"].is_object());
    for (const char* d : {"width_mm", "openness_mm", "protrusion_upper_mm"}) {
        ASSERT_TRUE(j["neutral"]["offset_mm"].contains(d)) << d;
    }
    EXPECT_TRUE(j["neutral"]["offset_mm"]["protrusion_upper_mm"].is_null());  // no target observes it
    EXPECT_TRUE(j["neutral"]["offset_mm"]["width_mm"].is_number());
    // The neutral is solved to lower the visemes' residuals, never to raise them.
    EXPECT_LE(j["max_residual_mm"].get<double>(),
              j["neutral"]["worst_residual_at_rest_mm"].get<double>() + 1e-9);
    const auto plain = oris("fit --rig " + rig("mediapipe") + " --targets " + data("targets_ok.json") +
                            " -o " + (work() / "fitted_plain.json").string() + " --json");
    ASSERT_EQ(plain.code, 0) << plain.err;
    EXPECT_FALSE(plain.json().contains("neutral"));
    EXPECT_NEAR(plain.json()["max_residual_mm"].get<double>(),
                j["neutral"]["worst_residual_at_rest_mm"].get<double>(), 1e-6);
    const auto t = oris("fit --rig " + rig("mediapipe") + " --track " + data("targets_ok.json") +
                        " --fit-neutral -o x.json");
    EXPECT_EQ(t.code, 2);
    EXPECT_NE(t.err.find("--fit-neutral"), std::string::npos) << t.err;
}

TEST(FitCli, UncoveredVisemesComeFromTheBaseLibrary) {
    const auto base = random_library("mediapipe");
    const auto out = (work() / "fitted_on_base.json").string();
    const auto r = oris("fit --rig " + rig("mediapipe") + " --targets " + data("targets_ok.json") +
                        " --base " + base + " -o " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.json()["uncovered_from"], base);
    std::ifstream a(out), b(base);
    const auto got = nlohmann::json::parse(a), want = nlohmann::json::parse(b);
    for (const char* code : {"iy", "p", "sh"}) {  // not in targets_ok.json: carried over
        for (auto it = want["visemes"][code]["contractions"].begin();
             it != want["visemes"][code]["contractions"].end();
             ++it)
            EXPECT_NEAR(got["visemes"][code]["contractions"][it.key()].get<double>(),
                        it.value().get<double>(),
                        1e-12)
                << code << " " << it.key();
    }
    EXPECT_EQ(got["visemes"]["aa"]["provenance"]["method"], "fit");  // covered: fitted
}

TEST(FitCli, BrokenTargetsNameTheField) {
    const auto r =
        oris("fit --rig " + rig("mediapipe") + " --targets " + data("targets_negative_width.json") +
             " -o " + (work() / "never.json").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("targets.iy.mm.width"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(work() / "never.json"));
    const auto u = oris("fit --rig " + rig("mediapipe") + " --targets " +
                        data("targets_unknown_dim.json") + " -o x.json");
    EXPECT_EQ(u.code, 1);
    EXPECT_NE(u.err.find("widht: unknown lip dimension"), std::string::npos) << u.err;
}

TEST(FitCli, TrackBecomesActivations) {
    const auto s = test::synthetic_track(test::model("mediapipe"), 30, 4, 9);
    const auto track = (work() / "track.json").string();
    write_lip_track(track, s.track);
    const auto out = (work() / "activations.json").string();
    const auto r =
        oris("fit --rig " + rig("mediapipe") + " --track " + track + " -o " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = r.json();
    EXPECT_EQ(j["frames"], 30);
    EXPECT_EQ(j["skipped"], 3);  // frames 8, 17, 26
    const auto back = read_activation_track(out);
    ASSERT_EQ(back.frames.size(), 30u);
    EXPECT_FALSE(back.frames[8].fitted);
    EXPECT_TRUE(back.frames[9].fitted);
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("NaN"), std::string::npos);
}

TEST(FitCli, TrackFromAnotherVideoSizeFails) {
    auto s = test::synthetic_track(test::model("mediapipe"), 5, 4);
    s.track.width = 200;
    s.track.height = 150;
    const auto track = (work() / "small_track.json").string();
    write_lip_track(track, s.track);
    const auto r = oris("fit --rig " + rig("mediapipe") + " --track " + track + " -o " +
                        (work() / "a.json").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("200x150"), std::string::npos) << r.err;
}

TEST(FitCli, RefitOntoTheOtherFaceAndValidate) {
    const auto lib = random_library("mediapipe");
    const auto out = (work() / "refit_makehuman.json").string();
    const auto r =
        oris("refit --library " + lib + " --rig " + rig("makehuman") + " -o " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = r.json();
    EXPECT_EQ(j["refitted"], 56);  // the emotions have no targets: carried over
    EXPECT_EQ(j["carried_over"].size(), 6u);
    const double tol = j["tolerance_mm"];
    EXPECT_GE(tol, 1.0);
    // validate with the same budget agrees with refit's out-of-reach list.
    const auto v = oris("validate --library " + out + " --rig " + rig("makehuman") +
                        " --tolerance-mm " + std::to_string(tol + 1e-6) + " --json");
    EXPECT_EQ(v.code, j["out_of_reach"].empty() ? 0 : 3) << v.out;
    const auto vj = v.json();
    EXPECT_EQ(vj["checked"], 56);
    EXPECT_EQ(vj["failed"], j["out_of_reach"].size());
    EXPECT_EQ(vj["unchecked"], 6);
}

TEST(FitCli, ValidateFailsWithExitThreeAndWritesTheReport) {
    const auto lib = random_library("mediapipe");
    const auto html = (work() / "report.html").string();
    // Validated on the other face without a refit, the contractions cannot reproduce the targets.
    const auto r = oris("validate --library " + lib + " --rig " + rig("makehuman") +
                        " --tolerance-mm 0.05 --report " + html +
                        " --image-width 96 --image-height 72 --json");
    EXPECT_EQ(r.code, 3) << r.err;
    const auto j = r.json();
    EXPECT_FALSE(j["all_pass"]);
    EXPECT_GT(j["failed"], 0);
    // Worst first.
    double prev = 1e9;
    for (const auto& e : j["entries"]) {
        if (!e["checked"]) continue;
        EXPECT_LE(e["worst_residual_mm"].get<double>(), prev);
        prev = e["worst_residual_mm"];
    }
    std::ifstream in(html);
    const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(page.find("<svg"), std::string::npos);
    EXPECT_NE(page.find("data:image/png;base64,iVBOR"), std::string::npos);  // embedded PNGs
    EXPECT_EQ(page.find("src=\"http"), std::string::npos);                   // self-contained
    // On its own face the library passes.
    EXPECT_EQ(
        oris("validate --library " + lib + " --rig " + rig("mediapipe") + " --tolerance-mm 0.05")
            .code,
        0);
}

}  // namespace
}  // namespace oris::fit
