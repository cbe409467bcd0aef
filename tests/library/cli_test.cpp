// `oris library ...` and `oris animate` end to end: exit codes (0 ok, 1 failure, 2 usage), --json
// summaries, errors naming the file and line, and a playable MP4 with the right frames (ffprobe).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_oris.h"

namespace {

namespace fs = std::filesystem;

using oris::test::Run;

fs::path work() {
    static const fs::path p = oris::test::scratch_dir("oris_library_cli_test");
    return p;
}

Run sh(const std::string& cmd_line) { return oris::test::run_shell(cmd_line, work()); }

Run oris(const std::string& args) { return sh(std::string(ORIS_BINARY) + " " + args); }

const std::string kSamples = ORIS_SAMPLES_DIR;
const std::string kData = std::string(ORIS_TEST_DATA_DIR) + "/library/";
const std::string kTranscripts = std::string(ORIS_TEST_DATA_DIR) + "/speech/";
const std::string kRig = kSamples + "/makehuman/rig.json";
//! Stored targets against freshly measured ones: equal but for floating-point noise.
constexpr double kTargetTolMm = 1e-6;
const std::string kLib = kSamples + "/makehuman/starter_library.json";

// A 1 s 16 kHz mono tone, written here so the test needs no audio file.
std::string wav() {
    const fs::path p = work() / "tone.wav";
    if (fs::exists(p)) return p.string();
    const std::uint32_t rate = 16000, n = rate;
    std::ofstream f(p, std::ios::binary);
    auto u32 = [&](std::uint32_t v) { f.write(reinterpret_cast<const char*>(&v), 4); };
    auto u16 = [&](std::uint16_t v) { f.write(reinterpret_cast<const char*>(&v), 2); };
    f.write("RIFF", 4);
    u32(36 + n * 2);
    f.write("WAVEfmt ", 8);
    u32(16);
    u16(1);
    u16(1);
    u32(rate);
    u32(rate * 2);
    u16(2);
    u16(16);
    f.write("data", 4);
    u32(n * 2);
    for (std::uint32_t i = 0; i < n; ++i)
        u16(static_cast<std::uint16_t>(
            static_cast<std::int16_t>(8000 * std::sin(2 * 3.14159265 * 220 * i / rate))));
    return p.string();
}

TEST(LibraryCli, HelpAndUsageErrors) {
    for (const char* sub :
         {"library starter", "library check", "library pose", "library sheet", "animate"}) {
        const auto r = oris(std::string(sub) + " --help");
        EXPECT_EQ(r.code, 0) << sub;
        EXPECT_NE(r.out.find("--json"), std::string::npos) << sub;
    }
    EXPECT_EQ(oris("animate --rig " + kRig).code, 2);  // --library and --transcript missing
    EXPECT_EQ(oris("library starter -o x.json").code, 2);
}

TEST(LibraryCli, StarterAndCheck) {
    const std::string out = (work() / "starter.json").string();
    auto r = oris("library starter --rig " + kRig + " -o " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["visemes"], 56);
    EXPECT_EQ(j["failed_checks"], 0);
    // the bundled file is what the command writes: same contractions, same measured targets
    // (to within libm's last digits, which vary with the CPU's code path)
    std::ifstream a(out), b(kLib);
    const auto ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
    for (const char* group : {"visemes", "emotions"})
        for (auto it = ja[group].begin(); it != ja[group].end(); ++it) {
            const auto& other = jb[group][it.key()];
            EXPECT_EQ(it.value()["contractions"], other["contractions"])
                << it.key() << ": regenerate samples/makehuman/starter_library.json";
            for (auto d = it.value()["targets"]["mm"].begin();
                 d != it.value()["targets"]["mm"].end();
                 ++d)
                EXPECT_NEAR(d.value().get<double>(),
                            other["targets"]["mm"][d.key()].get<double>(),
                            kTargetTolMm)
                    << it.key() << "." << d.key() << ": regenerate the starter library";
        }
    r = oris("library check --strict --library " + out + " --rig " + kRig + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["visemes"]["p"]["pass"].get<bool>());
    EXPECT_EQ(j["visemes"]["p"]["requirement"], "closed");
}

TEST(LibraryCli, PoseAndSheets) {
    const std::string png = (work() / "ah_happy.png").string();
    auto r = oris("library pose --library " + kLib + " --rig " + kRig +
                  " --viseme ah --emotion happiness:0.7 -o " + png + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::file_size(png) > 1000);
    auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["contractions"]["zygomatic_major_l"].get<double>(), 0);
    EXPECT_GT(j["contractions"]["jaw"].get<double>(), 0);
    EXPECT_EQ(
        oris("library pose --library " + kLib + " --rig " + kRig + " --viseme zz -o " + png).code,
        1);
    for (const char* what : {"visemes", "emotions"}) {
        const std::string sheet = (work() / (std::string(what) + ".png")).string();
        r = oris("library sheet --what " + std::string(what) + " --size 96 --library " + kLib +
                 " --rig " + kRig + " -o " + sheet + " --json");
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(nlohmann::json::parse(r.out)["tiles"], std::string(what) == "visemes" ? 56 : 6);
    }
}

