#include "library/animate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "library/detail/passes.h"
#include "library/lip_checks.h"
#include "library/starter.h"
#include "rig/measure.h"
#include "rig/vocab/errors.h"
#include "support/faces.h"

namespace oris::library {
namespace {

//! Contractions computed by the same arithmetic twice: exact up to rounding.
constexpr double kExactTol = 1e-12;

int code(std::string_view c) { return viseme_index(c); }

speech::PhonemeTimeline timeline(const std::vector<std::pair<std::string, double>>& phones) {
    speech::PhonemeTimeline t;
    double at = 0;
    for (const auto& [c, d] : phones) {
        t.phones.push_back({at, at + d, code(c), c});
        at += d;
    }
    return t;
}

// "m aa p uw f ah v ow b" between silences: every requirement, neighbours that fight it.
speech::PhonemeTimeline sentence() {
    return timeline({{"_", 0.3},
                     {"m", 0.08},
                     {"aa", 0.2},
                     {"p", 0.08},
                     {"uw", 0.2},
                     {"f", 0.08},
                     {"ah", 0.2},
                     {"v", 0.08},
                     {"ow", 0.2},
                     {"b", 0.08},
                     {"t", 0.1},
                     {"_", 0.3}});
}

std::vector<double> key_times(const speech::PhonemeTimeline& t) {
    std::vector<double> out;
    for (const auto& p : t.phones) out.push_back((p.start_s + p.end_s) / 2);
    return out;
}

struct Case {
    std::string face;
    TransitionMode mode;
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
    const char* m[] = {"interpolate", "coarticulate", "dynamics"};
    return info.param.face + "_" + m[static_cast<int>(info.param.mode)];
}

class Animate : public ::testing::TestWithParam<Case> {
protected:
    const test::Face& face() const { return test::face(GetParam().face); }
    VisemeLibrary lib() const { return starter_library(*face().deformer); }
    AnimateOptions options() const {
        AnimateOptions o;
        o.mode = GetParam().mode;
        o.fps = 100;
        o.limits = rig_limits(face().rig());
        return o;
    }
    LipDimensions lips(const Activations& a) const {
        return rig::measure_lips(face().rig(), face().deformer->pose(a), face().mesh().positions);
    }
    LipDimensions rest() const { return lips(Activations{}); }
};

TEST_P(Animate, SilenceGivesTheRestPoseEveryFrame) {
    const auto t = timeline({{"_", 0.4}, {"_", 0.3}});
    const auto frames = animate(t, lib(), parse_emotion("happiness:0"), options());
    ASSERT_EQ(frames.size(), 70u);
    for (const auto& f : frames) {
        for (int i = 0; i < kActuatorCount; ++i) ASSERT_EQ(f.contractions[i], 0.0);
        const auto posed = face().deformer->pose(f.contractions);
        for (std::size_t v = 0; v < posed.size(); ++v)
            ASSERT_EQ(posed[v], face().mesh().positions[v]);
    }
}

TEST_P(Animate, EmotionWeightZeroIsPureSpeech) {
    const auto t = sentence();
    const auto a = animate(t, lib(), EmotionTrack{}, options());
    const auto b = animate(t, lib(), parse_emotion("happiness:0,anger:0"), options());
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int p = 0; p < kActuatorCount; ++p)
            ASSERT_EQ(a[i].contractions[p], b[i].contractions[p]);
}

TEST_P(Animate, SpeechWeightZeroIsPureEmotion) {
    auto o = options();
    o.speech_weight = 0;
    const auto l = lib();
    for (int e = 0; e < kEmotionCount; ++e) {
        const auto frames =
            animate(sentence(), l, parse_emotion(std::string(kEmotionNames[e]) + ":0.7"), o);
        for (const auto& f : frames)
            for (int p = 0; p < kActuatorCount; ++p) {
                const auto& r = o.limits.range[p];
                ASSERT_NEAR(f.contractions[p],
                            std::clamp(0.7 * l.emotions[e].contractions[p], r[0], r[1]),
                            kExactTol);
            }
    }
}

TEST_P(Animate, StaysWithinTheClampsAndFinite) {
    const auto frames =
        animate(sentence(), lib(), parse_emotion("surprise:1,fear:1,happiness:1"), options());
    for (const auto& f : frames)
        for (int p = 0; p < kActuatorCount; ++p) {
            ASSERT_TRUE(std::isfinite(f.contractions[p]));
            ASSERT_GE(f.contractions[p], options().limits.range[p][0]);
            ASSERT_LE(f.contractions[p], options().limits.range[p][1]);
        }
}

TEST_P(Animate, BilabialsCloseAndLabiodentalsReachTheTeethWithAndWithoutEmotion) {
    const auto t = sentence();
    const auto times = key_times(t);
    const auto r = rest();
    const double s = face().rig().face_scale_mm;
    for (const char* mood : {"happiness:0", "happiness:0.7", "surprise:1", "fear:1", "anger:1"}) {
        const auto frames = animate_at(t, lib(), parse_emotion(mood), options(), times);
        for (std::size_t k = 0; k < t.phones.size(); ++k) {
            const auto req = lip_requirement(t.phones[k].code);
            if (req != LipRequirement::Closed && req != LipRequirement::TeethTuck) continue;
            const auto c = check_lips(req, lips(frames[k].contractions), r, s);
            EXPECT_TRUE(c.pass) << mood << " " << t.phones[k].label << " at " << times[k] << ": "
                                << c.what;
        }
    }
}

TEST_P(Animate, ShortBilabialsCloseOnSomeFrameAtVideoRates) {
    // 60 ms closures between open vowels, at 25 fps (40 ms between frames, never on a key)
    const auto t = timeline({{"_", 0.213},
                             {"aa", 0.15},
                             {"b", 0.06},
                             {"aa", 0.15},
                             {"m", 0.06},
                             {"ae", 0.15},
                             {"p", 0.06},
                             {"aa", 0.15},
                             {"_", 0.3}});
    auto o = options();
    o.fps = 25;
    const auto frames = animate(t, lib(), parse_emotion("surprise:0.8"), o);
    const auto r = rest();
    for (const auto& p : t.phones) {
        if (lip_requirement(p.code) != LipRequirement::Closed) continue;
        const double key = (p.start_s + p.end_s) / 2;
        bool closed = false;
        std::string seen;
        for (const auto& f : frames) {
            if (std::abs(f.time_s - key) > 0.5 / o.fps + 1e-9) continue;
            const auto c = check_lips(
                LipRequirement::Closed, lips(f.contractions), r, face().rig().face_scale_mm);
            closed |= c.pass;
            seen += c.what + "; ";
        }
        EXPECT_TRUE(closed) << p.label << " at " << key << ": " << seen;
    }
}

TEST_P(Animate, RoundedVowelsNarrowTheMouthAndOpenVowelsOpen) {
    const auto t = sentence();
    const auto times = key_times(t);
    const auto frames = animate_at(t, lib(), EmotionTrack{}, options(), times);
    const auto r = rest();
    const double s = face().rig().face_scale_mm;
    for (std::size_t k = 0; k < t.phones.size(); ++k) {
        const std::string& c = t.phones[k].label;
        const auto d = lips(frames[k].contractions);
        if (c == "uw" || c == "ow") {
            EXPECT_GE(*r[LipDim::Width] - *d[LipDim::Width], kRoundedNarrowingFraction * s) << c;
        }
        if (c == "aa" || c == "ah") {
            EXPECT_GE(*d[LipDim::Openness] - *r[LipDim::Openness], kOpenVowelFraction * s) << c;
        }
    }
}

TEST_P(Animate, FramesCoverTheTranscript) {
    const auto frames = animate(sentence(), lib(), EmotionTrack{}, options());
    EXPECT_EQ(frames.size(), 190u);  // 1.9 s at 100 fps
    EXPECT_DOUBLE_EQ(frames[1].time_s, 0.01);
}

INSTANTIATE_TEST_SUITE_P(BundledFaces,
                         Animate,
                         ::testing::Values(Case{"mediapipe", TransitionMode::Interpolate},
                                           Case{"mediapipe", TransitionMode::Coarticulate},
                                           Case{"mediapipe", TransitionMode::Dynamics},
                                           Case{"makehuman", TransitionMode::Interpolate},
                                           Case{"makehuman", TransitionMode::Coarticulate},
                                           Case{"makehuman", TransitionMode::Dynamics}),
                         case_name);

TEST(AnimateInterpolation, EveryKeyIsReachedAtItsKeyTime) {
    const auto& f = test::face("makehuman");
    const auto l = starter_library(*f.deformer);
    const auto t = sentence();
    const auto times = key_times(t);
    for (auto how : {Interpolation::Linear, Interpolation::MonotoneCubic}) {
        AnimateOptions o;
        o.interpolation = how;
        o.limits = rig_limits(f.rig());  // the jaw's closing range reaches below 0
        const auto frames = animate_at(t, l, EmotionTrack{}, o, times);
        for (std::size_t k = 0; k < times.size(); ++k)
            for (int p = 0; p < kActuatorCount; ++p)
                ASSERT_NEAR(frames[k].contractions[p],
                            l.visemes[t.phones[k].code].contractions[p],
                            kExactTol)
                    << t.phones[k].label << " " << kActuatorNames[p];
    }
}

TEST(AnimateInterpolation, MonotoneCubicDoesNotOvershoot) {
    const auto& f = test::face("makehuman");
    const auto l = starter_library(*f.deformer);
    AnimateOptions o;
    const auto t = sentence();
    std::vector<double> times;
    for (double x = 0; x < t.end_s(); x += 0.001) times.push_back(x);
    const auto keys = key_visemes(t, l);
    const auto speech = speech_trajectory(keys, times, o);
    for (std::size_t i = 0; i < times.size(); ++i) {
        std::size_t k = 0;
        while (k + 1 < keys.size() && keys[k + 1].time_s <= times[i]) ++k;
        if (k + 1 >= keys.size() || times[i] < keys[0].time_s) continue;
        for (int p = 0; p < kActuatorCount; ++p) {
            const double lo = std::min(keys[k].target[p], keys[k + 1].target[p]);
            const double hi = std::max(keys[k].target[p], keys[k + 1].target[p]);
            ASSERT_GE(speech[i][p], lo - kExactTol);
            ASSERT_LE(speech[i][p], hi + kExactTol);
        }
    }
}

// A long pause rests the lips from kPauseReachS after it starts until kPauseReachS before it
// ends (two rest keys); a pause too short for that keeps one key at its middle, like any phone.
TEST(AnimateKeys, ALongPauseHoldsTheRestAndAShortOneHasOneKey) {
    using oris::library::detail::kPauseReachS;
    const auto& f = test::face("makehuman");
    const auto l = starter_library(*f.deformer);
    const auto t = timeline({{"aa", 0.2}, {"_", 0.9}, {"aa", 0.2}, {"_", 0.15}, {"aa", 0.2}});
    const auto keys = key_visemes(t, l);
    ASSERT_EQ(keys.size(), 6u);
    EXPECT_NEAR(keys[1].time_s, 0.2 + kPauseReachS, kExactTol);
    EXPECT_NEAR(keys[2].time_s, 1.1 - kPauseReachS, kExactTol);
    EXPECT_NEAR(keys[4].time_s, 1.3 + 0.15 / 2, kExactTol);
    AnimateOptions o;
    std::vector<double> times;
    for (double x = 0; x < t.end_s(); x += 0.01) times.push_back(x);
    const auto speech = speech_trajectory(keys, times, o);
    for (std::size_t i = 0; i < times.size(); ++i) {
        if (times[i] < keys[1].time_s || times[i] > keys[2].time_s) continue;
        for (int p = 0; p < kActuatorCount; ++p)
            ASSERT_NEAR(speech[i][p], l.visemes[0].contractions[p], kExactTol) << times[i];
    }
}

TEST(AnimateKeys, HxTakesTheNextVowelAndQHoldsThePrevious) {
    const auto& f = test::face("makehuman");
    const auto l = starter_library(*f.deformer);
    const auto keys = key_visemes(timeline({{"_", 0.1}, {"hx", 0.1}, {"uw", 0.1}, {"q", 0.1}}), l);
    ASSERT_EQ(keys.size(), 4u);
    EXPECT_EQ(keys[1].target[kOrbicularisOrisId],
              l.visemes[code("uw")].contractions[kOrbicularisOrisId]);
    EXPECT_EQ(keys[3].target[kOrbicularisOrisId],
              l.visemes[code("uw")].contractions[kOrbicularisOrisId]);
}

TEST(AnimateEmotion, ParsingAndTracks) {
    const auto e = parse_emotion("happiness:0.6");
    EXPECT_NEAR(e.weights_at(3.0)[emotion_index("happiness")], 0.6, kExactTol);
    EXPECT_EQ(e.weights_at(3.0)[emotion_index("anger")], 0.0);
    EXPECT_THROW(parse_emotion("joy:0.5"), InvalidInput);
    EXPECT_THROW(parse_emotion("anger:1.5"), InvalidInput);
    EXPECT_THROW(parse_emotion("anger:lots"), InvalidInput);
    EmotionTrack t;
    t.keys = {{0.0, emotion_index("anger"), 0.0}, {1.0, emotion_index("anger"), 1.0}};
    EXPECT_NEAR(t.weights_at(0.25)[emotion_index("anger")], 0.25, kExactTol);
    EXPECT_NEAR(t.weights_at(2.0)[emotion_index("anger")], 1.0, kExactTol);
    AnimateOptions o;
    o.fps = 0;
    EXPECT_THROW(o.validate(), InvalidInput);
}

TEST(AnimateEmotion, TrackFile) {
    const std::string dir = std::string(ORIS_TEST_DATA_DIR) + "/library/";
    const auto t = read_emotion_track(dir + "emotion_track.tsv");
    EXPECT_NEAR(t.weights_at(0.3)[emotion_index("happiness")], 0.4, kExactTol);
    EXPECT_NEAR(t.weights_at(2.0)[emotion_index("happiness")], 0.8, kExactTol);
    EXPECT_NEAR(
        t.weights_at(0.0)[emotion_index("surprise")], 0.5, kExactTol);  // held before its key
    try {
        read_emotion_track(dir + "bad_emotion_track.tsv");
        FAIL();
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("bad_emotion_track.tsv:2: 'glee'"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace oris::library
