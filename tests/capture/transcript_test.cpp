// Transcripts, the CMU dictionary, key postures and targets.json.

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "capture/key_postures.h"
#include "speech/labels.h"
#include "rig/vocab/errors.h"

namespace oris::capture {
namespace {

using namespace oris::speech;  // transcripts, labels, the dictionary

constexpr double kTimeTol = 1e-9;  // times are exact ratios
const std::filesystem::path kData = std::filesystem::path(ORIS_TEST_DATA_DIR) / "capture";

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
    const auto p = std::filesystem::temp_directory_path() / ("oris_capture_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(p) << text;
    return p;
}

TEST(Transcript, ReadsGridAlignInTicks) {
    const auto t = read_timed_labels(kData / "swwp2s.align");
    ASSERT_EQ(t.size(), 8u);
    EXPECT_EQ(t[1].label, "set");
    EXPECT_NEAR(t[1].start_s, 0.49, kTimeTol);
    EXPECT_NEAR(t[1].end_s, 0.77, kTimeTol);
    EXPECT_TRUE(is_pause_label(t[0].label));
}

TEST(Transcript, ReadsTsvInSeconds) {
    const auto p = write_temp("phones.tsv", "# comment\n0.0\t0.1\tsil\n0.1 0.25 P\n0.25\t0.4\tIY1\n");
    const auto t = phones_as_given(read_timed_labels(p));
    ASSERT_EQ(t.size(), 3u);
    EXPECT_EQ(t[1].label, "p");
    EXPECT_EQ(t[2].label, "iy");
    EXPECT_NEAR(t[2].end_s, 0.4, kTimeTol);
}

TEST(Transcript, BadLinesNameFileAndLine) {
    const auto p = write_temp("bad.tsv", "0.0 0.1 sil\n0.3 0.2 p\n");
    try {
        read_timed_labels(p);
        FAIL() << "expected InvalidInput";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("bad.tsv:2"), std::string::npos) << e.what();
    }
    EXPECT_THROW(read_timed_labels(write_temp("short.tsv", "0.0 sil\n")), InvalidInput);
    EXPECT_THROW(read_timed_labels(kData / "no_such.align"), IoError);
    EXPECT_THROW(phones_as_given(read_timed_labels(write_temp("w.tsv", "0 1 hello\n"))), InvalidInput);
}

TEST(Transcript, ReadsEveryFormatAnimateReads) {
    const auto speech = std::filesystem::path(ORIS_TEST_DATA_DIR) / "speech";
    const auto lab = read_phone_segments(speech / "hello.lab", LabelKind::Auto, kDefaultDictionaryPath);
    const auto grid = read_phone_segments(speech / "hello_long.TextGrid", LabelKind::Auto, kDefaultDictionaryPath);
    ASSERT_FALSE(lab.empty());
    ASSERT_EQ(grid.size(), lab.size());
    for (std::size_t i = 0; i < lab.size(); ++i) {
        EXPECT_EQ(grid[i].label, lab[i].label) << i;
        EXPECT_NEAR(grid[i].start_s, lab[i].start_s, 1e-6) << i;
    }
    EXPECT_EQ(lab[1].label, "hh") << "ARPAbet phones without stress";
    // a GRID .align is words, expanded with the dictionary
    const auto words = read_phone_segments(kData / "swwp2s.align", LabelKind::Auto, kDefaultDictionaryPath);
    EXPECT_EQ(words.size(), 18u);
    EXPECT_THROW(read_phone_segments(speech / "hello_rhubarb.json", LabelKind::Auto, kDefaultDictionaryPath),
                 InvalidInput);
}

TEST(Dictionary, ExpandsWordsWithSharedTimes) {
    const auto dict = PronouncingDictionary::read(kDefaultDictionaryPath);
    EXPECT_GT(dict.size(), 100000u);
    const auto with = dict.lookup("WITH", oris::speech::Stress::Drop);
    ASSERT_TRUE(with);
    EXPECT_EQ(*with, (std::vector<std::string>{"w", "ih", "dh"}));
    const auto phones = expand_to_phones(read_timed_labels(kData / "swwp2s.align"), dict);
    // sil, s eh t, w ay t, w ih dh, p iy, t uw, s uw n, sil
    ASSERT_EQ(phones.size(), 18u);
    EXPECT_EQ(phones[7].label, "w");
    EXPECT_NEAR(phones[7].start_s, 1.09, kTimeTol);
    // w ih dh: the vowel takes kVowelShare shares to each consonant's one (the timing policy)
    EXPECT_NEAR(phones[7].end_s, 1.09 + 0.13 / (2 + kVowelShare), kTimeTol);
    EXPECT_NEAR(phones[8].end_s, 1.09 + 0.13 * (1 + kVowelShare) / (2 + kVowelShare), kTimeTol);
    EXPECT_EQ(phones[10].label, "p");
    EXPECT_NEAR(phones[10].start_s, 1.22, kTimeTol);
    EXPECT_NEAR(phones[11].end_s, 1.44, kTimeTol);
    EXPECT_THROW(expand_to_phones({{0, 1, "qxzzyq"}}, dict), InvalidInput);
}

LipTrack synthetic_track() {
    // 10 frames at 10 fps; openness falls to 0 at frame 3, width shrinks to 40 at frame 7.
    LipTrack t;
    t.fps = 10;
    t.mm_per_px = 0.5;
    t.face_scale_px = 180;
    t.source = "synthetic";
    const double openness[10] = {5, 4, 2, 0, 3, 8, 6, 5, 5, 5};
    const double width[10] = {50, 50, 50, 50, 50, 52, 46, 40, 44, 50};
    for (int i = 0; i < 10; ++i) {
        LipFrame f;
        f.index = i;
        f.time_s = 0.1 * i;
        f.valid = i != 8;
        f.mm[LipDim::Openness] = openness[i];
        f.mm[LipDim::Width] = width[i];
        f.normalised[LipDim::Openness] = openness[i] / 90.0;
        t.frames.push_back(f);
    }
    return t;
}

TEST(KeyPostures, PicksTheExtremeOfEachSegment) {
    const auto track = synthetic_track();
    const std::vector<TimedLabel> phones = {
        {0.0, 0.05, "sil"}, {0.05, 0.45, "p"}, {0.45, 0.65, "aa"}, {0.65, 0.85, "uw"}, {0.91, 0.93, "t"}};
    const auto keys = key_postures(track, phones);
    ASSERT_EQ(keys.size(), 4u) << "silence has no key posture";
    EXPECT_EQ(keys[0].frame, 3) << "bilabial: minimum openness";
    EXPECT_EQ(keys[1].frame, 5) << "open vowel: maximum openness";
    EXPECT_EQ(keys[2].frame, 7) << "rounded: minimum width";
    EXPECT_EQ(keys[3].frame, 9) << "short segment: the valid frame nearest its middle";
}

TEST(KeyPostures, FindsTheSilentClosureBeforeAStopAfterAPause) {
    const auto track = synthetic_track();  // the closure (0 mm) at frame 3, t = 0.3 s
    // /p/ aligned at its release (0.35 s): after a pause its key is looked for up to
    // kSilentClosureLeadS earlier, in the pause; after a vowel it is not.
    const auto after_pause = key_postures(track, {{0.0, 0.35, "sil"}, {0.35, 0.55, "p"}});
    ASSERT_EQ(after_pause.size(), 1u);
    EXPECT_EQ(after_pause[0].frame, 3);
    const auto after_vowel = key_postures(track, {{0.0, 0.35, "aa"}, {0.35, 0.55, "p"}});
    ASSERT_EQ(after_vowel.size(), 2u);
    EXPECT_EQ(after_vowel[1].frame, 4);
    // Only closures look back: a rounded vowel after the pause keeps its own frames (the least
    // width of frames 4 and 5; frame 3, as narrow, is in the pause).
    const auto vowel = key_postures(track, {{0.0, 0.35, "sil"}, {0.35, 0.55, "uw"}});
    ASSERT_EQ(vowel.size(), 1u);
    EXPECT_EQ(vowel[0].frame, 4);
}

TEST(KeyPostures, PoolsPerPhoneAndWritesTargets) {
    const auto track = synthetic_track();
    const std::vector<TimedLabel> phones = {{0.05, 0.25, "p"}, {0.25, 0.45, "p"}, {0.45, 0.65, "aa"}};
    const auto targets = pool_targets(track, key_postures(track, phones));
    ASSERT_EQ(targets.size(), 2u);
    EXPECT_EQ(targets[1].phone, "p");
    EXPECT_EQ(targets[1].samples, 2);
    EXPECT_NEAR(*targets[1].mean_mm[LipDim::Openness], 1.0, kTimeTol);  // frames 2 (2 mm), 3 (0 mm)
    EXPECT_NEAR(*targets[1].spread_mm[LipDim::Openness], 1.0, kTimeTol);
    EXPECT_FALSE(targets[1].mean_mm[LipDim::Protrusion].has_value());

    const auto path = std::filesystem::temp_directory_path() / ("oris_capture_targets_" + std::to_string(::getpid()) + ".json");
    write_targets(path, track, targets);
    const auto j = nlohmann::json::parse(std::ifstream(path));
    EXPECT_EQ(j["format"], "oris-viseme-targets");
    EXPECT_EQ(j["version"], 1);
    EXPECT_EQ(j["phone_set"], "arpabet");
    EXPECT_NEAR(j["face_scale_mm"].get<double>(), 90.0, kTimeTol);
    EXPECT_EQ(j["targets"]["p"]["samples"], 2);
    EXPECT_EQ(j["targets"]["p"]["frames"], (std::vector<int>{2, 3}));
    EXPECT_TRUE(j["targets"]["p"]["mm"]["protrusion"].is_null());
    EXPECT_NEAR(j["targets"]["aa"]["mm"]["openness"].get<double>(), 8.0, kTimeTol);
    for (const auto& name : kLipDimNames) EXPECT_TRUE(j["targets"]["aa"]["normalised"].contains(std::string(name)));
    // every key posture, so `oris pool` can pool clips exactly
    ASSERT_EQ(j["targets"]["p"]["observations"].size(), 2u);
    EXPECT_EQ(j["targets"]["p"]["observations"][1]["frame"], 3);
    EXPECT_NEAR(j["targets"]["p"]["observations"][0]["mm"]["openness"].get<double>(), 2.0, kTimeTol);
    EXPECT_EQ(j["sources"].size(), 1u);
}

TEST(KeyPostures, Rules) {
    EXPECT_EQ(key_rule("m"), KeyRule::MinOpenness);
    EXPECT_EQ(key_rule("ay"), KeyRule::MaxOpenness);
    EXPECT_EQ(key_rule("w"), KeyRule::MinWidth);
    EXPECT_EQ(key_rule("iy"), KeyRule::MaxWidth);
    EXPECT_EQ(key_rule("t"), KeyRule::Middle);
}

// The key rule before the phone table, as a reference: it is now the rule of the phone's lip class.
KeyRule old_key_rule(const std::string& p) {
    auto in = [&](std::initializer_list<const char*> set) {
        return std::any_of(set.begin(), set.end(), [&](const char* s) { return p == s; });
    };
    if (in({"p", "b", "m", "f", "v"})) return KeyRule::MinOpenness;
    if (in({"aa", "ae", "ah", "ao", "aw", "ay", "eh", "er"})) return KeyRule::MaxOpenness;
    if (in({"w", "uw", "uh", "ow", "oy", "r", "sh", "zh", "ch", "jh"})) return KeyRule::MinWidth;
    if (in({"iy", "ih", "ey", "y"})) return KeyRule::MaxWidth;
    return KeyRule::Middle;
}

TEST(KeyPostures, RuleOfEveryArpabetPhoneIsItsLipClassRule) {
    for (const auto p : kArpabetPhones) EXPECT_EQ(key_rule(std::string(p)), old_key_rule(std::string(p))) << p;
    EXPECT_EQ(key_rule("sil"), KeyRule::Middle);
    EXPECT_EQ(key_rule("xx"), KeyRule::Middle);
}

}  // namespace
}  // namespace oris::capture
