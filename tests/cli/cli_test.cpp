// The oris program end to end: --help everywhere, exit codes (0 ok, 1 failure, 2 usage),
// --json summaries, error messages that name the file and field, outputs left intact on failure.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "support/run_oris.h"

namespace {

namespace fs = std::filesystem;

using oris::test::Run;

fs::path work() {
    static const fs::path p = oris::test::scratch_dir("oris_cli_test");
    return p;
}

Run oris(const std::string& args) { return oris::test::run_oris(args, work()); }

const std::string kSamples = ORIS_SAMPLES_DIR;
const std::string kMpMesh = kSamples + "/mediapipe/canonical_face_model_open_mouth.obj";
const std::string kMpLm = kSamples + "/mediapipe/landmarks.json";

std::string rig_path() {
    static const std::string p = [] {
        const std::string out = (work() / "mp.rig.json").string();
        const auto r = oris("rig place --mesh " + kMpMesh + " --landmarks " + kMpLm + " -o " + out);
        EXPECT_EQ(r.code, 0) << r.err;
        return out;
    }();
    return p;
}

TEST(Cli, EverySubcommandHasHelp) {
    for (const char* sub : {"", "rig", "rig place", "pose", "measure", "demo"}) {
        SCOPED_TRACE(sub);
        const auto r = oris(std::string(sub) + " --help");
        EXPECT_EQ(r.code, 0) << r.err;
        EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
    }
}

// File names and options that are not UTF-8 (Latin-1 bytes, valid in a Linux file name). The
// --json summary holds the output's path with U+FFFD for the byte (it was std::terminate, exit 134,
// after the rig had been written); a rig whose mesh path JSON cannot hold is refused naming
// mesh.path, writing nothing; --id is checked as the option is parsed (exit 2).
TEST(Cli, NamesThatAreNotUtf8) {
    const std::string out = (work() / "r\xff.rig.json").string();
    const auto json = oris("--json rig place --mesh " + kMpMesh + " --landmarks " + kMpLm + " -o " + out);
    ASSERT_EQ(json.code, 0) << json.err;
    EXPECT_TRUE(fs::exists(out)) << "the rig is written under the name given";
    const auto doc = nlohmann::json::parse(json.out, nullptr, false);
    ASSERT_FALSE(doc.is_discarded()) << json.out;
    EXPECT_EQ(doc["ok"], true);
    EXPECT_NE(doc["rig"].get<std::string>().find("r\xef\xbf\xbd.rig.json"), std::string::npos) << json.out;

    const auto id = oris("rig place --mesh " + kMpMesh + " --landmarks " + kMpLm + " -o " +
                         (work() / "id.rig.json").string() + " --id a\xff");
    EXPECT_EQ(id.code, 2);
    EXPECT_NE(id.err.find("--id"), std::string::npos) << id.err;
    EXPECT_NE(id.err.find("'a\\xFF' is not UTF-8 text"), std::string::npos) << id.err;
    EXPECT_FALSE(fs::exists(work() / "id.rig.json"));

    const fs::path mesh = work() / "Jos\xe9.obj";
    fs::copy_file(kMpMesh, mesh, fs::copy_options::overwrite_existing);
    const fs::path rig = work() / "latin1.rig.json";
    for (const std::string flag : {"", "--json "}) {
        const auto r = oris(flag + "rig place --mesh " + mesh.string() + " --landmarks " + kMpLm + " -o " + rig.string());
        EXPECT_EQ(r.code, 1) << r.err;
        EXPECT_NE(r.err.find(rig.string() + ": mesh.path: 'Jos\\xE9.obj' is not UTF-8 text"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(rig));
        if (!flag.empty()) {
            const auto e = nlohmann::json::parse(r.out, nullptr, false);
            ASSERT_FALSE(e.is_discarded()) << r.out;
            EXPECT_EQ(e["ok"], false);
        }
    }
}

TEST(Cli, UsageErrorsExitWith2) {
    EXPECT_EQ(oris("").code, 2);
    EXPECT_EQ(oris("no-such-command").code, 2);
    EXPECT_EQ(oris("pose --rig").code, 2);
    EXPECT_EQ(oris("rig place --mesh " + kMpMesh).code, 2);  // --landmarks, -o missing
    EXPECT_EQ(oris("pose --rig " + rig_path() + " -o x.png --width 3").code, 2);
}

TEST(Cli, RigPlaceWritesARigAndReportsJson) {
    const std::string out = (work() / "json.rig.json").string();
    const auto r = oris("rig place --mesh " + kMpMesh + " --landmarks " + kMpLm + " -o " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["ok"].get<bool>());
    EXPECT_EQ(j["rig"], out);
    EXPECT_GT(j["face_scale_mm"].get<double>(), 80.0);
    EXPECT_TRUE(fs::exists(out));
}

TEST(Cli, PoseWritesMeshesInTheInputUnitAndOrder) {
    const std::string obj = (work() / "posed.obj").string();
    const auto r = oris("pose --rig " + rig_path() + " --set jaw=0.5,orbicularis_oris=0.3 -o " + obj + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["lips"]["mm"]["openness_mm"].get<double>(), 5.0);
    // Same vertex count as the input, in centimetres: the first vertex (not on the jaw) unchanged.
    std::ifstream in(obj);
    std::string line;
    int vertices = 0;
    double x = 0, y = 0, z = 0;
    while (std::getline(in, line))
        if (line.rfind("v ", 0) == 0) {
            if (vertices == 1) std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z);
            ++vertices;
        }
    EXPECT_EQ(vertices, 468);
    EXPECT_NEAR(y, -1.126865, 1e-5);  // input vertex 1: v 0.000000 -1.126865 7.475604 (cm)
    const std::string ply = (work() / "posed.ply").string();
    EXPECT_EQ(oris("pose --rig " + rig_path() + " --set risorius_l=1 -o " + ply).code, 0);
}

TEST(Cli, PoseRendersImagesInEveryView) {
    for (const char* view : {"front", "profile", "three-quarter"}) {
        const std::string png = (work() / (std::string("pose_") + view + ".png")).string();
        const auto r = oris("pose --rig " + rig_path() + " --set zygomatic_major_l=1 --view " + view +
                            " --show-muscles --width 320 --height 240 -o " + png);
        ASSERT_EQ(r.code, 0) << r.err;
        std::ifstream f(png, std::ios::binary);
        std::array<unsigned char, 8> sig{};
        f.read(reinterpret_cast<char*>(sig.data()), 8);
        EXPECT_EQ(sig[1], 'P');
        EXPECT_EQ(sig[2], 'N');
        EXPECT_EQ(sig[3], 'G');
    }
}

// --set names the eyelid, cheek and tongue channels too; a still draws the teeth, gums, tongue
// and eyes unless --no-parts.
TEST(Cli, PoseSetsTheEyeAndTongueChannelsAndDrawsTheMouthParts) {
    auto bytes = [](const std::string& path) {
        std::ifstream f(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(f), {});
    };
    const std::string with = (work() / "pose_parts.png").string(), without = (work() / "pose_no_parts.png").string(),
                      shut = (work() / "pose_shut.png").string();
    const std::string set = " --set jaw=0.6,tongue_low=1 --width 160 --height 120 -o ";
    ASSERT_EQ(oris("pose --rig " + rig_path() + set + with).code, 0);
    ASSERT_EQ(oris("pose --rig " + rig_path() + set + without + " --no-parts").code, 0);
    ASSERT_EQ(oris("pose --rig " + rig_path() + " --set jaw=0.6,tongue_low=1,blink_l=1,blink_r=1 --width 160 --height 120 -o " + shut).code, 0);
    EXPECT_NE(bytes(with), bytes(without)) << "the teeth and tongue are drawn";
    EXPECT_NE(bytes(with), bytes(shut)) << "the lids close";
    const auto r = oris("pose --rig " + rig_path() + " --set blink_l=2 -o " + with);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("blink_l=2 is out of range [-0.3, 1]"), std::string::npos) << r.err;
}

