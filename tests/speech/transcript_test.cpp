#include "speech/transcript.h"

#include <unistd.h>

#include <gtest/gtest.h>

#include "rig/vocab/limits.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "library/viseme_library.h"
#include "rig/vocab/text.h"
#include "speech/formats/formats.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/utf8.h"

namespace oris::speech {
namespace {

namespace fs = std::filesystem;

//! Writers print times with 6 decimals; GRID quantises to 1/25000 s, HTK to 100 ns.
constexpr double kTsvTimeTolS = 1e-6;
constexpr double kGridTimeTolS = 0.5 / 25000.0 + 1e-9;

fs::path data(const std::string& f) { return fs::path(ORIS_TEST_DATA_DIR) / "speech" / f; }

TranscriptOptions with_format(TranscriptFormat f) {
    TranscriptOptions o;
    o.format = f;
    return o;
}

TranscriptOptions dectalk() {
    TranscriptOptions o;
    o.phone_set = PhoneSet::Dectalk;
    return o;
}

int code(std::string_view c) { return viseme_index(c); }

std::vector<int> codes(const PhonemeTimeline& t) {
    std::vector<int> out;
    for (const auto& p : t.phones) out.push_back(p.code);
    return out;
}

void expect_well_formed(const PhonemeTimeline& t, const std::string& what) {
    ASSERT_FALSE(t.phones.empty()) << what;
    EXPECT_DOUBLE_EQ(t.phones.front().start_s, 0.0) << what;
    for (std::size_t i = 0; i < t.phones.size(); ++i) {
        const auto& p = t.phones[i];
        ASSERT_TRUE(std::isfinite(p.start_s) && std::isfinite(p.end_s)) << what;
        ASSERT_LE(p.start_s, p.end_s) << what << " phone " << i;
        ASSERT_GE(p.code, 0);
        ASSERT_LT(p.code, kVisemeCount);
        if (i > 0) {
            ASSERT_NEAR(p.start_s, t.phones[i - 1].end_s, 1e-6) << what << " gap at " << i;
        }
    }
}

// "hello world": sil HH AH0 L OW1 W ER1 L D sil, with a words tier where the format has one.
const std::vector<int>& hello_codes() {
    static const std::vector<int> c = {0,
                                       code("hx"),
                                       code("ax"),
                                       code("ll"),
                                       code("ow"),
                                       code("w"),
                                       code("rr"),
                                       code("lx"),
                                       code("d"),
                                       0};
    return c;
}

TEST(Transcript, HtkLabIn100ns) {
    const auto t = read_transcript(data("hello.lab"));
    expect_well_formed(t, "hello.lab");
    EXPECT_EQ(codes(t), hello_codes());
    EXPECT_NEAR(t.phones[1].start_s, 0.2, 1e-12);
    EXPECT_NEAR(t.end_s(), 1.2, 1e-12);
}

TEST(Transcript, TextGridLongAndShortAgree) {
    const auto a = read_transcript(data("hello_long.TextGrid"));
    const auto b = read_transcript(data("hello_short.TextGrid"));
    expect_well_formed(a, "long");
    expect_well_formed(b, "short");
    EXPECT_EQ(codes(a), hello_codes());
    EXPECT_EQ(codes(b), hello_codes());
    for (std::size_t i = 0; i < a.phones.size(); ++i)
        EXPECT_NEAR(a.phones[i].end_s, b.phones[i].end_s, 1e-12);
}

TEST(Transcript, MfaJsonFillsSilence) {
    const auto t = read_transcript(data("hello_mfa.json"));
    expect_well_formed(t, "mfa");
    EXPECT_EQ(codes(t), hello_codes());  // the leading and trailing gaps become silence
}

TEST(Transcript, RhubarbShapes) {
    const auto a =
        read_transcript(data("hello_rhubarb.tsv"), with_format(TranscriptFormat::RhubarbTsv));
    const auto b = read_transcript(data("hello_rhubarb.json"));
    expect_well_formed(a, "rhubarb tsv");
    expect_well_formed(b, "rhubarb json");
    ASSERT_EQ(a.phones.size(), 10u);
    ASSERT_EQ(b.phones.size(), 10u);
    EXPECT_EQ(a.phones[4].code, code("uw"));  // F, puckered
    EXPECT_EQ(codes(a), codes(b));
    EXPECT_EQ(a.phones.back().start_s, a.phones.back().end_s);  // the TSV's last cue has no length
    for (char s : std::string("ABCDEFGHX")) {
        const auto c = rhubarb_shape_code(std::string(1, s));
        ASSERT_TRUE(c);
        EXPECT_EQ(rhubarb_shape(*c), s) << s;  // shape -> code -> shape
    }
}

TEST(Transcript, GridAlignWordsExpandWithTheCmuDictionary) {
    const auto t = read_transcript(data("bbaf2n.align"));
    expect_well_formed(t, "align");
    // bin = B IH N: the first word's phones share 0.5 .. 0.72 s
    EXPECT_EQ(t.phones[1].code, code("b"));
    EXPECT_EQ(t.phones[2].code, code("ih"));
    EXPECT_EQ(t.phones[3].code, code("n"));
    EXPECT_NEAR(t.phones[1].start_s, 0.5, 1e-9);
    EXPECT_NEAR(t.phones[3].end_s, 0.72, 1e-9);
    // the vowel takes kVowelShare consonant shares: 0.22 s * 1.5 / 3.5
    EXPECT_NEAR(
        t.phones[2].end_s - t.phones[2].start_s, 0.22 * kVowelShare / (2 + kVowelShare), 1e-9);
    // f = EH F, "two" = T UW
    bool saw_f = false;
    for (const auto& p : t.phones) saw_f |= p.code == code("f");
    EXPECT_TRUE(saw_f);
    EXPECT_NEAR(t.end_s(), 2.4, 1e-9);
}

TEST(Transcript, TimitTsvMergesClosures) {
    const auto t = read_transcript(data("bob_timit.tsv"));
    expect_well_formed(t, "timit");
    EXPECT_EQ(codes(t), (std::vector<int>{0, code("b"), code("aa"), code("b"), 0}));
    EXPECT_NEAR(t.phones[1].start_s, 0.15, 1e-12);  // b starts with its closure
}

TEST(Transcript, WordLevelTsv) {
    const auto t = read_transcript(data("words.tsv"));
    expect_well_formed(t, "words.tsv");
    // moving = M UW V IH NG
    EXPECT_EQ(t.phones[1].code, code("m"));
    EXPECT_EQ(t.phones[2].code, code("uw"));
    EXPECT_EQ(t.phones[3].code, code("v"));
}

TEST(Transcript, EveryWriterRoundTrips) {
    const auto original = read_transcript(data("hello_long.TextGrid"));
    for (auto f : {TranscriptFormat::HtkLab,
                   TranscriptFormat::TextGrid,
                   TranscriptFormat::TextGridShort,
                   TranscriptFormat::MfaJson,
                   TranscriptFormat::GridAlign,
                   TranscriptFormat::Tsv}) {
        const std::string text = format_transcript(original, f);
        TranscriptOptions o;
        o.phone_set = PhoneSet::Dectalk;
        o.level = TranscriptLevel::Phones;
        const auto back = parse_transcript(text, "written", f, o);
        const double tol = f == TranscriptFormat::GridAlign ? kGridTimeTolS : kTsvTimeTolS;
        ASSERT_EQ(codes(back), codes(original)) << static_cast<int>(f);
        for (std::size_t i = 0; i < back.phones.size(); ++i) {
            EXPECT_NEAR(back.phones[i].start_s, original.phones[i].start_s, tol);
            EXPECT_NEAR(back.phones[i].end_s, original.phones[i].end_s, tol);
        }
        // writing what was read back gives the same text
        EXPECT_EQ(format_transcript(back, f), text) << static_cast<int>(f);
    }
    // the TSV declares its phone set, so auto-detection reads it back too
    const auto tsv = parse_transcript(
        format_transcript(original, TranscriptFormat::Tsv), "w.tsv", TranscriptFormat::Tsv);
    EXPECT_EQ(codes(tsv), codes(original));
}

TEST(Transcript, EverySampleFileRoundTripsThroughItsOwnFormat) {
    const std::pair<const char*, TranscriptFormat> samples[] = {
        {"hello.lab", TranscriptFormat::HtkLab},
        {"hello_long.TextGrid", TranscriptFormat::TextGrid},
        {"hello_short.TextGrid", TranscriptFormat::TextGridShort},
        {"hello_mfa.json", TranscriptFormat::MfaJson},
        {"hello_rhubarb.tsv", TranscriptFormat::RhubarbTsv},
        {"hello_rhubarb.json", TranscriptFormat::RhubarbJson},
        {"bbaf2n.align", TranscriptFormat::GridAlign},
        {"bob_timit.tsv", TranscriptFormat::Tsv},
        {"words.tsv", TranscriptFormat::Tsv},
        {"silence.lab", TranscriptFormat::HtkLab}};
    for (const auto& [file, format] : samples) {
        const auto original = read_transcript(data(file), with_format(format));
        const bool shapes =
            format == TranscriptFormat::RhubarbTsv || format == TranscriptFormat::RhubarbJson;
        TranscriptOptions o;
        o.level = TranscriptLevel::Phones;
        if (!shapes) o.phone_set = PhoneSet::Dectalk;
        const auto back = parse_transcript(format_transcript(original, format), file, format, o);
        const double tol = format == TranscriptFormat::GridAlign ? kGridTimeTolS : kTsvTimeTolS;
        ASSERT_GE(back.phones.size(), original.phones.size()) << file;
        for (std::size_t i = 0; i < original.phones.size(); ++i) {
            const int expect =
                shapes ? *rhubarb_shape_code(std::string(1, rhubarb_shape(original.phones[i].code)))
                       : original.phones[i].code;
            EXPECT_EQ(back.phones[i].code, expect) << file << " " << i;
            EXPECT_NEAR(back.phones[i].start_s, original.phones[i].start_s, tol) << file;
            EXPECT_NEAR(back.phones[i].end_s, original.phones[i].end_s, tol) << file;
        }
    }
}

TEST(Transcript, RhubarbWritersRoundTripTheirShapes) {
    const auto original = read_transcript(data("hello_rhubarb.json"));
    for (auto f : {TranscriptFormat::RhubarbTsv, TranscriptFormat::RhubarbJson}) {
        const std::string text = format_transcript(original, f);
        const auto back = parse_transcript(text, "w", f);
        // the TSV gains a final zero-length X cue marking the end
        ASSERT_GE(back.phones.size(), original.phones.size());
        for (std::size_t i = 0; i < original.phones.size(); ++i) {
            EXPECT_EQ(back.phones[i].code, original.phones[i].code);
            EXPECT_NEAR(back.phones[i].start_s, original.phones[i].start_s, kTsvTimeTolS);
            EXPECT_NEAR(back.phones[i].end_s, original.phones[i].end_s, kTsvTimeTolS);
        }
    }
}

TEST(Transcript, WritingIsAtomic) {
    const fs::path p = fs::temp_directory_path() / ("oris_transcript_test_" + std::to_string(::getpid()) + ".lab");
    const auto t = read_transcript(data("hello.lab"));
    write_transcript(p, t, TranscriptFormat::HtkLab);
    EXPECT_EQ(codes(read_transcript(p, dectalk())), codes(t));
    EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
    fs::remove(p);
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST(Transcript, MalformedFilesNameTheLine) {
    EXPECT_NE(error_of([] { read_transcript(data("bad_overlap.lab")); }).find("bad_overlap.lab:3:"),
              std::string::npos);
    EXPECT_NE(
        error_of([] { read_transcript(data("bad_number.tsv")); }).find("bad_number.tsv:2: end"),
        std::string::npos);
    EXPECT_NE(error_of([] {
                  read_transcript(data("bad_word.align"));
              }).find("bad_word.align:2: word 'zzxqv' is not in the pronouncing dictionary"),
              std::string::npos);
    const auto parse = [](const std::string& text, TranscriptFormat f) {
        return error_of([&] { parse_transcript(text, "x", f); });
    };
    EXPECT_NE(parse("0 100 sil\n100 50 AA\n", TranscriptFormat::HtkLab).find("x:2: end"),
              std::string::npos);
    EXPECT_NE(parse("0 100\n", TranscriptFormat::HtkLab).find("x:1: expected 'start end label'"),
              std::string::npos);
    EXPECT_NE(
        parse("0.0\tA\n0.5\tQ\n", TranscriptFormat::RhubarbTsv).find("x:2: 'Q' is not a Rhubarb"),
        std::string::npos);
    const std::string tsv_error =
        parse("0 0.1 sil\n0.1 0.2 AA\n0.2 0.3 XQ\n", TranscriptFormat::Tsv);
    EXPECT_NE(tsv_error.find("x:3"), std::string::npos) << tsv_error;
    // TextGrid: the bad interval's line
    std::string grid =
        "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n1\n<exists>\n1\n"
        "\"IntervalTier\"\n\"phones\"\n0\n1\n2\n0\n0.5\n\"AA\"\n0.7\n0.6\n\"B\"\n";
    EXPECT_NE(parse(grid, TranscriptFormat::TextGrid).find("x:16"), std::string::npos);
    grid =
        "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n1\n<exists>\n1\n"
        "\"IntervalTier\"\n\"phones\"\n0\n1\n2\n0\nsoon\n";
    const std::string grid_error = parse(grid, TranscriptFormat::TextGrid);
    EXPECT_NE(grid_error.find("x:14"), std::string::npos) << grid_error;
    // JSON: the field
    EXPECT_NE(parse(R"({"tiers": {"phones": {"entries": [[0, 0.1, "AA"], [0.1, "x", "B"]]}}})",
                    TranscriptFormat::MfaJson)
                  .find("tiers.phones.entries[1][1]"),
              std::string::npos);
    EXPECT_NE(parse(R"({"mouthCues": [{"start": 0, "end": 1}]})", TranscriptFormat::RhubarbJson)
                  .find("mouthCues[0].value: missing"),
              std::string::npos);
    EXPECT_THROW(read_transcript(data("no_such_file.lab")), IoError);
}

// The defect of issue 16: a GRID end time of 99999999999999999999 made `oris animate` fail with
// std::bad_alloc and no file name. Times, entries and labels are bounded (rig/vocab/limits.h).
TEST(Transcript, HugeTimesEntriesAndDepthAreRefusedNamingTheFile) {
    const std::string m = error_of([] { read_transcript(data("bad_huge_end.align")); });
    EXPECT_NE(m.find("bad_huge_end.align:2: end time of a transcript, in seconds, is too large"), std::string::npos) << m;
    EXPECT_NE(m.find("--limit transcript-seconds=N"), std::string::npos) << m;
    const auto parse = [](const std::string& text, TranscriptFormat f) {
        return error_of([&] { parse_transcript(text, "x", f); });
    };
    EXPECT_NE(parse("0 1e30 AA\n", TranscriptFormat::Tsv).find("x:1: end time"), std::string::npos);
    EXPECT_NE(parse(R"({"tiers": {"phones": {"entries": [[0, 1e30, "AA"]]}}})", TranscriptFormat::MfaJson)
                  .find("x: tiers.phones.entries[0]"),
              std::string::npos);
    EXPECT_NE(parse(std::string(100000, '[') + std::string(100000, ']'), TranscriptFormat::MfaJson)
                  .find("x: JSON nested deeper than"),
              std::string::npos);
    EXPECT_NE(parse("0 0.1 " + std::string(5000, 'a') + "\n", TranscriptFormat::Tsv).find("x:1: label"),
              std::string::npos);
    const auto before = limit(Limit::TranscriptEntries);
    set_limit(Limit::TranscriptEntries, 2);
    const std::string many = parse("0 0.1 AA\n0.1 0.2 B\n0.2 0.3 AA\n", TranscriptFormat::Tsv);
    set_limit(Limit::TranscriptEntries, before);
    EXPECT_NE(many.find("x: entries of a transcript is 3, above the limit of 2"), std::string::npos) << many;
}

// Labels go on into outputs (transcripts written back, JSON curves, reports): every format's
// labels must be UTF-8 without NUL, refused naming the file and line (the field for JSON) and
// showing the bytes. A JSON format's own parser refuses a raw byte that is not UTF-8 (naming the
// file); an escaped \u0000 parses, and is refused as a label.
TEST(Transcript, ALabelThatIsNotUtf8OrHoldsANulIsRefusedNamingTheLine) {
    const auto parse = [](const std::string& text, TranscriptFormat f) {
        return error_of([&] { parse_transcript(text, "x", f); });
    };
    const std::string latin1 = "h\xe9";           // Latin-1 e acute
    const std::string nul("a\0b", 3);
    const std::string grid_head =
        "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n1\n<exists>\n1\n"
        "\"IntervalTier\"\n\"phones\"\n0\n1\n2\n0\n0.5\n\"AA\"\n0.5\n1\n\"";
    const struct {
        TranscriptFormat format;
        std::string text, want;
    } cases[] = {
        {TranscriptFormat::HtkLab, "0 1000000 sil\n1000000 3000000 " + latin1 + "\n", "x:2: label is not UTF-8 text ('h\\xE9')"},
        {TranscriptFormat::HtkLab, "0 1000000 " + nul + "\n", "x:1: label holds a NUL byte ('a\\x00b')"},
        {TranscriptFormat::GridAlign, "0 2500 sil\n2500 5000 " + latin1 + "\n", "x:2: label is not UTF-8 text"},
        {TranscriptFormat::Tsv, "0 0.1 sil\n0.1 0.2 AA\n0.2 0.3 " + latin1 + "\n", "x:3: label is not UTF-8 text"},
        {TranscriptFormat::Tsv, "0 0.1 " + nul + "\n", "x:1: label holds a NUL byte"},
        {TranscriptFormat::RhubarbTsv, "0.0\tA\n0.5\t" + latin1 + "\n", "x:2: label is not UTF-8 text"},
        {TranscriptFormat::TextGrid, grid_head + latin1 + "\"\n", "x:16: label is not UTF-8 text"},
        {TranscriptFormat::MfaJson, R"({"tiers": {"phones": {"entries": [[0, 0.1, "AA"], [0.1, 0.2, "a\u0000b"]]}}})",
         "x: tiers.phones.entries[1]: label holds a NUL byte"},
        {TranscriptFormat::MfaJson, "{\"tiers\": {\"phones\": {\"entries\": [[0, 0.1, \"" + latin1 + "\"]]}}}",
         "x: not valid JSON"},
        {TranscriptFormat::RhubarbJson, R"({"mouthCues": [{"start": 0, "end": 1, "value": "A\u0000"}]})",
         "x: mouthCues[0]: label holds a NUL byte"},
        {TranscriptFormat::RhubarbJson, "{\"mouthCues\": [{\"start\": 0, \"end\": 1, \"value\": \"" + latin1 + "\"}]}",
         "x: not valid JSON"},
    };
    for (const auto& c : cases) {
        const std::string m = parse(c.text, c.format);
        EXPECT_NE(m.find(c.want), std::string::npos) << c.want << "\n  got: " << m;
        EXPECT_TRUE(is_utf8(m) || c.want == "x: not valid JSON") << "the message shows the bytes as \\xNN: " << m;
    }
    // read_transcript_labels (capture's word timing) holds its labels to the same
    const fs::path f = fs::temp_directory_path() / ("oris-utf8-" + std::to_string(::getpid()) + ".align");
    {
        std::ofstream(f, std::ios::binary) << "0 2500 sil\n2500 5000 Jos\xe9\n";
    }
    const std::string m = error_of([&] { (void)read_transcript_labels(f); });
    fs::remove(f);
    EXPECT_NE(m.find(f.string() + ":2: label is not UTF-8 text ('Jos\\xE9')"), std::string::npos) << m;
}

TEST(Transcript, SilenceOnly) {
    const auto t = read_transcript(data("silence.lab"));
    for (const auto& p : t.phones) EXPECT_EQ(p.code, 0);
    EXPECT_NEAR(t.end_s(), 1.0, 1e-12);
}

}  // namespace
}  // namespace oris::speech

namespace oris::speech {
namespace {

// Every format of the registry: write a timeline, read it back, the same timeline (Rhubarb
// formats: the same mouth shapes, a shape standing for its code).
TEST(Transcript, EveryRegisteredFormatRoundTrips) {
    const auto original = read_transcript(data("hello_long.TextGrid"));
    for (const auto& c : formats::transcript_formats()) {
        const bool shapes =
            c.format == TranscriptFormat::RhubarbTsv || c.format == TranscriptFormat::RhubarbJson;
        TranscriptOptions o;
        o.level = TranscriptLevel::Phones;
        if (!shapes) o.phone_set = PhoneSet::Dectalk;
        EXPECT_EQ(parse_transcript_format(c.name), c.format) << c.name;
        const auto back = parse_transcript(format_transcript(original, c.format), "w", c.format, o);
        const double tol = c.format == TranscriptFormat::GridAlign ? kGridTimeTolS : kTsvTimeTolS;
        ASSERT_GE(back.phones.size(), original.phones.size()) << c.name;
        ASSERT_LE(back.phones.size(), original.phones.size() + (shapes ? 1 : 0)) << c.name;
        for (std::size_t i = 0; i < original.phones.size(); ++i) {
            const int expect =
                shapes ? *rhubarb_shape_code(std::string(1, rhubarb_shape(original.phones[i].code)))
                       : original.phones[i].code;
            EXPECT_EQ(back.phones[i].code, expect) << c.name << " " << i;
            EXPECT_NEAR(back.phones[i].start_s, original.phones[i].start_s, tol) << c.name;
            EXPECT_NEAR(back.phones[i].end_s, original.phones[i].end_s, tol) << c.name;
        }
        for (const auto e : c.extensions) {
            if (e.empty()) continue;
            std::string file = "x";
            file.append(e);
            EXPECT_EQ(format_from_path(file), c.format) << e;
        }
    }
}

// The labels entry point reads every format as written (capture's reader).
TEST(Transcript, LabelsOfEveryFormat) {
    const auto lab = read_transcript_labels(data("hello.lab"));
    EXPECT_FALSE(lab.words);
    ASSERT_FALSE(lab.labels.empty());
    const auto grid = read_transcript_labels(data("hello_long.TextGrid"));
    EXPECT_FALSE(grid.words) << "the phones tier";
    EXPECT_EQ(grid.labels.size(), lab.labels.size());
    for (std::size_t i = 0; i < lab.labels.size(); ++i) {
        EXPECT_NEAR(grid.labels[i].start_s, lab.labels[i].start_s, kTsvTimeTolS);
        // TextGrid writes silence as an empty interval
        const std::string g = grid.labels[i].label.empty() ? "sil" : to_lower_ascii(grid.labels[i].label);
        EXPECT_EQ(g, to_lower_ascii(lab.labels[i].label)) << i;
    }
    EXPECT_TRUE(read_transcript_labels(data("bbaf2n.align")).words);
    EXPECT_THROW(read_transcript_labels(data("hello_rhubarb.json")), InvalidInput);
    EXPECT_THROW(read_transcript_labels(data("bad_overlap.lab")), InvalidInput);
}

}  // namespace
}  // namespace oris::speech

namespace oris::speech {
namespace {

// The one timing policy: capture's ARPAbet segments and animate's DECtalk phones of the same words
// put every boundary at the same place; a merged DECtalk phone spans exactly its inputs' segments.
TEST(Transcript, CaptureAndAnimateCutWordsAtTheSameBoundaries) {
    const auto& dict = PronouncingDictionary::cmu();
    // merges: cute (Y UW -> yu), beer (IH R -> ir), fire (rx), width (dz), bottle, water, sure
    const std::vector<std::string> list = {"cute", "beer", "fire", "width", "bottle", "water",
                                           "sure", "set", "white", "soon", "news", "poor"};
    std::vector<TimedLabel> labels;
    std::vector<TimedWord> words;
    double t = 0.1;
    for (const auto& w : list) {
        labels.push_back({t, t + 0.37, w});
        words.push_back({t, t + 0.37, w, 0});
        t += 0.41;
    }
    const auto segments = expand_to_phones(labels, dict);
    const auto tl = expand_words(words, dict, "words");
    std::size_t merged = 0;
    for (const auto& p : tl.phones) {
        // the segments inside the phone tile it exactly
        std::size_t first = segments.size(), last = 0;
        for (std::size_t i = 0; i < segments.size(); ++i)
            if (segments[i].start_s >= p.start_s && segments[i].end_s <= p.end_s) {
                first = std::min(first, i);
                last = i;
            }
        ASSERT_LT(first, segments.size()) << p.label;
        EXPECT_EQ(segments[first].start_s, p.start_s) << p.label;
        EXPECT_EQ(segments[last].end_s, p.end_s) << p.label;
        merged += last > first;
    }
    EXPECT_GE(merged, 3u) << "the list has merging words";
    // and every segment boundary inside a word is a phone boundary unless a merge hides it
    std::size_t hidden = 0;
    for (const auto& s : segments) {
        const bool is_boundary = std::any_of(tl.phones.begin(), tl.phones.end(), [&](const TimedPhone& p) {
            return p.start_s == s.start_s;
        });
        hidden += !is_boundary;
    }
    EXPECT_EQ(hidden, merged);
}

}  // namespace
}  // namespace oris::speech
