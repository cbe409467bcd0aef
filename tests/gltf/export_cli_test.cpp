// `oris export`, `oris animate|say -o speech.glb`, `--curves-format` and `oris view` end to end:
// every file the Khronos glTF Validator passes with no errors and no warnings (web/validate.mjs
// through node), the animation's samplers against the frames the command reports, the audio
// beside, Rhubarb cues read back by oris's own reader, and the page in headless Chromium: two
// screenshots at two times differ in the mouth, no console errors.

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "gltf_support.h"
#include "library/morph_targets.h"
#include "produce/curves_formats.h"
#include "speech/transcript.h"
#include "support/run_oris.h"

namespace {

namespace fs = std::filesystem;
using oris::test::Run;

//! Mean absolute difference (0-255, over RGB) the mouth box must show between the two times.
constexpr double kMouthChangeMin = 2.0;
//! The screenshots' window and the viewer's side panel (gltf/viewer.h), pixels.
constexpr int kWindowWidth = 800, kWindowHeight = 600, kSidePanel = 250;

fs::path work() {
    static const fs::path p = oris::test::scratch_dir("oris_export_cli_test");
    return p;
}
Run sh(const std::string& c) { return oris::test::run_shell(c, work()); }
Run oris(const std::string& args) { return sh(std::string(ORIS_BINARY) + " " + args); }
bool have(const std::string& program) { return sh("command -v " + program + " >/dev/null").code == 0; }

const std::string kSamples = ORIS_SAMPLES_DIR;
const std::string kWeb = ORIS_WEB_DIR;
const std::string kTranscripts = std::string(ORIS_TEST_DATA_DIR) + "/speech/";

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// Runs the validator on the files; fails the test with its report unless all are clean.
void expect_valid(const std::vector<fs::path>& files) {
    if (!have("node")) GTEST_SKIP() << "node is not installed: the glTF Validator cannot run";
    std::string cmd = "node " + q(fs::path(kWeb) / "validate.mjs");
    for (const auto& f : files) {
        cmd += ' ';
        cmd += q(f);
    }
    const auto r = sh(cmd);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    std::istringstream lines(r.out);
    std::size_t n = 0;
    for (std::string line; std::getline(lines, line); ++n) {
        const auto j = nlohmann::json::parse(line);
        EXPECT_EQ(j["errors"], 0) << line;
        EXPECT_EQ(j["warnings"], 0) << line;
    }
    EXPECT_EQ(n, files.size());
}

TEST(ExportCliTest, EveryExportPassesTheValidator) {
    std::vector<fs::path> files;
    for (const char* face : {"makehuman", "mediapipe"})
        for (const char* names : {"dectalk", "oculus", "arkit", "all"})
            for (bool muscles : {false, true}) {
                const fs::path out = work() / (std::string(face) + "_" + names + (muscles ? "_muscles" : "") + ".glb");
                const auto r = oris("export --rig " + kSamples + "/" + face + "/rig.json --library " + kSamples + "/" +
                                    face + "/starter_library.json --names " + names + (muscles ? " --muscles" : "") +
                                    " -o " + q(out) + " --json");
                ASSERT_EQ(r.code, 0) << r.err;
                const auto j = nlohmann::json::parse(r.out);
                const std::string set = names;
                const bool arkit = set == "arkit" || set == "all";
                ASSERT_EQ(j.contains("arkit"), arkit);
                const int made = arkit ? static_cast<int>(j["arkit"]["made"].size()) : 0;
                if (arkit) {
                    EXPECT_GT(made, 0);
                }
                const int expected = (set == "dectalk" ? 62 : set == "oculus" ? 15 : set == "all" ? 77 : 0) +
                                     made + (muscles ? 26 + 5 + 4 : 0);  // muscles, eye and cheek channels and the lip tuck, tongue
                EXPECT_EQ(j["targets"], expected);
                files.push_back(out);
            }
    expect_valid(files);
}

TEST(ExportCliTest, ArkitNamesLeftOutAreReportedAndInTheFile) {
    const fs::path out = work() / "arkit_only.glb";
    const auto r = oris("export --rig " + kSamples + "/makehuman/rig.json --names arkit -o " + q(out) + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& left = j["arkit"]["left_out"];
    EXPECT_EQ(j["arkit"]["made"].size() + left.size(), oris::library::kArkitNames.size());
    std::vector<std::string> left_names;
    for (const auto& e : left) {
        EXPECT_FALSE(e["reason"].get<std::string>().empty());
        left_names.push_back(e["name"]);
    }
    EXPECT_NE(std::find(left_names.begin(), left_names.end(), "eyeBlinkLeft"), left_names.end());
    // the file names the made ones as its targets and lists the left-out ones in mesh.extras.arkit
    const auto model = oris::test::load_glb(out.string());
    const auto names = oris::test::target_names(model);
    ASSERT_EQ(names.size(), j["arkit"]["made"].size());
    for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(names[i], j["arkit"]["made"][i]["name"]);
    const auto& extras = model.meshes.at(0).extras.Get("arkit");
    ASSERT_TRUE(extras.IsObject());
    const auto& file_left = extras.Get("left_out");
    ASSERT_EQ(file_left.ArrayLen(), left.size());
    for (std::size_t i = 0; i < left.size(); ++i)
        EXPECT_EQ(file_left.Get(static_cast<int>(i)).Get("name").Get<std::string>(), left_names[i]);
    // the text report says so too
    const auto t = oris("export --rig " + kSamples + "/makehuman/rig.json --names arkit -o " + q(out));
    EXPECT_NE(t.out.find("left out eyeBlinkLeft: "), std::string::npos) << t.out;
}

TEST(ExportCliTest, BadNamesAndOutputsAreRefused) {
    auto r = oris("export --rig " + kSamples + "/makehuman/rig.json --names visemes -o x.glb");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("--names: 'visemes'"), std::string::npos) << r.err;
    r = oris("export --rig " + kSamples + "/makehuman/rig.json -o x.gltf");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(".glb"), std::string::npos) << r.err;
}

