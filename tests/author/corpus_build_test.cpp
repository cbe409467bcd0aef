// oris::author corpus builds (author/corpus_build.h) on bundled GRID clips: the library's
// observed visemes reach their pooled targets or are reported out of reach, the build is
// deterministic for any number of jobs, pooling halves equals pooling all, and bad clips are
// warned about by name while the others are still built.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "author/corpus_build.h"
#include "author/validate.h"
#include "author_support.h"
#include "library/viseme_library.h"
#include "rig/vocab/errors.h"

namespace oris::author {
namespace {

// A pooled viseme passes validation within this, or the build reports it out of reach (mm).
constexpr double kValidateToleranceMm = 1.0;

std::filesystem::path capture_data() { return oris::test::test_data() / "capture"; }
std::filesystem::path grid() { return oris::test::samples() / "grid"; }

std::vector<ClipSpec> two_clips() {
    return {{capture_data() / "swwp2s.mpg", capture_data() / "swwp2s.align", std::nullopt, ""},
            {grid() / "s1_lwwf7s.mpg", grid() / "s1_lwwf7s.align", std::nullopt, ""}};
}

CorpusOptions options_for(const std::string& face, int jobs) {
    CorpusOptions o;
    o.jobs = jobs;
    const auto starter = oris::test::samples() / face / "starter_library.json";
    o.build.base = BaseLibrary{library::read_library(starter), starter.string()};
    o.build.fill_uncovered = true;
    return o;
}

std::filesystem::path scratch() {
    const auto d = std::filesystem::temp_directory_path() / ("corpus_build_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
}

TEST(CorpusBuild, GridSentencesFromFileNames) {
    EXPECT_EQ(grid_sentence("id2_vcd_swwp2s.mpg").value_or(""), "set white with p two soon");
    EXPECT_EQ(grid_sentence("s1_bbas3a.mpg").value_or(""), "bin blue at s three again");
    EXPECT_EQ(grid_sentence("/x/lbax4n.mpg").value_or(""), "lay blue at x four now");
    EXPECT_FALSE(grid_sentence("holiday.mpg")) << "not GRID's grammar";
    EXPECT_FALSE(grid_sentence("xbax4n.mpg")) << "no command x";
    EXPECT_FALSE(grid_sentence("bbaw4n.mpg")) << "GRID has no letter w";
    EXPECT_EQ(talker_from_name("s1_bbas3a.mpg"), "s1");
    EXPECT_EQ(talker_from_name("s10_bbab8n.mpg"), "s10");
    EXPECT_EQ(talker_from_name("swwp2s.mpg"), "");
}

TEST(CorpusBuild, ManifestFieldsAndErrors) {
    const auto d = scratch();
    {
        std::ofstream m(d / "clips.tsv");
        m << "video\ttranscript\ttext\ttalker\n# a comment\na.mpg\t-\tbin blue\ts2\n/abs/b.mpg\tb.align\n";
    }
    const auto clips = read_manifest(d / "clips.tsv");
    ASSERT_EQ(clips.size(), 2u);
    EXPECT_EQ(clips[0].video, d / "a.mpg");
    EXPECT_FALSE(clips[0].transcript);
    EXPECT_EQ(clips[0].text.value_or(""), "bin blue");
    EXPECT_EQ(clips[0].talker, "s2");
    EXPECT_EQ(clips[1].video, "/abs/b.mpg");
    EXPECT_EQ(clips[1].transcript.value_or(""), d / "b.align");
    {
        std::ofstream m(d / "bad.tsv");
        m << "a.mpg\n\tb.align\n";
    }
    try {
        read_manifest(d / "bad.tsv");
        FAIL() << "an empty video field";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("bad.tsv:2"), std::string::npos) << e.what();
    }
}

// Each field goes on into JSON outputs and paths: one that is not UTF-8 (a Latin-1 name) or holds
// a NUL byte is refused naming the file, line and field (fuzz_manifest; the input kept in
// tests/data/fuzz/manifest/).
TEST(CorpusBuild, ManifestRefusesAFieldThatIsNotUtf8OrHoldsANul) {
    const auto d = scratch();
    const std::pair<std::string, std::string> cases[] = {
        {"video\n# Jos\xe9 in the comment is skipped\na.mpg\t-\tbin blue\tJos\xe9\n", ":3: field 4 (talker) is not UTF-8"},
        {"a.mpg\tb\xff.align\n", ":1: field 2 (transcript) is not UTF-8"},
        {std::string("a.mpg\0b.mpg\n", 12), ":1: field 1 (video) holds a NUL byte"},
    };
    for (const auto& [text, want] : cases) {
        {
            std::ofstream(d / "clips.tsv", std::ios::binary) << text;
        }
        try {
            (void)read_manifest(d / "clips.tsv");
            ADD_FAILURE() << "accepted " << want;
        } catch (const InvalidInput& e) {
            EXPECT_NE(std::string(e.what()).find((d / "clips.tsv").string() + want), std::string::npos) << e.what();
        }
    }
}

class CorpusBuildOnFace : public ::testing::TestWithParam<std::string> {};

TEST_P(CorpusBuildOnFace, TwoClipsReachTheirPooledTargetsAndJobsDoNotChangeTheLibrary) {
    const auto& face = test::rigged(GetParam());
    const auto one = build_from_clips(face, two_clips(), options_for(GetParam(), 1));
    const auto two = build_from_clips(face, two_clips(), options_for(GetParam(), 2));
    const auto again = build_from_clips(face, two_clips(), options_for(GetParam(), 1));
    const std::string text = library::library_to_json(one.report.library);
    EXPECT_EQ(text, library::library_to_json(two.report.library)) << "--jobs 1 and --jobs 2 differ";
    EXPECT_EQ(text, library::library_to_json(again.report.library)) << "the same build twice differs";

    ASSERT_EQ(one.clips.size(), 2u);
    for (const auto& c : one.clips) EXPECT_EQ(c.record.status, "used") << c.record.clip;
    EXPECT_EQ(one.pooled.sources.size(), 2u);
    ASSERT_GE(one.report.fitted.size(), 10u);
    const auto v = validate_library(one.report.library, face, kValidateToleranceMm);
    for (const auto& f : one.report.fitted) {
        const auto it = std::find_if(v.verdicts.begin(), v.verdicts.end(), [&](const auto& x) { return x.name == f.code; });
        ASSERT_NE(it, v.verdicts.end()) << f.code;
        EXPECT_TRUE(it->checked) << f.code;
        EXPECT_TRUE(it->pass || !f.out_of_reach.empty())
            << f.code << ": misses its pooled target by " << it->worst_mm << " mm and is not reported out of reach";
    }
    // every code is in the coverage table; filled codes are flagged, silence is not fitted
    const auto& cov = one.report.library.build->coverage;
    ASSERT_EQ(cov.size(), static_cast<std::size_t>(library::kVisemeCount));
    int filled = 0;
    for (const auto& r : cov) {
        if (r.method.rfind("filled", 0) == 0) {
            ++filled;
            EXPECT_EQ(r.observed, 0) << r.code;
        }
        if (r.observed > 0) {
            EXPECT_TRUE(r.residual_mm.has_value()) << r.code;
        }
    }
    EXPECT_GT(filled, 20) << "two clips leave most codes to be filled";
    EXPECT_EQ(cov[0].observed, 0);
    // the library reads back with its build record
    const auto d = scratch();
    library::write_library(d / "lib.json", one.report.library);
    const auto back = library::read_library(d / "lib.json");
    EXPECT_EQ(library::library_to_json(back), text);
}

TEST_P(CorpusBuildOnFace, PoolOfHalvesEqualsPoolOfAllClips) {
    const auto& face = test::rigged(GetParam());
    auto clips = two_clips();
    clips.push_back({grid() / "s1_bbas3a.mpg", grid() / "s1_bbas3a.align", std::nullopt, ""});
    clips.push_back({grid() / "s1_swav1a.mpg", grid() / "s1_swav1a.align", std::nullopt, ""});
    const auto all = build_from_clips(face, clips, options_for(GetParam(), 2));
    ASSERT_EQ(all.clips.size(), 4u);
    std::vector<fit::VisemeTargets> parts;
    std::vector<std::string> names;
    for (const auto& c : all.clips) {
        ASSERT_TRUE(c.targets) << c.record.status;
        parts.push_back(*c.targets);
        names.push_back(c.record.clip);
    }
    const auto a = fit::pool_viseme_targets({parts[0], parts[1]}, {names[0], names[1]});
    const auto b = fit::pool_viseme_targets({parts[2], parts[3]}, {names[2], names[3]});
    const auto d = scratch();
    fit::write_viseme_targets(d / "a.json", a);
    fit::write_viseme_targets(d / "b.json", b);
    fit::write_viseme_targets(d / "all.json", all.pooled);
    const auto halves = fit::pool_viseme_targets({fit::read_viseme_targets(d / "a.json"), fit::read_viseme_targets(d / "b.json")},
                                                 {"a.json", "b.json"});
    fit::write_viseme_targets(d / "halves.json", halves);
    std::ifstream x(d / "all.json"), y(d / "halves.json");
    const std::string sx((std::istreambuf_iterator<char>(x)), {}), sy((std::istreambuf_iterator<char>(y)), {});
    EXPECT_EQ(sx, sy);
}

INSTANTIATE_TEST_SUITE_P(Faces, CorpusBuildOnFace, ::testing::Values("mediapipe", "makehuman"));

TEST(CorpusBuild, BadClipsAreWarnedByNameAndTheOthersStillBuilt) {
    const auto d = scratch();
    // no face: a flat grey image
    {
        std::ofstream img(d / "noface.pgm", std::ios::binary);
        img << "P5\n64 48\n255\n" << std::string(64 * 48, '\x80');
    }
    // no audio and no transcript: the clip's video only, under a name that spells no sentence
    const auto noaudio = d / "mute_clip.mpg";
    const std::string cmd = "ffmpeg -loglevel error -y -i " + (capture_data() / "pwij3p.mpg").string() +
                            " -an -c:v copy " + noaudio.string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::vector<ClipSpec> clips = two_clips();
    clips.push_back({d / "noface.pgm", std::nullopt, std::string("bin blue"), ""});
    clips.push_back({noaudio, std::nullopt, std::nullopt, ""});
    // a transcript of another clip: durations differ
    clips.push_back({capture_data() / "lbax4n.mpg", oris::test::test_data() / "speech" / "hello.lab", std::nullopt, ""});
    const auto b = build_from_clips(test::rigged("makehuman"), clips, options_for("makehuman", 2));
    ASSERT_EQ(b.clips.size(), 5u);
    EXPECT_EQ(b.clips[0].record.status, "used");
    EXPECT_EQ(b.clips[1].record.status, "used");
    for (std::size_t i = 2; i < 5; ++i) {
        const auto& s = b.clips[i].record.status;
        EXPECT_EQ(s.rfind("warning: ", 0), 0u) << s;
        EXPECT_NE(s.find(clips[i].video.string()), std::string::npos) << "names the clip: " << s;
        EXPECT_FALSE(b.clips[i].targets);
    }
    EXPECT_NE(b.clips[4].record.status.find("another clip"), std::string::npos) << b.clips[4].record.status;
    EXPECT_EQ(b.pooled.sources.size(), 2u);
    EXPECT_EQ(b.report.library.build->clips.size(), 5u) << "the warnings are kept in the library";
}

}  // namespace
}  // namespace oris::author
