// The streaming animator (library/stream.h): fed the bundled transcripts in random chunks it
// equals the whole-transcript animator, frame by frame, as soon as each frame is final.

#include "library/stream.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "library/detail/passes.h"
#include "library/tongue.h"
#include "rig/vocab/errors.h"
#include "support/faces.h"

namespace oris::library {
namespace {

//! The bound: the stream equals the batch within this on every contraction.
constexpr double kStreamTol = 1e-9;
//! Weights summed back into contractions: the same products in another order (the dynamics
//! accumulate the rounding of 1-ms steps over the 3-s sentence).
constexpr double kSumTol = 1e-10;

int code(std::string_view c) { return viseme_index(c); }

const VisemeLibrary& makehuman_library() {
    static const auto lib = read_library(test::samples() / "makehuman" / "starter_library.json");
    return lib;
}

// Every bundled transcript the reader takes (phones and words; the bad_* files are error cases).
std::vector<std::filesystem::path> bundled_transcripts() {
    std::vector<std::filesystem::path> out;
    for (const auto& e : std::filesystem::directory_iterator(test::test_data() / "speech")) {
        const auto name = e.path().filename().string();
        if (name.rfind("bad_", 0) == 0 || e.path().extension() == ".md") continue;
        out.push_back(e.path());
    }
    out.push_back(test::test_data() / "capture" / "swwp2s.align");
    std::sort(out.begin(), out.end());
    return out;
}

speech::PhonemeTimeline read(const std::filesystem::path& p) {
    speech::TranscriptOptions o;
    if (p.filename().string().find("rhubarb") != std::string::npos)
        o.format = p.extension() == ".json" ? speech::TranscriptFormat::RhubarbJson
                                            : speech::TranscriptFormat::RhubarbTsv;
    return speech::read_transcript(p, o);
}

struct Mode {
    const char* name;
    TransitionMode mode;
    Interpolation interpolation;
};
const Mode kModes[] = {{"cubic", TransitionMode::Interpolate, Interpolation::MonotoneCubic},
                       {"linear", TransitionMode::Interpolate, Interpolation::Linear},
                       {"coarticulate", TransitionMode::Coarticulate, Interpolation::MonotoneCubic},
                       {"dynamics", TransitionMode::Dynamics, Interpolation::MonotoneCubic}};

AnimateOptions options(const Mode& m) {
    AnimateOptions o;
    o.mode = m.mode;
    o.interpolation = m.interpolation;
    o.fps = 30;
    return o;
}

void expect_equal(const Activations& a, const Activations& b, const std::string& where) {
    for (int p = 0; p < kActuatorCount; ++p)
        ASSERT_NEAR(a[p], b[p], kStreamTol) << where << " actuator " << kActuatorNames[static_cast<std::size_t>(p)];
}

struct Fed {
    int early = 0;  // frames compared before the stream ended
    int early_channels = 0;  // of which channels compared before the end
    int total = 0;
};

// Feeds `tl` in random chunks (closed phones), pulling every frame as soon as it is final, and a
// provisional frame beyond; then the rest after finish(). Compares with the batch frames.
Fed feed_in_chunks(const speech::PhonemeTimeline& tl, const EmotionTrack& mood, const AnimateOptions& o,
                   unsigned seed, const std::string& name) {
    const auto& lib = makehuman_library();
    const auto batch = animate(tl, lib, mood, o);
    StreamAnimator st(lib, o);
    for (const auto& k : mood.keys) st.push_emotion(k.time_s, k.emotion, k.weight);
    std::mt19937 rng(seed);
    Fed fed;
    std::size_t next = 0, next_channels = 0;
    const auto pull_final = [&] {
        while (next < batch.size() && batch[next].time_s <= st.final_until()) {
            expect_equal(st.contractions(batch[next].time_s), batch[next].contractions,
                         name + " frame " + std::to_string(next));
            ++next;
            ++fed.total;
            if (!st.finished()) ++fed.early;
        }
        // the channels that are not muscles: eyelids and blinks, cheeks, lip tuck, tongue
        while (next_channels < batch.size() && batch[next_channels].time_s <= st.channels_final_until()) {
            const auto c = st.channels(batch[next_channels].time_s);
            for (std::size_t k = 0; k < c.face.size(); ++k)
                ASSERT_NEAR(c.face[k], batch[next_channels].eyes[k], kStreamTol)
                    << name << " frame " << next_channels << " " << rig::kEyeActuatorNames[k];
            for (std::size_t k = 0; k < c.tongue.size(); ++k)
                ASSERT_NEAR(c.tongue[k], batch[next_channels].tongue[k], kStreamTol)
                    << name << " frame " << next_channels << " " << rig::kTongueActuatorNames[k];
            ++next_channels;
            if (!st.finished()) ++fed.early_channels;
        }
    };
    for (std::size_t i = 0; i < tl.phones.size();) {
        const std::size_t chunk = 1 + rng() % 4;
        for (std::size_t j = 0; j < chunk && i < tl.phones.size(); ++j, ++i)
            st.push_phone(tl.phones[i].start_s, tl.phones[i].end_s, tl.phones[i].code);
        pull_final();
        // a provisional pull beyond the final frames must not disturb the later final ones
        const double ahead = st.horizon() + std::uniform_real_distribution<double>(-0.2, 0.2)(rng);
        if (ahead > st.final_until() && ahead >= 0) (void)st.contractions(ahead);
    }
    st.finish();
    pull_final();
    EXPECT_EQ(next, batch.size()) << name;
    EXPECT_EQ(next_channels, batch.size()) << name;
    return fed;
}

TEST(StreamAnimator, EqualsTheBatchAnimatorOnEveryBundledTranscriptFedInRandomChunks) {
    EmotionTrack mood = read_emotion_track(test::test_data() / "library" / "emotion_track.tsv");
    int transcripts = 0;
    for (const auto& path : bundled_transcripts()) {
        const auto tl = read(path);
        ++transcripts;
        for (const auto& m : kModes)
            for (unsigned seed : {1u, 2u, 3u}) {
                const auto fed = feed_in_chunks(tl, mood, options(m), seed,
                                                path.filename().string() + " " + m.name);
                EXPECT_GT(fed.total, 0);
            }
    }
    EXPECT_GE(transcripts, 10);
}

// Every channel that is not a muscle moves in a stream as in the batch animator (the equality is
// in the test above): blinks close the lids, happiness raises the cheeks, /f/ tucks the lower lip,
// /th/ puts the tongue between the teeth; a stream of weight frames takes them from its visemes.
TEST(StreamAnimator, ChannelsBlinkSmileTuckAndMoveTheTongue) {
    const auto& lib = makehuman_library();
    AnimateOptions o;
    StreamAnimator st(lib, o);
    st.push_emotion(0.0, emotion_index("happiness"), 1.0);
    st.push_phone(0.0, 0.3, code("_"));
    st.push_phone(0.3, 0.5, code("f"));
    st.push_phone(0.5, 0.7, code("aa"));
    st.push_phone(0.7, 0.9, code("th"));
    st.push_phone(0.9, 12.0, code("_"));
    st.finish();
    std::array<double, rig::kEyeActuatorCount> most{};
    std::array<double, rig::kTongueActuatorCount> tongue{};
    for (double t = 0; t < 12.0; t += 1.0 / 30) {
        const auto c = st.channels(t);
        for (std::size_t k = 0; k < most.size(); ++k) most[k] = std::max(most[k], c.face[k]);
        for (std::size_t k = 0; k < tongue.size(); ++k) tongue[k] = std::max(tongue[k], c.tongue[k]);
    }
    EXPECT_GT(most[rig::kBlinkL], 0.99) << "a blink in 12 s";
    EXPECT_GT(most[rig::kCheekRaiseL], 0.3);
    EXPECT_NEAR(st.channels(0.4).face[rig::kLipTuck], 1.0, kStreamTol);
    EXPECT_NEAR(st.channels(0.8).tongue[rig::kTongueDental], 1.0, kStreamTol);
    EXPECT_GT(tongue[rig::kTongueLow], 0.5);
    AnimateOptions no;
    no.blinks = false;
    StreamAnimator quiet(lib, no);
    quiet.push_phone(0.0, 12.0, code("_"));
    quiet.finish();
    for (double t = 0; t < 12.0; t += 0.1) EXPECT_EQ(quiet.channels(t).face[rig::kBlinkL], 0.0);

    const auto table = oculus_morphs();
    StreamAnimator frames(lib, o);
    std::vector<double> w(table.names.size(), 0.0);
    w[static_cast<std::size_t>(table.find("viseme_FF"))] = 1.0;
    frames.push_weights(0.0, table, w);
    frames.push_weights(1.0, table, w);
    frames.finish();
    EXPECT_NEAR(frames.channels(0.5).face[rig::kLipTuck], 1.0, kStreamTol);
}

// On the 3-s GRID sentence every mode finalises frames while the phones are still arriving.
TEST(StreamAnimator, FinalisesFramesBeforeTheEnd) {
    const auto tl = read(test::test_data() / "capture" / "swwp2s.align");
    for (const auto& m : kModes) {
        const auto fed = feed_in_chunks(tl, {}, options(m), 7, std::string("swwp2s ") + m.name);
        EXPECT_GT(fed.early, fed.total / 3) << m.name;
        EXPECT_GT(fed.early_channels, fed.total / 3) << m.name << ": the channels too";
    }
}

// Phones whose end is the next one's start (a live feed), closed by finish(end).
TEST(StreamAnimator, OpenPhonesEndAtTheNextStart) {
    const auto tl = read(test::test_data() / "capture" / "swwp2s.align");
    for (const auto& m : kModes) {
        StreamAnimator st(makehuman_library(), options(m));
        for (const auto& p : tl.phones) st.push_phone(p.start_s, p.code);
        st.finish(tl.end_s());
        ASSERT_EQ(st.timeline().phones.size(), tl.phones.size());
        for (std::size_t i = 0; i < tl.phones.size(); ++i) {
            EXPECT_NEAR(st.timeline().phones[i].end_s, tl.phones[i].end_s, speech::kGapFillS);
            EXPECT_EQ(st.timeline().phones[i].code, tl.phones[i].code);
        }
        const auto batch = animate(st.timeline(), makehuman_library(), {}, options(m));
        for (std::size_t i = 0; i < batch.size(); ++i)
            expect_equal(st.contractions(batch[i].time_s), batch[i].contractions, m.name);
    }
}

// The dynamics restart from the beginning for a time before their state.
TEST(StreamAnimator, DynamicsPulledBackwardsStillEqualTheBatch) {
    const auto tl = read(test::test_data() / "speech" / "hello.lab");
    const auto o = options(kModes[3]);
    const auto batch = animate(tl, makehuman_library(), {}, o);
    StreamAnimator st(makehuman_library(), o);
    for (const auto& p : tl.phones) st.push_phone(p.start_s, p.end_s, p.code);
    st.finish();
    ASSERT_GT(batch.size(), 12u);
    for (std::size_t i : {std::size_t{12}, std::size_t{3}, std::size_t{7}, batch.size() - 1, std::size_t{0}})
        expect_equal(st.contractions(batch[i].time_s), batch[i].contractions, "frame " + std::to_string(i));
}

// The entry weights are what the frame is blended from: where no closure window and no clamp
// acts, the weights times the entries' contractions give the contractions (interpolation and
// dynamics are linear in the key targets); the viseme weights sum to w_V.
TEST(StreamAnimator, EntryWeightsRebuildTheContractionsAwayFromClosures) {
    const auto tl = read(test::test_data() / "capture" / "swwp2s.align");
    const auto& lib = makehuman_library();
    const auto keys = key_visemes(tl, lib);
    for (const Mode& m : {kModes[1], kModes[3]}) {
        auto o = options(m);
        o.speech_weight = 0.8;
        for (auto& r : o.limits.range) r = {-10.0, 10.0};
        StreamAnimator st(lib, o);
        st.push_emotion(0.0, emotion_index("happiness"), 0.3);
        for (const auto& p : tl.phones) st.push_phone(p.start_s, p.end_s, p.code);
        st.finish();
        int checked = 0;
        for (const double t : frame_times(tl.end_s(), o.fps)) {
            bool closure = false;
            for (const auto& k : keys)
                if (is_closure_code(k.code) && closure_window(k, t, o.closure_window_fraction, 0.5 / o.fps) > 0)
                    closure = true;
            const auto w = st.entry_weights(t);
            double speech = 0;
            for (int v = 0; v < kVisemeCount; ++v) {
                // interpolation blends two keys; critically damped dynamics may cross 0 a little
                if (m.mode == TransitionMode::Interpolate) {
                    EXPECT_GE(w[static_cast<std::size_t>(v)], 0.0);
                }
                speech += w[static_cast<std::size_t>(v)];
            }
            EXPECT_NEAR(speech, o.speech_weight, kSumTol) << m.name << " t " << t;
            if (closure) continue;
            Activations sum;
            for (int e = 0; e < kEntryCount; ++e) {
                const auto& c = e < kVisemeCount ? lib.visemes[static_cast<std::size_t>(e)].contractions
                                                 : lib.emotions[static_cast<std::size_t>(e - kVisemeCount)].contractions;
                for (int p = 0; p < kActuatorCount; ++p) sum[p] += w[static_cast<std::size_t>(e)] * c[p];
            }
            const auto a = st.contractions(t);
            for (int p = 0; p < kActuatorCount; ++p) ASSERT_NEAR(sum[p], a[p], 1e-9) << m.name << " t " << t;
            ++checked;
        }
        EXPECT_GT(checked, 20) << m.name;
    }
}

TEST(MorphNames, OculusSumsEachClassOnce) {
    const auto oc = oculus_morphs();
    ASSERT_EQ(oc.names.size(), 15u);
    EXPECT_EQ(oc.names.front(), "viseme_sil");
    EXPECT_EQ(oc.find("viseme_PP"), 1);
    for (int v = 0; v < kVisemeCount; ++v) {
        double col = 0;
        for (const auto& r : oc.rows) col += r[static_cast<std::size_t>(v)];
        EXPECT_EQ(col, 1.0) << kVisemeCodes[static_cast<std::size_t>(v)];
    }
    EntryWeights w{};
    w[static_cast<std::size_t>(code("p"))] = 0.25;
    w[static_cast<std::size_t>(code("m"))] = 0.5;
    std::vector<double> out;
    oc.weights(w, out);
    EXPECT_DOUBLE_EQ(out[1], 0.75);
    const auto dt = dectalk_morphs();
    EXPECT_EQ(dt.names.size(), static_cast<std::size_t>(kEntryCount));
    EXPECT_EQ(dt.names[kVisemeCount + 4], "happiness");
    EXPECT_THROW(morph_table("arkit"), InvalidInput);
}

// Weight frames (OVRLipSync-style): the speech is linear between frames, each frame the blend of
// its names' shapes; the morph weights come back as sent.
TEST(StreamAnimator, WeightFramesBlendTheNamedShapes) {
    const auto& lib = makehuman_library();
    const auto oc = oculus_morphs();
    AnimateOptions o;
    StreamAnimator st(lib, o);
    std::vector<double> a(15, 0.0), b(15, 0.0);
    a[static_cast<std::size_t>(oc.find("viseme_aa"))] = 1;
    b[static_cast<std::size_t>(oc.find("viseme_U"))] = 0.5;
    st.push_weights(0.0, oc, a);
    st.push_weights(1.0, oc, b);
    EXPECT_EQ(st.final_until(), 1.0);
    const auto shape_aa = morph_shape(oc, static_cast<std::size_t>(oc.find("viseme_aa")), lib);
    const auto shape_u = morph_shape(oc, static_cast<std::size_t>(oc.find("viseme_U")), lib);
    const auto c = st.contractions(0.5);
    for (int p = 0; p < kActuatorCount; ++p)
        EXPECT_NEAR(c[p], std::clamp(0.5 * shape_aa[p] + 0.25 * shape_u[p], 0.0, 1.0), kSumTol);
    std::vector<double> w;
    st.morph_weights(0.5, oc, w);
    EXPECT_NEAR(w[static_cast<std::size_t>(oc.find("viseme_aa"))], 0.5, kSumTol);
    EXPECT_NEAR(w[static_cast<std::size_t>(oc.find("viseme_U"))], 0.25, kSumTol);
    EXPECT_THROW(st.push_phone(1.2, 1.3, code("aa")), InvalidInput);
    EXPECT_THROW(st.push_weights(0.5, oc, a), InvalidInput);  // not after the previous frame
    EXPECT_THROW(st.push_weights(2.0, oc, std::vector<double>(3, 0.0)), InvalidInput);
}

TEST(StreamAnimator, BadEventsAreRefusedNamingTheTime) {
    StreamAnimator st(makehuman_library(), AnimateOptions{});
    st.push_phone(0.0, 0.5, code("aa"));
    try {
        st.push_phone(0.25, 0.6, code("m"));
        FAIL() << "overlap accepted";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("t = 0.25 s"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("overlaps"), std::string::npos) << e.what();
    }
    EXPECT_THROW(st.push_phone(0.7, 0.6, code("m")), InvalidInput);
    EXPECT_THROW(st.push_phone(std::nan(""), 0.6, code("m")), InvalidInput);
    EXPECT_THROW(st.push_phone(0.6, 0.7, 99), InvalidInput);
    EXPECT_THROW(st.push_emotion(0.6, 9, 0.5), InvalidInput);
    EXPECT_THROW(st.push_emotion(0.6, 0, 1.5), InvalidInput);
    st.push_phone(0.8, 0.9, code("m"));  // a gap: silence in between, as transcripts read
    ASSERT_EQ(st.timeline().phones.size(), 3u);
    EXPECT_EQ(st.timeline().phones[1].code, 0);
    st.finish();
    EXPECT_THROW(st.push_phone(1.0, 1.1, code("aa")), InvalidInput);
}

// Before any event the face is at rest; posing goes through the rig's deformer.
TEST(StreamAnimator, RestBeforeAnyPhoneAndPosedVertices) {
    const auto& face = test::face("makehuman");
    StreamAnimator st(makehuman_library(), AnimateOptions{});
    const auto rest = st.contractions(0.3);
    for (int p = 0; p < kActuatorCount; ++p)
        EXPECT_NEAR(rest[p], std::clamp(makehuman_library().visemes[0].contractions[p], 0.0, 1.0), kSumTol);
    st.push_phone(0.0, 0.2, code("aa"));
    st.finish();
    std::vector<glm::dvec3> posed;
    st.pose(0.1, *face.deformer, posed);
    const auto expect = face.deformer->pose(st.contractions(0.1));
    ASSERT_EQ(posed.size(), expect.size());
    for (std::size_t i = 0; i < posed.size(); ++i) EXPECT_EQ(posed[i], expect[i]);
}

}  // namespace
}  // namespace oris::library