TEST(ExportCliTest, AnimationHasOneKeyPerFrameAndItsAudioBeside) {
    const fs::path glb = work() / "hello.glb";
    fs::remove(work() / "hello.wav");
    const auto r = oris("animate --rig " + kSamples + "/makehuman/rig.json --library " + kSamples +
                        "/makehuman/starter_library.json --transcript " + kTranscripts + "hello.lab --fps 25 -o " + q(glb) +
                        " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const std::size_t frames = j["frames"];
    const auto model = oris::test::load_glb(glb.string());
    ASSERT_EQ(model.animations.size(), 1u);
    const auto& anim = model.animations[0];
    ASSERT_EQ(anim.channels.size(), 2u);  // weights, jaw rotation
    const auto names = oris::test::target_names(model);
    EXPECT_EQ(names.size(), 62u + 26u + 5u + 4u);  // named, muscles, eye, cheek and lip-tuck channels, tongue
    const std::size_t tip_up = static_cast<std::size_t>(
        std::find(names.begin(), names.end(), "tongue_tip_up") - names.begin());
    ASSERT_LT(tip_up, names.size());
    double most_tip_up = 0;
    for (const auto& c : anim.channels) {
        const auto& s = anim.samplers.at(static_cast<std::size_t>(c.sampler));
        const auto times = oris::test::read_floats(model, s.input);
        ASSERT_EQ(times.size(), frames);
        for (std::size_t i = 0; i < frames; ++i) EXPECT_NEAR(times[i], static_cast<double>(i) / 25.0, 1e-6);
        const auto out = oris::test::read_floats(model, s.output);
        if (c.target_path == "weights") {
            EXPECT_EQ(out.size(), frames * names.size());
            for (float w : out) {
                EXPECT_GE(w, 0.0f);
                EXPECT_LE(w, 1.0f);
            }
            for (std::size_t i = 0; i < frames; ++i) most_tip_up = std::max(most_tip_up, double(out[i * names.size() + tip_up]));
        } else {
            EXPECT_EQ(c.target_path, "rotation");
            EXPECT_EQ(out.size(), 4 * frames);
        }
    }
    EXPECT_GT(most_tip_up, 0.5) << "the tongue tip rises for /l/ and /d/ of hello";
    // the teeth, gums, tongue and eyes are in the file, with the same targets
    std::size_t part_primitives = 0;
    for (const auto& p : model.meshes[0].primitives) {
        const auto& m = model.materials.at(static_cast<std::size_t>(p.material)).name;
        if (m == "teeth" || m == "gum" || m == "tongue" || m == "sclera" || m == "iris") {
            ++part_primitives;
            EXPECT_EQ(p.targets.size(), names.size());
        }
    }
    EXPECT_EQ(part_primitives, 5u);
    EXPECT_FALSE(model.asset.extras.Has("audio"));  // animate without --audio: no audio
    expect_valid({glb});
}

TEST(ExportCliTest, SayWritesTheSpeechBesideTheGlb) {
    const fs::path glb = work() / "say.glb";
    const auto r = oris("say 'Hello there' -o " + q(glb) + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto model = oris::test::load_glb(glb.string());
    ASSERT_TRUE(model.asset.extras.Has("audio"));
    EXPECT_EQ(model.asset.extras.Get("audio").Get<std::string>(), "say.wav");
    EXPECT_TRUE(fs::exists(work() / "say.wav"));
    expect_valid({glb});
}

TEST(ExportCliTest, RhubarbCuesReadBackWithTheSameTimes) {
    const fs::path json = work() / "cues.json", tsv = work() / "cues.tsv";
    for (const auto& out : {json, tsv}) {
        const auto r = oris("animate --rig " + kSamples + "/makehuman/rig.json --library " + kSamples +
                            "/makehuman/starter_library.json --transcript " + kTranscripts + "hello.lab --curves " + q(out) +
                            " --curves-format rhubarb");
        ASSERT_EQ(r.code, 0) << r.err;
    }
    oris::speech::TranscriptOptions to;
    to.phone_set = oris::speech::PhoneSet::Dectalk;
    const auto timeline = oris::speech::read_transcript(kTranscripts + "hello.lab", {});
    const auto cues = oris::produce::rhubarb_cues(timeline);
    ASSERT_FALSE(cues.phones.empty());
    for (const auto& path : {json, tsv}) {
        to.format = path == json ? oris::speech::TranscriptFormat::RhubarbJson : oris::speech::TranscriptFormat::RhubarbTsv;
        const auto back = oris::speech::read_transcript(path, to);
        // the TSV ends with an X cue at the end of the last one; the JSON's last cue has its end
        std::size_t n = 0;
        for (const auto& p : back.phones) {
            if (p.end_s <= p.start_s && n == cues.phones.size()) continue;
            ASSERT_LT(n, cues.phones.size());
            EXPECT_NEAR(p.start_s, cues.phones[n].start_s, 1e-9) << path;
            EXPECT_NEAR(p.end_s, cues.phones[n].end_s, 1e-9) << path;
            EXPECT_EQ(oris::speech::rhubarb_shape(p.code), cues.phones[n].label[0]) << path;
            ++n;
        }
        EXPECT_EQ(n, cues.phones.size()) << path;
    }
    // Rhubarb's rules: times on the 10 ms grid, no two cues in a row with the same shape
    for (std::size_t i = 0; i < cues.phones.size(); ++i) {
        EXPECT_NEAR(cues.phones[i].start_s * 100, std::round(cues.phones[i].start_s * 100), 1e-9);
        if (i > 0) {
            EXPECT_NE(cues.phones[i].label, cues.phones[i - 1].label);
            EXPECT_EQ(cues.phones[i].start_s, cues.phones[i - 1].end_s);
        }
    }
}

// `oris animate` of hello.lab on MakeHuman writing --curves `csv` in `format` (and more options).
Run animate_curves(const std::string& format, const fs::path& csv) {
    return oris("animate --rig " + kSamples + "/makehuman/rig.json --library " + kSamples +
                "/makehuman/starter_library.json --transcript " + kTranscripts + "hello.lab --curves " + q(csv) +
                " --curves-format " + format);
}

TEST(ExportCliTest, OculusCurvesSumToOne) {
    const fs::path csv = work() / "oculus.csv";
    const auto r = animate_curves("oculus --json", csv);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::size_t frames = nlohmann::json::parse(r.out)["frames"];
    std::ifstream in(csv);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("time_s,viseme_sil,viseme_PP,", 0), 0u) << header;
    std::size_t rows = 0;
    double open = 0;
    for (std::string line; std::getline(in, line); ++rows) {
        std::stringstream s(line);
        std::string cell;
        std::getline(s, cell, ',');
        double sum = 0;
        for (int k = 0; std::getline(s, cell, ','); ++k) {
            const double w = std::stod(cell);
            EXPECT_GE(w, 0);
            sum += w;
            if (k == 10) open = std::max(open, w);  // viseme_aa
        }
        EXPECT_NEAR(sum, 1.0, 1e-5) << line;
    }
    EXPECT_EQ(rows, frames);
    EXPECT_GT(open, 0.5);  // "hello" has an open vowel? at least one vowel key is reached
}

TEST(ExportCliTest, ArkitCurvesAreLiveLinkFaceColumnsOfWeights) {
    const fs::path csv = work() / "arkit.csv";
    const auto r = animate_curves("arkit --json", csv);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const std::size_t frames = j["frames"];
    std::vector<bool> made(oris::library::kArkitNames.size(), false);
    for (const auto& e : j["arkit"]["made"]) made[static_cast<std::size_t>(oris::library::arkit_index(e["name"].get<std::string>()))] = true;
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
    ASSERT_EQ(header.size(), 2u + 52u + 9u);
    EXPECT_EQ(header[0], "Timecode");
    EXPECT_EQ(header[1], "BlendShapeCount");
    EXPECT_EQ(header[2], "EyeBlinkLeft");
    EXPECT_EQ(header[2 + 15], "JawRight");  // Live Link Face: JawRight before JawLeft
    EXPECT_EQ(header[2 + 17], "JawOpen");
    EXPECT_EQ(header[2 + 21], "MouthRight");
    EXPECT_EQ(header[2 + 51], "TongueOut");
    EXPECT_EQ(header[2 + 52], "HeadYaw");
    EXPECT_EQ(header.back(), "RightEyeRoll");
    const std::regex timecode(R"(\d\d:\d\d:\d\d:\d\d\.\d\d\d)");
    std::size_t rows = 0;
    double jaw = 0;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        for (std::stringstream ss(line); std::getline(ss, line, ',');) cells.push_back(line);
        ASSERT_EQ(cells.size(), header.size());
        EXPECT_TRUE(std::regex_match(cells[0], timecode)) << cells[0];
        EXPECT_EQ(cells[1], "61");
        for (std::size_t c = 0; c < 52; ++c) {
            const double w = std::stod(cells[2 + c]);
            ASSERT_TRUE(std::isfinite(w));
            EXPECT_GE(w, 0.0);
            EXPECT_LE(w, 1.0);
            if (!made[c]) {
                EXPECT_EQ(w, 0.0) << header[2 + c];  // a name not made is a 0 column
            }
        }
        jaw = std::max(jaw, std::stod(cells[2 + 17]));
        ++rows;
    }
    EXPECT_EQ(rows, frames);
    EXPECT_GT(jaw, 0.05);  // "hello" opens the jaw
    // the first row is frame 0 at 00:00:00:00.000
    const auto t = animate_curves("arkit", csv);
    EXPECT_NE(t.out.find("written as 0 columns"), std::string::npos) << t.out;
}