TEST(Cli, PosesAVisemeWithAnEmotionFromALibrary) {
    // The paper's Figure 6: oris pose --library L --viseme ah --emotion happiness:0.7.
    const std::string lib = kSamples + "/mediapipe/starter_library.json";
    const std::string png = (work() / "fig6.png").string();
    const auto r = oris("pose --rig " + rig_path() + " --library " + lib + " --viseme ah --emotion happiness:0.7 -o " +
                        png + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["contractions"]["jaw"].get<double>(), 0.3);               // ah opens
    EXPECT_GT(j["contractions"]["zygomatic_major_l"].get<double>(), 0.3);  // happiness smiles
    EXPECT_TRUE(fs::exists(png));
    EXPECT_EQ(oris("pose --rig " + rig_path() + " --viseme ah -o " + png).code, 1);  // needs --library
}

TEST(Cli, MeasurePrintsAllLipDimensions) {
    const auto r = oris("measure --rig " + rig_path() + " --set orbicularis_oris=1 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    for (const char* k : {"width_mm", "openness_mm", "outer_height_mm", "upper_raise_mm", "lower_drop_mm",
                          "corner_raise_r_mm", "corner_raise_l_mm", "protrusion_mm"})
        EXPECT_TRUE(j["lips"]["mm"].contains(k)) << k;
    EXPECT_GT(j["lips"]["mm"]["protrusion_mm"].get<double>(), 1.0);
    EXPECT_LT(j["lips"]["normalised"]["width"].get<double>(), 0.0);
}

