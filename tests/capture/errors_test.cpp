// A face that leaves the frame, bad inputs, and the command line's exit codes and outputs.

#include <filesystem>
#include <fstream>
#include <iostream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "capture/detail/mpeg_ps.h"
#include "clips.h"
#include "rig/track_io.h"
#include "rig/vocab/errors.h"

namespace oris::capture {
namespace {

using test::data;
namespace fs = std::filesystem;

// Frames [kGoneFrom, kGoneTo) of the made clip show no face: the picture is shifted out.
constexpr int kGoneFrom = 25, kGoneTo = 50;  // one second at 25 fps
constexpr int kShiftPx = 340;                // the 360-pixel-wide frame moves off its face

// Re-encodes swwp2s with the face moved out of the picture for frames [from, to) (MJPEG AVI,
// lossless enough that tracking the rest is unaffected).
fs::path make_leaving_clip(const fs::path& dir, int from = kGoneFrom, int to = kGoneTo,
                           const std::string& name = "leaving.avi") {
    cv::VideoCapture in((data() / "swwp2s.mpg").string(), cv::CAP_FFMPEG);
    const auto out_path = dir / name;
    cv::VideoWriter out(out_path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                        cv::Size(360, 288));
    if (!in.isOpened() || !out.isOpened()) throw std::runtime_error("cannot make the test clip");
    cv::Mat f;
    for (int i = 0; in.read(f); ++i) {
        if (i >= from && i < to) {
            cv::Mat shifted(f.size(), f.type(), cv::Scalar(190, 160, 20));  // the backdrop's blue
            f(cv::Rect(0, 0, f.cols - kShiftPx, f.rows)).copyTo(shifted(cv::Rect(kShiftPx, 0, f.cols - kShiftPx, f.rows)));
            f = shifted;
        }
        out.write(f);
    }
    return out_path;
}

class WithModel : public ::testing::Test {
protected:
    void SetUp() override {
        if (!test::have_model()) GTEST_SKIP() << "dlib model not installed (libdlib-data)";
    }
};

TEST_F(WithModel, FaceLeavesTheFrameAndComesBack) {
    const auto dir = test::temp_dir("leaving");
    const auto clip = make_leaving_clip(dir);
    CaptureStats stats;
    const auto t = capture_video(clip, {}, &stats);
    ASSERT_EQ(t.frames.size(), 75u);
    for (const auto& f : t.frames) {
        if (f.index >= kGoneFrom && f.index < kGoneTo) {
            EXPECT_FALSE(f.valid) << "frame " << f.index << " has no face";
            EXPECT_EQ(f.confidence, 0.0);
            EXPECT_FALSE(f.mm[LipDim::Width]) << "no guesses in invalid frames";
        } else {
            EXPECT_TRUE(f.valid) << "frame " << f.index << " (tracking must recover)";
        }
    }
    EXPECT_GE(stats.lost, 1);
    // Written and read back: invalid frames are kept, not dropped.
    write_lip_track(dir / "track.json", t);
    const auto back = read_lip_track(dir / "track.json");
    ASSERT_EQ(back.frames.size(), 75u);
    EXPECT_FALSE(back.frames[30].valid);
}

// While no face is found the detector searches every kDefaultSearchEvery frames and tracks the
// skipped frames backward from a find: the same frames are valid as with a search on every frame,
// their lips as close as tracking is to detection (TrackedLips in grid_test.cpp), and fewer
// searches run. Also when the face comes back in the last frames, while the search is skipping.
constexpr double kBackfillVsSearchMouthFs = 0.008;  // mean mouth-point distance, face scales

TEST_F(WithModel, SearchEveryFewFramesFindsTheSameFrames) {
    const auto dir = test::temp_dir("search_every");
    struct Case {
        fs::path clip;
        int back;  // the first frame with the face again
    };
    const std::vector<Case> cases = {{make_leaving_clip(dir), kGoneTo},
                                     {make_leaving_clip(dir, 30, 73, "back_at_the_end.avi"), 73}};
    for (const auto& c : cases)
        for (int every : {kDefaultSearchEvery, 7}) {
            CaptureOptions each, sparse;
            each.search_every = 1;
            sparse.search_every = every;
            CaptureStats se, ss;
            const auto a = capture_video(c.clip, each, &se);
            const auto b = capture_video(c.clip, sparse, &ss);
            ASSERT_EQ(a.frames.size(), b.frames.size());
            double d = 0;
            int n = 0;
            for (std::size_t i = 0; i < a.frames.size(); ++i) {
                EXPECT_EQ(a.frames[i].valid, b.frames[i].valid) << c.clip << " frame " << i << ", every " << every;
                if (!a.frames[i].valid || !b.frames[i].valid || static_cast<int>(i) < c.back) continue;
                for (std::size_t k = 0; k < a.frames[i].mouth_px.size(); ++k)
                    d += glm::length(a.frames[i].mouth_px[k] - b.frames[i].mouth_px[k]);
                n += static_cast<int>(a.frames[i].mouth_px.size());
            }
            EXPECT_TRUE(b.frames[static_cast<std::size_t>(c.back)].valid) << c.clip << ": back on frame " << c.back;
            ASSERT_GT(n, 0);
            EXPECT_LE(d / n / a.face_scale_px, kBackfillVsSearchMouthFs) << c.clip << ", every " << every;
            EXPECT_LT(ss.detector_runs, se.detector_runs) << c.clip << ", every " << every;
            std::cout << "[ search   ] " << c.clip.filename().string() << " every " << every << ": "
                      << ss.detector_runs << " detector runs (every frame: " << se.detector_runs
                      << "), mouth points after the return " << d / n / a.face_scale_px << " face scales apart\n";
        }
}

TEST(CaptureErrors, MissingAndUnreadableInputs) {
    const auto dir = test::temp_dir("errors");
    CaptureOptions no_model;
    no_model.model = dir / "no_such_model.dat";
    try {
        capture_video(data() / "swwp2s.mpg", no_model);
        FAIL() << "expected IoError";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("no_such_model.dat"), std::string::npos) << e.what();
    }
    std::ofstream(dir / "fake_model.dat") << "not a model";
    no_model.model = dir / "fake_model.dat";
    EXPECT_THROW(capture_video(data() / "swwp2s.mpg", no_model), IoError);