TEST(ExportCliTest, BlenderImportsTheShapeKeys) {
    if (!have("blender")) GTEST_SKIP() << "blender is not installed: the Blender import test is skipped";
    const fs::path glb = work() / "blender.glb";
    auto r = oris("export --rig " + kSamples + "/mediapipe/rig.json --names all -o " + q(glb));
    ASSERT_EQ(r.code, 0) << r.err;
    r = sh("blender -b --python " + q(fs::path(ORIS_TEST_SOURCE_DIR) / "blender_import.py") + " -- " + q(glb));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto at = r.out.find("ORIS ");
    ASSERT_NE(at, std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(r.out.substr(at + 5, r.out.find('\n', at) - at - 5));
    const auto model = oris::test::load_glb(glb.string());
    // every morph target arrives as a shape key of the same name, in order (the count grows with
    // the channels oris exports, so it is not pinned here)
    EXPECT_FALSE(j["shape_keys"].empty());
    EXPECT_EQ(j["shape_keys"].get<std::vector<std::string>>(), oris::test::target_names(model));
}

// Reads an RGB(A) PNG into 8-bit RGBA.
std::vector<unsigned char> read_png(const fs::path& path, int& w, int& h) {
    png_image img{};
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path.c_str())) return {};
    img.format = PNG_FORMAT_RGBA;
    std::vector<unsigned char> px(PNG_IMAGE_SIZE(img));
    if (!png_image_finish_read(&img, nullptr, px.data(), 0, nullptr)) return {};
    w = static_cast<int>(img.width);
    h = static_cast<int>(img.height);
    return px;
}

