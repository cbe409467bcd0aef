// Viseme target files and activation track files: round trips and clear errors.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fit/activation_track_io.h"
#include "fit/viseme_targets.h"
#include "fit_support.h"
#include "rig/vocab/errors.h"
#include "synthetic_track.h"

namespace oris::fit {
namespace {

constexpr double kJsonTol = 1e-12;  // nlohmann writes doubles round-trippably

std::filesystem::path data(const std::string& name) {
    return oris::test::test_data() / "fit" / name;
}

std::filesystem::path temp(const std::string& name) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("oris_fit_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir / name;
}

std::string error_of(const std::filesystem::path& p) {
    try {
        read_viseme_targets(p);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST(VisemeTargetsIo, ReadsTheAgreedFormat) {
    const auto t = read_viseme_targets(data("targets_ok.json"));
    EXPECT_EQ(t.phone_set, "dectalk");
    ASSERT_TRUE(t.face_scale_mm);
    EXPECT_EQ(*t.face_scale_mm, 95.0);
    ASSERT_EQ(t.targets.size(), 3u);
    EXPECT_EQ(t.targets[0].label, "aa");
    EXPECT_EQ(*t.targets[0].mm[LipDim::Width], 48.0);
    EXPECT_FALSE(t.targets[0].mm[LipDim::Protrusion].has_value());  // null = not observed
    EXPECT_EQ(*t.targets[0].normalised[LipDim::LowerDrop], 0.06);
    EXPECT_EQ(t.targets[0].frames, (std::vector<int>{12, 40, 77}));
    EXPECT_EQ(t.targets[1].samples, 1);
}

TEST(VisemeTargetsIo, RoundTrips) {
    const auto t = read_viseme_targets(data("targets_ok.json"));
    write_viseme_targets(temp("targets.json"), t);
    const auto u = read_viseme_targets(temp("targets.json"));
    ASSERT_EQ(u.targets.size(), t.targets.size());
    for (std::size_t i = 0; i < t.targets.size(); ++i) {
        EXPECT_EQ(u.targets[i].label, t.targets[i].label);
        for (int d = 0; d < kLipDimCount; ++d) {
            const auto k = static_cast<std::size_t>(d);
            ASSERT_EQ(u.targets[i].normalised.mm[k].has_value(),
                      t.targets[i].normalised.mm[k].has_value());
            if (t.targets[i].normalised.mm[k]) {
                EXPECT_NEAR(
                    *u.targets[i].normalised.mm[k], *t.targets[i].normalised.mm[k], kJsonTol);
            }
        }
    }
}

TEST(VisemeTargetsIo, BrokenFilesNameTheFieldAndTheRule) {
    EXPECT_NE(error_of(data("targets_unknown_dim.json"))
                  .find("targets.aa.normalised.widht: unknown lip dimension"),
              std::string::npos)
        << error_of(data("targets_unknown_dim.json"));
    EXPECT_NE(error_of(data("targets_negative_width.json")).find("targets.iy.mm.width"),
              std::string::npos)
        << error_of(data("targets_negative_width.json"));
    EXPECT_NE(error_of(data("targets_nan.json")).find("targets_nan.json: not valid JSON"),
              std::string::npos)
        << error_of(data("targets_nan.json"));
    EXPECT_NE(error_of(data("targets_string_value.json"))
                  .find("targets.iy.normalised.openness: expected a number"),
              std::string::npos)
        << error_of(data("targets_string_value.json"));
    EXPECT_THROW(read_viseme_targets(data("does_not_exist.json")), IoError);
    EXPECT_THROW(read_viseme_targets(data("targets_unknown_dim.json")), InvalidInput);
}

TEST(ActivationTrackIo, RoundTripsAndKeepsSkippedFrames) {
    const auto& m = test::model("mediapipe");
    const auto s = test::synthetic_track(m, 12, 3, 5);
    const auto fit = fit_track(m, s.track, TrackFitOptions{});
    const auto path = temp("activations.json");
    write_activation_track(path, fit, "mediapipe");
    const auto back = read_activation_track(path);
    EXPECT_EQ(back.rig_id, "mediapipe");
    EXPECT_EQ(back.fps, 25.0);
    ASSERT_EQ(back.frames.size(), fit.frames.size());
    for (std::size_t i = 0; i < fit.frames.size(); ++i) {
        EXPECT_EQ(back.frames[i].fitted, fit.frames[i].fitted);
        EXPECT_EQ(back.frames[i].index, fit.frames[i].index);
        for (int c = 0; c < kActuatorCount; ++c)
            EXPECT_NEAR(back.frames[i].contractions[c], fit.frames[i].contractions[c], kJsonTol);
    }
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("NaN"), std::string::npos);
    EXPECT_EQ(text.find("nan"), std::string::npos);
    EXPECT_NE(text.find("\"skipped\": \"invalid frame"), std::string::npos);
}

TEST(ActivationTrackIo, RefusesNonFiniteValuesAndLeavesNoFile) {
    TrackFit fit;
    fit.fps = 25;
    fit.frames.resize(1);
    fit.frames[0].fitted = true;
    fit.frames[0].contractions[0] = std::nan("");
    const auto path = temp("bad_activations.json");
    std::filesystem::remove(path);
    EXPECT_THROW(write_activation_track(path, fit, "x"), InvalidInput);
    EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace oris::fit