TEST(LibraryCli, AnimateWritesAPlayableMp4WithTheRightFrames) {
    const std::string mp4 = (work() / "grid.mp4").string(), csv = (work() / "grid.csv").string(),
                      plot = (work() / "grid.png").string();
    auto r = oris("animate --library " + kLib + " --rig " + kRig + " --transcript " + kTranscripts +
                  "bbaf2n.align --audio " + wav() +
                  " --emotion happiness:0.5 --fps 25 --mode coarticulate -o " + mp4 + " --curves " +
                  csv + " --plot " + plot + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["frames"], 60);  // GRID "bin blue at f two now", 2.4 s at 25 fps
    ASSERT_TRUE(j.contains("max_bilabial_openness_mm"));
    EXPECT_LT(j["max_bilabial_openness_mm"].get<double>(), 1.0);  // /b/ closes on this face
    // ffprobe decodes every frame: the file plays, with 60 frames over 2.4 s, and has the audio
    const auto probe =
        sh("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
           "stream=codec_name,nb_read_frames,duration -of json " +
           mp4);
    ASSERT_EQ(probe.code, 0) << probe.err;
    const auto p = nlohmann::json::parse(probe.out)["streams"][0];
    EXPECT_EQ(p["codec_name"], "h264");
    EXPECT_EQ(p["nb_read_frames"], "60");
    EXPECT_NEAR(std::stod(p["duration"].get<std::string>()), 2.4, 1e-6);
    const auto audio = sh(
        "ffprobe -v error -select_streams a:0 -show_entries stream=codec_name -of csv=p=0 " + mp4);
    EXPECT_EQ(audio.out.substr(0, 3), "aac");
    // curves: header then one row per frame, muscles then lip dimensions in mm
    std::ifstream c(csv);
    std::string header, line;
    std::getline(c, header);
    EXPECT_EQ(header.rfind("time_s,jaw,orbicularis_oris,", 0), 0u);
    EXPECT_NE(header.find(",width_mm,openness_mm,"), std::string::npos);
    int rows = 0;
    while (std::getline(c, line)) {
        ++rows;
        EXPECT_EQ(line.find("nan"), std::string::npos);
    }
    EXPECT_EQ(rows, 60);
    EXPECT_TRUE(fs::file_size(plot) > 1000);
}

TEST(LibraryCli, AnimateErrorsNameTheFileAndLine) {
    auto r = oris("animate --library " + kLib + " --rig " + kRig + " --transcript " + kTranscripts +
                  "bad_overlap.lab --curves " + (work() / "x.csv").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("bad_overlap.lab:3:"), std::string::npos) << r.err;
    r = oris("animate --library " + kLib + " --rig " + kRig + " --transcript " + kTranscripts +
             "hello.lab --emotion joy:1 --curves " + (work() / "x.csv").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("joy"), std::string::npos);
    EXPECT_FALSE(fs::exists(work() / "x.csv"));
    r = oris("animate --library " + kLib + " --rig " + kRig + " --transcript " + kTranscripts +
             "hello.lab --emotion-track " + kData + "bad_emotion_track.tsv --curves " +
             (work() / "x.csv").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("bad_emotion_track.tsv:2:"), std::string::npos) << r.err;
    r = oris("animate --library " + kLib + " --rig " + kRig + " --transcript " + kTranscripts +
             "hello.lab");
    EXPECT_EQ(r.code, 1);  // nothing to write
}

TEST(LibraryCli, AnimateSilenceOnlyMeshesAreTheRestMesh) {
    const fs::path dir = work() / "meshes";
    const auto r = oris("animate --library " + kLib + " --rig " + kRig + " --transcript " + kTranscripts +
                        "silence.lab --fps 5 --meshes " + dir.string() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 5);
    std::ifstream a(dir / "frame_00000.obj"), b(dir / "frame_00004.obj");
    const std::string sa((std::istreambuf_iterator<char>(a)), {}),
        sb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_FALSE(sa.empty());
    EXPECT_EQ(sa, sb);
}

}  // namespace