TEST(Cli, BadInputFailsWith1AndNamesTheProblem) {
    struct Case {
        std::string args, expect;
    };
    const fs::path bad_rig = work() / "bad.rig.json";
    std::ofstream(bad_rig) << R"({"format": "oris-rig", "version": 1})";
    const fs::path bad_mesh = work() / "bad.obj";
    std::ofstream(bad_mesh) << "v 0 0 0\nv 1 0\nf 1 2 3\n";
    const std::vector<Case> cases = {
        {"pose --rig " + rig_path() + " --set zygomatic_majr=0.5 -o " + (work() / "x.obj").string(), "zygomatic_majr"},
        {"pose --rig " + rig_path() + " --set jaw=1.7 -o " + (work() / "x.obj").string(), "out of range"},
        {"pose --rig " + rig_path() + " --set jaw=abc -o " + (work() / "x.obj").string(), "not a number"},
        {"pose --rig " + rig_path() + " -o " + (work() / "x.gif").string(), "x.gif"},
        {"pose --rig " + rig_path() + " --view top -o " + (work() / "x.png").string(), "top"},
        {"measure --rig " + bad_rig.string(), "bad.rig.json: id"},
        {"rig place --mesh " + bad_mesh.string() + " --landmarks " + kMpLm + " -o " + (work() / "y.json").string(), "bad.obj:2"},
        {"rig place --mesh " + kMpMesh + " --landmarks " + kMpLm + " --unit parsec -o " + (work() / "y.json").string(), "parsec"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.args);
        const auto r = oris(c.args);
        EXPECT_EQ(r.code, 1) << r.err;
        EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(work() / "x.obj"));
    EXPECT_FALSE(fs::exists(work() / "y.json"));
    // --json failures are machine-readable too.
    const auto r = oris("measure --rig " + bad_rig.string() + " --json");
    EXPECT_EQ(r.code, 1);
    EXPECT_FALSE(nlohmann::json::parse(r.out)["ok"].get<bool>());
}

TEST(Cli, AFailedWriteLeavesTheExistingFileAlone) {
    const std::string out = (work() / "keep.obj").string();
    ASSERT_EQ(oris("pose --rig " + rig_path() + " -o " + out).code, 0);
    const auto before = fs::file_size(out);
    EXPECT_EQ(oris("pose --rig " + rig_path() + " --set jaw=9 -o " + out).code, 1);
    EXPECT_EQ(fs::file_size(out), before);
}

TEST(Cli, DemoPlacesPosesAndRendersEveryBundledFace) {
    const fs::path out = work() / "demo";
    const auto r = oris("demo --size 128 -o " + out.string() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["faces"].size(), 3u);  // issue 15: the ICT face too
    for (const char* face : {"mediapipe", "makehuman", "ict"}) {
        EXPECT_TRUE(fs::exists(out / face / "rig.json")) << face;
        EXPECT_TRUE(fs::exists(out / face / "muscles_contact_sheet.png")) << face;
        EXPECT_TRUE(fs::exists(out / face / "muscle_jaw.png")) << face;
        EXPECT_TRUE(fs::exists(out / face / "neutral_profile.png")) << face;
    }
}

}  // namespace