TEST(ExportCliTest, ViewerPlaysTheAnimationInChromium) {
    if (!have("chromium")) GTEST_SKIP() << "chromium is not installed (Debian: apt-get install chromium)";
    if (!fs::exists(fs::path(kWeb) / "node_modules" / "three")) GTEST_SKIP() << "three.js not installed: run web/install.sh";
    const fs::path glb = work() / "view.glb", html = work() / "view.html";
    auto r = oris("animate --rig " + kSamples + "/makehuman/rig.json --library " + kSamples +
                  "/makehuman/starter_library.json --transcript " + kTranscripts + "hello.lab -o " + q(glb));
    ASSERT_EQ(r.code, 0) << r.err;
    r = oris("view " + q(glb) + " -o " + q(html) + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["animated"], true);
    // the page fetches nothing: no http(s) URL is loaded
    std::ifstream page(html);
    const std::string text((std::istreambuf_iterator<char>(page)), {});
    EXPECT_EQ(text.find("src=\"http"), std::string::npos);
    EXPECT_EQ(text.find("import('http"), std::string::npos);

    auto chromium = [&](const std::string& what, const std::string& time, const std::string& profile) {
        return sh("chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
                  "--enable-unsafe-swiftshader --enable-logging=stderr --v=0 --user-data-dir=" +
                  q(work() / profile) + " --window-size=" + std::to_string(kWindowWidth) + "," + std::to_string(kWindowHeight) + " --virtual-time-budget=15000 " + what + " " +
                  q("file://" + html.string() + "#t=" + time));
    };
    // the page's own report: loaded, no console errors, where the mouth is
    const auto dom = chromium("--dump-dom", "0.3", "profile_dom");
    ASSERT_EQ(dom.code, 0) << dom.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(dom.out, m, std::regex("<body[^>]*data-status=\"([^\"]*)\"[^>]*>"))) << dom.out.substr(0, 2000);
    EXPECT_EQ(m[1], "ready");
    ASSERT_TRUE(std::regex_search(dom.out, m, std::regex("data-errors=\"([0-9]+)\"")));
    EXPECT_EQ(m[1], "0");
    // nothing logged on the console but Chromium's own WebGL performance notes (software GL)
    std::istringstream log(dom.err);
    for (std::string line; std::getline(log, line);)
        if (line.find(":CONSOLE") != std::string::npos) {
            EXPECT_NE(line.find("GL Driver Message"), std::string::npos) << line;
        }
    ASSERT_TRUE(std::regex_search(dom.out, m, std::regex("data-mouth=\"([-0-9.]+) ([-0-9.]+) ([-0-9.]+) ([-0-9.]+)\"")));
    // canvas: the 800 x 600 window less the side panel; the box is in canvas heights from its centre
    const double cx = (kWindowWidth - kSidePanel) / 2.0, cy = kWindowHeight / 2.0;
    const int x0 = static_cast<int>(cx + std::stod(m[1]) * kWindowHeight), y0 = static_cast<int>(cy + std::stod(m[2]) * kWindowHeight);
    const int x1 = static_cast<int>(cx + std::stod(m[3]) * kWindowHeight), y1 = static_cast<int>(cy + std::stod(m[4]) * kWindowHeight);
    ASSERT_LT(x0, x1);
    ASSERT_LT(y0, y1);

    // two times: silence at the start, the open vowel of "hello" later
    const fs::path a = work() / "shot_a.png", b = work() / "shot_b.png";
    ASSERT_EQ(chromium("--screenshot=" + q(a), "0.0", "profile_a").code, 0);
    ASSERT_EQ(chromium("--screenshot=" + q(b), "0.45", "profile_b").code, 0);
    int wa = 0, ha = 0, wb = 0, hb = 0;
    const auto pa = read_png(a, wa, ha), pb = read_png(b, wb, hb);
    ASSERT_FALSE(pa.empty());
    ASSERT_EQ(wa, wb);
    ASSERT_EQ(ha, hb);
    // the mouth box, grown by half its height downwards (the jaw opens)
    const int yb = std::min(ha - 1, y1 + (y1 - y0) / 2);
    double diff = 0, outside = 0;
    std::size_t n = 0, n_out = 0;
    for (int y = 0; y < ha; ++y)
        for (int x = 0; x < wa; ++x) {
            const std::size_t i = 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(wa) + static_cast<std::size_t>(x));
            double d = 0;
            for (int c = 0; c < 3; ++c) d += std::abs(int(pa[i + c]) - int(pb[i + c]));
            const bool mouth = x >= std::max(0, x0) && x <= std::min(wa - 1, x1) && y >= std::max(0, y0) && y <= yb;
            (mouth ? diff : outside) += d / 3;
            (mouth ? n : n_out) += 1;
        }
    ASSERT_GT(n, 0u);
    diff /= static_cast<double>(n);
    outside /= static_cast<double>(n_out);
    EXPECT_GT(diff, kMouthChangeMin);
    EXPECT_GT(diff, 4 * outside);  // the change is in the mouth, not everywhere
    RecordProperty("mouth_change", std::to_string(diff));
    RecordProperty("elsewhere_change", std::to_string(outside));
}

}  // namespace
