// Lip track files: JSON round trip keeps everything (absent protrusion stays absent); TSV has
// a header row and one row a frame; bad files name the field.

#include <gtest/gtest.h>

#include <fstream>

#include "rig/track_io.h"
#include "rig/vocab/errors.h"

namespace oris {
namespace {

std::filesystem::path tmp(const std::string& name) {
    auto d = std::filesystem::temp_directory_path() / ("oris_track_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d / name;
}

LipTrack sample_track() {
    LipTrack t;
    t.source = "clip.mpg";
    t.fps = 25;
    t.width = 360;
    t.height = 288;
    t.mm_per_px = 0.5;
    t.scale_source = "test";
    t.face_scale_px = 180;
    t.neutral_mm[LipDim::Width] = 50;
    for (int i = 0; i < 3; ++i) {
        LipFrame f;
        f.index = i;
        f.time_s = i / 25.0;
        f.valid = i != 1;
        f.confidence = f.valid ? 0.9 : 0.0;
        if (f.valid) {
            for (int k = 0; k < kMouthPointCount; ++k) f.mouth_px[static_cast<std::size_t>(k)] = {100.0 + k, 200.0 - k};
            f.mm[LipDim::Width] = 50 + i;
            f.mm[LipDim::Openness] = 3.0 * i;
            f.head_pose = HeadPose{{0.1, 0.0, 0.0}, {0, 0, 600}, 1, 2, 3};
        }
        t.frames.push_back(f);
    }
    return t;
}

TEST(TrackIo, JsonRoundTripKeepsAbsenceAsAbsence) {
    const auto t = sample_track();
    write_lip_track(tmp("t.json"), t);
    const auto back = read_lip_track(tmp("t.json"));
    ASSERT_EQ(back.frames.size(), 3u);
    EXPECT_FALSE(back.frames[1].valid);
    EXPECT_EQ(back.frames[2].mm[LipDim::Width], 52.0);
    EXPECT_FALSE(back.frames[2].mm[LipDim::Protrusion].has_value());
    EXPECT_EQ(back.frames[2].mouth_px[3], glm::dvec2(103, 197));
    ASSERT_TRUE(back.frames[0].head_pose.has_value());
    EXPECT_EQ(back.frames[0].head_pose->roll_deg, 3.0);
    // How the track was made is optional: absent stays empty.
    EXPECT_TRUE(back.neutral_method.empty());
    EXPECT_TRUE(back.lip_refinement.empty());
    EXPECT_TRUE(back.lip_closure.empty());
    auto made = t;
    made.neutral_method = "closed";
    made.lip_refinement = "inner,corners";
    made.lip_closure = "on: 39 of 75 valid frames closed";
    write_lip_track(tmp("m.json"), made);
    const auto back2 = read_lip_track(tmp("m.json"));
    EXPECT_EQ(back2.neutral_method, "closed");
    EXPECT_EQ(back2.lip_refinement, "inner,corners");
    EXPECT_EQ(back2.lip_closure, "on: 39 of 75 valid frames closed");
}

TEST(TrackIo, TsvHasAHeaderAndARowPerFrame) {
    write_lip_track(tmp("t.tsv"), sample_track());
    std::ifstream in(tmp("t.tsv"));
    std::string header, row;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("time_s\tvalid\tconfidence\twidth_mm\topenness_mm", 0), 0u) << header;
    int rows = 0;
    while (std::getline(in, row)) ++rows;
    EXPECT_EQ(rows, 3);
}

TEST(TrackIo, BadFilesNameTheField) {
    std::ofstream(tmp("bad.json")) << R"({"format": "oris-lip-track", "version": 1, "source": "x", "fps": 25,
        "width": 10, "height": 10, "mm_per_px": 1, "scale_source": "", "face_scale_px": 1,
        "neutral_mm": {}, "frames": [{"index": 0, "time_s": 0, "valid": true, "confidence": 1,
        "px": {}, "mm": {"wdth": 3}, "normalised": {}}]})";
    try {
        read_lip_track(tmp("bad.json"));
        FAIL();
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("frames[0].mm.wdth"), std::string::npos) << e.what();
    }
    LipTrack nan = sample_track();
    nan.frames[0].mm[LipDim::Width] = std::nan("");
    EXPECT_THROW(write_lip_track(tmp("nan.json"), nan), InvalidInput);
    EXPECT_FALSE(std::filesystem::exists(tmp("nan.json")));
    EXPECT_THROW(write_lip_track(tmp("t.csv"), sample_track()), InvalidInput);
}

}  // namespace
}  // namespace oris