namespace {

std::string file_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

// The map and the reduce through the program: `oris capture --targets` per clip, `oris pool` of
// the pools equals `oris pool` of the clips; `oris build` warns about a bad clip by name, builds
// the others and prints the coverage table.
TEST(Cli, PoolOfPoolsEqualsPoolOfClipsAndBuildWarnsAboutBadClips) {
    const std::string grid = kSamples + "/grid/";
    const std::vector<std::string> clips = {"s1_bbas3a", "s1_lwwf7s", "s1_swav1a"};
    for (const auto& c : clips) {
        const auto r = oris("capture " + grid + c + ".mpg --transcript " + grid + c + ".align -q -o " +
                            (work() / (c + ".tsv")).string() + " --targets " + (work() / (c + ".targets.json")).string());
        ASSERT_EQ(r.code, 0) << r.err;
    }
    auto t = [&](const std::string& name) { return (work() / name).string(); };
    ASSERT_EQ(oris("pool " + t("s1_bbas3a.targets.json") + " " + t("s1_lwwf7s.targets.json") + " " +
                   t("s1_swav1a.targets.json") + " -o " + t("all.json")).code, 0);
    ASSERT_EQ(oris("pool " + t("s1_swav1a.targets.json") + " " + t("s1_bbas3a.targets.json") + " -o " + t("part.json")).code, 0);
    const auto r = oris("pool " + t("part.json") + " " + t("s1_lwwf7s.targets.json") + " -o " + t("halves.json") + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["clips"], 3);
    EXPECT_EQ(file_text(work() / "all.json"), file_text(work() / "halves.json"));
    // a clip pooled twice is refused, naming it
    const auto twice = oris("pool " + t("all.json") + " " + t("s1_lwwf7s.targets.json") + " -o " + t("x.json"));
    EXPECT_EQ(twice.code, 1);
    EXPECT_NE(twice.err.find("s1_lwwf7s"), std::string::npos) << twice.err;

    {
        std::ofstream img(work() / "grey.pgm", std::ios::binary);
        img << "P5\n64 48\n255\n" << std::string(64 * 48, '\x80');
    }
    std::ofstream(work() / "clips.tsv") << grid << "s1_bbas3a.mpg\t" << grid << "s1_bbas3a.align\n"
                                        << t("grey.pgm") << "\t-\tbin blue\n";
    const auto b = oris("build --rig " + kSamples + "/makehuman/rig.json --manifest " + t("clips.tsv") + " -o " +
                        t("lib.json") + " --jobs 2");
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_NE(b.out.find("warning: " + t("grey.pgm")), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("1 of 2 clips used"), std::string::npos) << b.out;
    EXPECT_NE(b.out.find("coverage"), std::string::npos) << b.out;
    const auto lib = nlohmann::json::parse(file_text(work() / "lib.json"));
    EXPECT_EQ(lib["build"]["clips"].size(), 2u);
    EXPECT_EQ(lib["build"]["coverage"].size(), 56u);
}

}  // namespace

// ---- oris eval scans / oris rig calibrate (issue 11) ---------------------------------------

namespace {

const std::string kIctRig = kSamples + "/ict/rig.json";
const std::string kIctShapes = kSamples + "/ict/shapes";

TEST(CliScans, EvalScansReportsEveryCoreShapeAndMuscleAsJson) {
    const auto r = oris("eval scans --rig " + kIctRig + " --shapes " + kIctShapes + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["core"], 7);
    int core = 0;
    for (const auto& s : j["shapes"]) {
        if (!s["core"].get<bool>()) continue;
        ++core;
        ASSERT_TRUE(s["fitted"].get<bool>()) << s["name"];
        for (const auto& [k, v] : s["residual_mm"].items()) EXPECT_TRUE(v.is_number()) << s["name"] << " " << k;
    }
    EXPECT_EQ(core, 7);
    EXPECT_EQ(j["muscles"].size(), 11u);
}

TEST(CliScans, CalibrateRefusesAnUnknownMuscleAndAnotherTopology) {
    const fs::path map = work() / "bad_map.json";
    std::ofstream(map) << R"({"format": "oris-shape-map", "version": 1, "shapes": {"jawOpen": {"jawbone": 1}}})";
    auto r = oris("rig calibrate --rig " + kIctRig + " --shapes " + kIctShapes + " --map " + map.string() + " -o " +
                  (work() / "cal.rig.json").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("'jawbone' is not a muscle"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(work() / "cal.rig.json"));
    // The MediaPipe rig against the ICT shapes: a different mesh.
    r = oris("rig calibrate --rig " + rig_path() + " --shapes " + kIctShapes + " --map arkit -o " +
             (work() / "cal.rig.json").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("topology differs"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(work() / "cal.rig.json"));
}

}  // namespace