    if (!test::have_model()) GTEST_SKIP() << "dlib model not installed";
    EXPECT_THROW(capture_video(dir / "missing.mpg", {}), IoError);
    std::ofstream(dir / "text.mpg") << "this is not a video\n";
    EXPECT_THROW(capture_video(dir / "text.mpg", {}), IoError);
}

TEST_F(WithModel, TruncatedFileIsAnError) {
    const auto dir = test::temp_dir("truncated");
    // A complete MP4 first (its index states 75 frames), then the same cut short.
    cv::VideoCapture in((data() / "swwp2s.mpg").string(), cv::CAP_FFMPEG);
    {
        cv::VideoWriter out((dir / "whole.avi").string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                            25.0, cv::Size(360, 288));
        ASSERT_TRUE(out.isOpened());
        cv::Mat f;
        while (in.read(f)) out.write(f);
    }
    EXPECT_EQ(capture_video(dir / "whole.avi", {}).frames.size(), 75u);
    const auto size = fs::file_size(dir / "whole.avi");
    fs::copy_file(dir / "whole.avi", dir / "cut.avi");
    fs::resize_file(dir / "cut.avi", size / 2);
    EXPECT_THROW(capture_video(dir / "cut.avi", {}), IoError);
}

// MPEG program streams (.mpg) state no length: truncation is seen in their structure, every
// pack and packet stating its own size (capture/detail/mpeg_ps.h).
constexpr int kCutPoints = 3;  // cuts at 1/4, 1/2 and 3/4 of the file, plus kCutOffset bytes
// GRID's packets are 2048 bytes, so a quarter of the file is often a packet boundary: 5 bytes
// past it lands inside the next pack header (a cut 1-2 bytes past one leaves "00" or "00 00",
// which could as well be padding after a complete stream, and is not called truncated).
constexpr unsigned kCutOffset = 5;

fs::path cut_copy(const fs::path& from, const fs::path& to, std::uintmax_t bytes) {
    fs::copy_file(from, to, fs::copy_options::overwrite_existing);
    fs::resize_file(to, bytes);
    return to;
}

TEST(ProgramStream, IntactGridClipsAreCompleteAndCutCopiesTruncated) {
    const auto dir = test::temp_dir("mpeg_ps");
    for (const auto& clip : test::grid_clips()) {
        const auto path = data() / (clip + ".mpg");
        const auto whole = detail::check_program_stream(path);
        EXPECT_EQ(whole.verdict, detail::ProgramStreamCheck::Verdict::Complete) << clip << ": " << detail::describe(whole);
        EXPECT_GT(whole.packets, 100) << clip;
        EXPECT_EQ(whole.last_end, fs::file_size(path)) << clip;
        const auto size = fs::file_size(path);
        for (int k = 1; k <= kCutPoints; ++k) {
            const auto cut = cut_copy(path, dir / (clip + "_cut.mpg"), size * static_cast<unsigned>(k) / 4 + kCutOffset);
            const auto c = detail::check_program_stream(cut);
            EXPECT_EQ(c.verdict, detail::ProgramStreamCheck::Verdict::Truncated) << clip << " cut at " << k << "/4";
            EXPECT_GT(c.last_end, c.file_bytes) << clip;
            EXPECT_LT(c.last_start, c.file_bytes) << clip;
        }
        // Cut inside the first (12-byte MPEG-1) pack header, and inside the start code after it
        // (its "00 00 01" present, the code byte missing).
        for (const std::uintmax_t bytes : {8u, 15u})
            EXPECT_EQ(detail::check_program_stream(cut_copy(path, dir / "head.mpg", bytes)).verdict,
                      detail::ProgramStreamCheck::Verdict::Truncated) << clip << " cut at byte " << bytes;
    }
    // The end code (0x000001B9) ends a stream wherever it stands; what follows is not read.
    {
        const auto path = data() / "swwp2s.mpg";
        fs::copy_file(path, dir / "ended.mpg", fs::copy_options::overwrite_existing);
        std::ofstream(dir / "ended.mpg", std::ios::binary | std::ios::app) << std::string("\0\0\1\xB9", 4) << "trailing";
        EXPECT_EQ(detail::check_program_stream(dir / "ended.mpg").verdict, detail::ProgramStreamCheck::Verdict::Complete);
    }
    // One or two zero bytes after a complete stream may be padding: never called truncated.
    for (const std::string& pad : {std::string("\0", 1), std::string("\0\0", 2)}) {
        const auto path = data() / "swwp2s.mpg";
        fs::copy_file(path, dir / "padded.mpg", fs::copy_options::overwrite_existing);
        std::ofstream(dir / "padded.mpg", std::ios::binary | std::ios::app) << pad;
        EXPECT_NE(detail::check_program_stream(dir / "padded.mpg").verdict,
                  detail::ProgramStreamCheck::Verdict::Truncated) << pad.size() << " zero byte(s)";
    }
    std::ofstream(dir / "text.mpg") << "this is not a video\n";
    EXPECT_EQ(detail::check_program_stream(dir / "text.mpg").verdict,
              detail::ProgramStreamCheck::Verdict::NotProgramStream);
}

TEST_F(WithModel, TruncatedMpegIsAnErrorAndLeavesNoOutput) {
    const auto dir = test::temp_dir("truncated_mpg");
    const auto path = data() / "swwp2s.mpg";
    const auto cut = cut_copy(path, dir / "cut.mpg", fs::file_size(path) / 2 + kCutOffset);
    try {
        capture_video(cut, {});
        FAIL() << "expected IoError";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("cut.mpg"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
    const auto out = dir / "t.json";
    const auto r = test::run_oris("capture " + cut.string() + " -o " + out.string() + " -q", dir);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
}

TEST_F(WithModel, ImageWithoutFace) {
    const auto dir = test::temp_dir("noface");
    cv::Mat img(288, 360, CV_8UC3);
    cv::randu(img, 0, 255);
    cv::GaussianBlur(img, img, cv::Size(9, 9), 3);
    ASSERT_TRUE(cv::imwrite((dir / "noface.png").string(), img));
    try {
        capture_video(dir / "noface.png", {});
        FAIL() << "expected InvalidInput";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("no face"), std::string::npos) << e.what();
    }
}

// ---- the command line ----

TEST_F(WithModel, CommandLineWritesJsonTsvTargetsAndOverlay) {
    const auto dir = test::temp_dir("cli");
    const auto clip = data() / "swwp2s.mpg";
    auto r = test::run_oris("capture " + clip.string() + " -o " + (dir / "t.tsv").string() + " --transcript " +
                                (data() / "swwp2s.align").string() + " --targets " + (dir / "targets.json").string() +
                                " --overlay " + (dir / "o.mp4").string() + " --json -q",
                            dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto summary = nlohmann::json::parse(r.out);
    EXPECT_EQ(summary["ok"], true);
    EXPECT_EQ(summary["frames"], 75);
    // The defaults, stated in the summary (and in a JSON track, below).
    EXPECT_EQ(summary["neutral_method"], "closed");
    EXPECT_EQ(summary["lip_refinement"], "off");
    EXPECT_TRUE(summary["segments"].is_array());
    EXPECT_TRUE(r.err.empty()) << "--quiet: " << r.err;
    std::ifstream tsv(dir / "t.tsv");
    std::string header;
    std::getline(tsv, header);
    EXPECT_EQ(header.rfind("time_s\tvalid", 0), 0u) << header;
    int rows = 0;
    for (std::string line; std::getline(tsv, line);) ++rows;
    EXPECT_EQ(rows, 75);
    const auto targets = nlohmann::json::parse(std::ifstream(dir / "targets.json"));
    EXPECT_EQ(targets["format"], "oris-viseme-targets");
    EXPECT_TRUE(targets["targets"].contains("p"));
    EXPECT_TRUE(targets["targets"]["p"]["mm"]["protrusion"].is_null());
    cv::VideoCapture overlay((dir / "o.mp4").string(), cv::CAP_FFMPEG);
    ASSERT_TRUE(overlay.isOpened());
    int n = 0;
    for (cv::Mat f; overlay.read(f);) ++n;
    EXPECT_EQ(n, 75);
    EXPECT_FALSE(fs::exists(dir / "o.tmp.mp4"));
}

TEST_F(WithModel, CommandLineRecordsRefinementAndNeutral) {
    const auto dir = test::temp_dir("cli_refine");
    const auto clip = data() / "swwp2s.mpg";
    auto r = test::run_oris("capture " + clip.string() + " -o " + (dir / "t.json").string() +
                                " --refine-lips on --neutral first-frames -q",
                            dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto t = read_lip_track(dir / "t.json");
    EXPECT_EQ(t.lip_refinement, "inner,corners");
    EXPECT_EQ(t.neutral_method, "first-frames");
    r = test::run_oris("capture " + clip.string() + " -o " + (dir / "off.json").string() + " --refine-lips off -q", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_lip_track(dir / "off.json").lip_refinement, "off");
    r = test::run_oris("capture " + clip.string() + " -o " + (dir / "bad.json").string() + " --refine-lips lips", dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("--refine-lips: 'lips'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "bad.json"));
    r = test::run_oris("capture " + clip.string() + " -o " + (dir / "bad.json").string() + " --neutral middle", dir);
    EXPECT_EQ(r.exit_code, 2) << "a value outside the option's set is a usage error";
}

TEST(CaptureCommandLine, ErrorsExitOneAndLeaveNoOutput) {
    const auto dir = test::temp_dir("cli_errors");
    const auto out = dir / "t.json";
    auto r = test::run_oris("capture " + (dir / "missing.mpg").string() + " -o " + out.string(), dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("missing.mpg"), std::string::npos) << r.err;
    r = test::run_oris("capture " + (data() / "swwp2s.mpg").string() + " -o " + out.string() + " --model " +
                           (dir / "none.dat").string(),
                       dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("none.dat"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    r = test::run_oris("capture " + (data() / "swwp2s.mpg").string() + " -o " + (dir / "t.txt").string(), dir);
    EXPECT_EQ(r.exit_code, 1) << "bad output extension";
    r = test::run_oris("capture --no-such-option", dir);
    EXPECT_EQ(r.exit_code, 2);
    r = test::run_oris("capture --help", dir);
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("--lip-colour"), std::string::npos);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
}

TEST_F(WithModel, CommandLineNoFaceExitsOne) {
    const auto dir = test::temp_dir("cli_noface");
    cv::Mat img(288, 360, CV_8UC3, cv::Scalar(120, 130, 140));
    ASSERT_TRUE(cv::imwrite((dir / "blank.png").string(), img));
    const auto r = test::run_oris("capture " + (dir / "blank.png").string() + " -o " + (dir / "t.json").string(), dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("no face"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "t.json"));
}

}  // namespace
}  // namespace oris::capture
