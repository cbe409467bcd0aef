// Animate to video through the library API: the MP4 holds the animation's frames; every output is
// written atomically (no temporary file left, an existing output untouched on failure); the
// curves CSV holds the animation's lip dimensions; the plot has the requested size.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "library/lip_checks.h"
#include "library/starter.h"
#include "library/tongue.h"
#include "produce/animate_to_video.h"
#include "produce_support.h"
#include "rig/deform.h"
#include "rig/eyelids.h"
#include "rig/measure.h"
#include "rig/vocab/errors.h"
#include "speech/transcript.h"

namespace oris::produce {
namespace {

namespace fs = std::filesystem;
using test::file_names;
using test::file_text;
using test::fresh_dir;

//! The CSV writes numbers with six significant digits.
constexpr double kCsvRelativeTolerance = 1e-5;
//! Small frames keep the encoding fast.
constexpr int kWidth = 96, kHeight = 72;
constexpr double kFps = 25;

speech::PhonemeTimeline hello() {
    return speech::read_transcript(fs::path(ORIS_TEST_DATA_DIR) / "speech" / "hello.lab", {});
}

library::AnimateOptions options() {
    library::AnimateOptions o;
    o.fps = kFps;
    return o;
}

VideoRequest video(const fs::path& path) {
    VideoRequest v;
    v.path = path;
    v.width = kWidth;
    v.height = kHeight;
    return v;
}

AnimateReport animate(const AnimateOutputs& out) {
    return animate_to_video(hello(),
                            test::makehuman_library(),
                            test::makehuman_face(),
                            library::EmotionTrack{},
                            options(),
                            out);
}

// The frames library::animate makes for the same input, posed and measured independently.
struct Expected {
    std::vector<library::AnimationFrame> frames;
    std::vector<LipDimensions> lips;
    std::vector<rig::TongueActivations> tongue;
};
Expected expected() {
    const auto& face = test::makehuman_face();
    auto o = options();
    o.limits = library::rig_limits(face.rig);
    Expected e;
    e.frames = library::animate(hello(), test::makehuman_library(), {}, o);
    const rig::Deformer deformer(face.rig, face.mesh);
    for (const auto& f : e.frames)
        e.lips.push_back(
            rig::measure_lips(face.rig, deformer.pose(f.contractions), face.mesh.positions));
    for (const auto& f : e.frames) e.tongue.push_back(f.tongue);
    return e;
}

int ffprobe_frames(const fs::path& mp4) {
    const auto r = test::run_shell(
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
        "-of csv=p=0 " +
            mp4.string(),
        test::scratch_dir("oris_produce_test"));  // its stderr file stays out of the way
    return r.code == 0 ? std::stoi(r.out) : -1;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(file_text(p));
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::string cell;
        std::istringstream cs(line);
        while (std::getline(cs, cell, ',')) cells.push_back(cell);
        if (!line.empty() && line.back() == ',') cells.emplace_back();
        rows.push_back(cells);
    }
    return rows;
}

TEST(AnimateToVideo, TheMp4HoldsEveryFrameOfTheAnimation) {
    const auto dir = fresh_dir("mp4");
    AnimateOutputs out;
    out.video = video(dir / "hello.mp4");
    const auto r = animate(out);
    EXPECT_EQ(r.frames, expected().frames.size());
    EXPECT_EQ(r.lips.size(), r.frames);
    EXPECT_EQ(ffprobe_frames(dir / "hello.mp4"), static_cast<int>(r.frames));
    EXPECT_EQ(r.written, std::vector<std::string>{(dir / "hello.mp4").string()});
    EXPECT_EQ(file_names(dir), std::vector<std::string>{"hello.mp4"});  // no temporary left
}

TEST(AnimateToVideo, SynthesisedAudioLeavesNoTemporaryWav) {
    const auto dir = fresh_dir("pcm");
    AnimateOutputs out;
    out.video = video(dir / "say.mp4");
    out.video->audio = AudioTrack{{}, std::vector<std::int16_t>(16000, 0), 16000};
    const auto r = animate(out);
    EXPECT_EQ(ffprobe_frames(dir / "say.mp4"), static_cast<int>(r.frames));
    EXPECT_EQ(file_names(dir), std::vector<std::string>{"say.mp4"});
}

TEST(AnimateToVideo, AnUnwritableFolderFailsAndLeavesNothing) {
    const auto dir = fresh_dir("unwritable");
    std::ofstream(dir / "file") << "not a folder";
    AnimateOutputs out;
    out.video = video(dir / "file" / "out.mp4");  // a folder that cannot exist
    EXPECT_THROW(animate(out), IoError);
    EXPECT_EQ(file_names(dir), std::vector<std::string>{"file"});
    EXPECT_EQ(file_text(dir / "file"), "not a folder");
}

TEST(AnimateToVideo, AFailureKeepsTheExistingOutputAndLeavesNoTemporary) {
    const auto dir = fresh_dir("keep");
    const std::string old = "the user's earlier video";
    std::ofstream(dir / "out.mp4") << old;
    std::ofstream(dir / "blocker") << "a file where the meshes folder should go";
    {  // an audio file FFmpeg cannot read: fails while opening the encoder
        std::ofstream(dir / "audio.wav") << "not audio";
        AnimateOutputs out;
        out.video = video(dir / "out.mp4");
        out.video->audio = AudioTrack{dir / "audio.wav", {}, 0};
        EXPECT_THROW(animate(out), IoError);
        fs::remove(dir / "audio.wav");
    }
    {  // synthesised audio and a meshes folder that cannot be made: fails after both temporaries
       // (the WAV and the MP4) exist
        AnimateOutputs out;
        out.video = video(dir / "out.mp4");
        out.video->audio = AudioTrack{{}, std::vector<std::int16_t>(8000, 0), 16000};
        out.meshes = dir / "blocker" / "meshes";
        EXPECT_ANY_THROW(animate(out));
    }
    EXPECT_EQ(file_text(dir / "out.mp4"), old);
    EXPECT_EQ(file_names(dir), (std::vector<std::string>{"blocker", "out.mp4"}));
}

TEST(AnimateToVideo, AFailedRenameLeavesNoTemporary) {
    // the output name is taken by a folder: the whole video is encoded, then the rename fails
    const auto dir = fresh_dir("rename");
    fs::create_directories(dir / "out.mp4" / "inside");
    AnimateOutputs out;
    out.video = video(dir / "out.mp4");
    EXPECT_THROW(animate(out), IoError);
    EXPECT_EQ(file_names(dir), std::vector<std::string>{"out.mp4"});
    EXPECT_TRUE(fs::is_directory(dir / "out.mp4" / "inside"));
}

void expect_near_cell(const std::string& cell, double want, const std::string& what) {
    ASSERT_FALSE(cell.empty()) << what;
    EXPECT_NEAR(std::stod(cell), want, kCsvRelativeTolerance * std::max(1.0, std::abs(want)))
        << what;
}

TEST(AnimateToVideo, TheCurvesCsvRoundTripsTheLipDimensions) {
    const auto dir = fresh_dir("curves");
    const auto want = expected();
    for (const auto columns :
         {CurveColumns::LipDimensions, CurveColumns::ContractionsAndLipDimensions}) {
        const bool contractions = columns == CurveColumns::ContractionsAndLipDimensions;
        AnimateOutputs out;
        out.curves = dir / (contractions ? "all.csv" : "lips.csv");
        out.curve_columns = columns;
        const auto r = animate(out);
        const auto rows = read_csv(out.curves);
        ASSERT_EQ(rows.size(), want.frames.size() + 1);
        // header: time_s, [the actuators,] the lip dimensions in mm
        std::vector<std::string> header{"time_s"};
        if (contractions) {
            for (auto n : kActuatorNames) header.emplace_back(n);
            for (auto n : rig::kEyeActuatorNames) header.emplace_back(n);
            for (auto n : rig::kTongueActuatorNames) header.emplace_back(n);
        }
        for (auto n : kLipDimNames) header.push_back(std::string(n) + "_mm");
        EXPECT_EQ(rows[0], header);
        const std::size_t channels_at = 1 + kActuatorCount;
        const std::size_t lips_at =
            contractions ? channels_at + rig::kEyeActuatorCount + rig::kTongueActuatorCount : 1;
        double tongue_moved = 0;
        for (std::size_t i = 0; i < want.frames.size(); ++i) {
            const auto& row = rows[i + 1];
            ASSERT_EQ(row.size(), header.size()) << "row " << i;
            expect_near_cell(row[0], want.frames[i].time_s, "time");
            if (contractions) {
                for (int p = 0; p < kActuatorCount; ++p)
                    expect_near_cell(row[1 + static_cast<std::size_t>(p)],
                                     want.frames[i].contractions[p],
                                     std::string(kActuatorNames[static_cast<std::size_t>(p)]));
                // the eye channels of the frame (blinks), the tongue track
                for (int k = 0; k < rig::kEyeActuatorCount; ++k) {
                    const double e = rig::clamp_eye(k, want.frames[i].eyes[static_cast<std::size_t>(k)]);
                    expect_near_cell(row[channels_at + static_cast<std::size_t>(k)], e, "eye channel");
                }
                for (int k = 0; k < rig::kTongueActuatorCount; ++k) {
                    const double t = want.tongue[i][static_cast<std::size_t>(k)];
                    expect_near_cell(row[channels_at + rig::kEyeActuatorCount + static_cast<std::size_t>(k)], t,
                                     "tongue posture");
                    tongue_moved = std::max(tongue_moved, t);
                }
            }
            for (int d = 0; d < kLipDimCount; ++d) {
                const auto& v = want.lips[i].mm[static_cast<std::size_t>(d)];
                const auto& cell = row[lips_at + static_cast<std::size_t>(d)];
                if (v && std::isfinite(*v))
                    expect_near_cell(cell, *v, std::string(kLipDimNames[static_cast<std::size_t>(d)]));
                else
                    EXPECT_TRUE(cell.empty());
            }
        }
        EXPECT_EQ(r.written, std::vector<std::string>{out.curves.string()});
        if (contractions) {
            EXPECT_GT(tongue_moved, 0.5) << "the tongue moves";
        }
    }
    EXPECT_EQ(file_names(dir), (std::vector<std::string>{"all.csv", "lips.csv"}));
}

// A PNG's size from its IHDR chunk (big-endian width and height at bytes 16..23).
std::pair<int, int> png_size(const fs::path& p) {
    const auto s = file_text(p);
    if (s.size() < 24 || s.compare(1, 3, "PNG") != 0) return {0, 0};
    auto be32 = [&](std::size_t at) {
        int v = 0;
        for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
        return v;
    };
    return {be32(16), be32(20)};
}

TEST(AnimateToVideo, WritesThePlotAndReportsTheWorstBilabialOpenness) {
    const auto dir = fresh_dir("plot");
    AnimateOutputs out;
    out.plot = dir / "lips.png";
    out.plot_title = "lip trajectory: hello.lab";
    out.meshes = dir / "meshes";
    const auto r = animate(out);
    EXPECT_EQ(png_size(out.plot), (std::pair<int, int>{1280, 520}));
    EXPECT_EQ(r.written,
              (std::vector<std::string>{out.meshes.string(), out.plot.string()}));
    EXPECT_EQ(file_names(out.meshes).size(), r.frames);
    // "hello" has no /p b m/: nothing to report
    EXPECT_FALSE(r.max_bilabial_openness_mm);
}

TEST(AnimateToVideo, ReportsTheBilabialClosures) {
    // GRID "bin blue at f two now": its /b/s close on this face (library/lip_checks.h)
    const auto dir = fresh_dir("bilabial");
    AnimateOutputs out;
    out.curves = dir / "c.csv";
    const auto r = animate_to_video(
        speech::read_transcript(fs::path(ORIS_TEST_DATA_DIR) / "speech" / "bbaf2n.align", {}),
        test::makehuman_library(),
        test::makehuman_face(),
        {},
        options(),
        out);
    ASSERT_TRUE(r.max_bilabial_openness_mm);
    EXPECT_LT(*r.max_bilabial_openness_mm, library::kClosedOpennessMm);
}

}  // namespace
}  // namespace oris::produce
