// `oris stream` end to end: JSON-line events on stdin, one JSON line of weights per frame on
// stdout, errors naming the input line.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>
#include <vector>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/run_oris.h"

namespace {

namespace fs = std::filesystem;
using oris::test::Run;

const std::string kSamples = ORIS_SAMPLES_DIR;
const std::string kFace = " --rig " + kSamples + "/makehuman/rig.json --library " + kSamples +
                          "/makehuman/starter_library.json";

// Both write six significant digits (values 0..1).
constexpr double kSixDigits = 2e-6;

fs::path work() {
    static const fs::path p = oris::test::scratch_dir("oris_stream_cli_test");
    return p;
}

Run stream(const std::string& events, const std::string& args = "") {
    const auto in = work() / "events.jsonl";
    std::ofstream(in) << events;
    return oris::test::run_shell(std::string(ORIS_BINARY) + " stream" + kFace + " " + args + " < " + in.string(), work());
}

std::vector<nlohmann::json> lines(const std::string& out) {
    std::vector<nlohmann::json> v;
    std::istringstream s(out);
    std::string l;
    while (std::getline(s, l)) v.push_back(nlohmann::json::parse(l));
    return v;
}

// "hello" with ends given, a smile: one line per frame at n / fps, the 15 Oculus names.
TEST(OrisStream, WritesOneLineOfWeightsPerFrame) {
    const std::string ev =
        "{\"t\": 0.0, \"emotion\": \"happiness\", \"weight\": 0.5}\n"
        "{\"t\": 0.0, \"phone\": \"sil\", \"end\": 0.1}\n"
        "{\"t\": 0.1, \"phone\": \"HH\", \"end\": 0.18}\n"
        "\n"
        "{\"t\": 0.18, \"phone\": \"AA1\", \"end\": 0.4}\n"
        "{\"t\": 0.4, \"phone\": \"L\", \"duration\": 0.1}\n"
        "{\"t\": 0.5, \"viseme\": \"viseme_O\", \"end\": 0.7}\n";
    const auto r = stream(ev, "--fps 50");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto f = lines(r.out);
    ASSERT_EQ(f.size(), 35u);  // 0.7 s at 50 fps
    for (std::size_t i = 0; i < f.size(); ++i) {
        EXPECT_NEAR(f[i]["t"].get<double>(), static_cast<double>(i) / 50, 1e-9);
        ASSERT_EQ(f[i]["weights"].size(), 15u);
        double sum = 0;
        for (const auto& [name, w] : f[i]["weights"].items()) sum += w.get<double>();
        EXPECT_NEAR(sum, 1.0, 1e-5) << "frame " << i;  // the speech weights sum to w_V = 1
    }
    EXPECT_GT(f[15]["weights"]["viseme_aa"].get<double>(), 0.5);  // t = 0.3, inside AA
    EXPECT_GT(f[31]["weights"]["viseme_O"].get<double>(), 0.5);   // t = 0.62
}

// Every frame names the channels that are not muscles (eyelids, cheeks, lip tuck, tongue) as the
// glTF targets and the curves columns name them, with the values `oris animate` writes for the
// same phones: a blink, the smile's cheeks, /f/'s tuck, /th/'s tongue; --no-channels leaves them
// out, --no-blinks the blinks.
TEST(OrisStream, ChannelsAreWrittenAsOrisAnimateWritesThem) {
    const std::vector<std::tuple<double, double, std::string>> phones = {
        {0.0, 0.2, "sil"}, {0.2, 0.4, "f"}, {0.4, 0.6, "aa"}, {0.6, 0.8, "th"}, {0.8, 6.0, "sil"}};
    std::string ev = "{\"t\": 0, \"emotion\": \"happiness\", \"weight\": 1}\n";
    std::ofstream tsv(work() / "fath.tsv");
    std::ofstream(work() / "happy.tsv") << "0 happiness 1\n";
    for (const auto& [a, b, p] : phones) {
        ev += "{\"t\": " + std::to_string(a) + ", \"phone\": \"" + p + "\", \"end\": " + std::to_string(b) + "}\n";
        tsv << a << ' ' << b << ' ' << p << '\n';
    }
    tsv.close();
    const auto r = stream(ev);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto f = lines(r.out);
    const auto curves = work() / "fath.csv";
    const auto a = oris::test::run_shell(std::string(ORIS_BINARY) + " animate" + kFace + " --transcript " +
                                             (work() / "fath.tsv").string() + " --emotion-track " +
                                             (work() / "happy.tsv").string() + " --curves " + curves.string(),
                                         work());
    ASSERT_EQ(a.code, 0) << a.err;
    std::ifstream in(curves);
    std::string header, row;
    std::getline(in, header);
    std::vector<std::string> columns;
    {
        std::stringstream hs(header);
        for (std::string c; std::getline(hs, c, ',');) columns.push_back(c);
    }
    const std::vector<std::string> names = {"blink_l", "blink_r", "cheek_raise_l", "cheek_raise_r", "lip_tuck",
                                            "tongue_tip_up", "tongue_dental", "tongue_back_up", "tongue_low"};
    std::map<std::string, double> most;
    std::size_t i = 0;
    for (; std::getline(in, row); ++i) {
        ASSERT_LT(i, f.size());
        std::vector<std::string> cells;
        std::stringstream rs(row);
        for (std::string c; std::getline(rs, c, ',');) cells.push_back(c);
        ASSERT_EQ(f[i]["channels"].size(), names.size());
        for (const auto& n : names) {
            const auto at = std::find(columns.begin(), columns.end(), n) - columns.begin();
            ASSERT_LT(static_cast<std::size_t>(at), cells.size()) << n;
            const double streamed = f[i]["channels"][n].get<double>();
            EXPECT_NEAR(streamed, std::stod(cells[static_cast<std::size_t>(at)]), kSixDigits) << n << " frame " << i;
            most[n] = std::max(most[n], streamed);
        }
    }
    EXPECT_EQ(i, f.size());
    EXPECT_GT(most["blink_l"], 0.99);
    EXPECT_GT(most["cheek_raise_r"], 0.5);
    EXPECT_GT(most["lip_tuck"], 0.99);
    EXPECT_GT(most["tongue_dental"], 0.99);
    EXPECT_GT(most["tongue_low"], 0.5);
    const auto quiet = lines(stream(ev, "--no-blinks").out);
    for (const auto& q : quiet) EXPECT_LT(q["channels"]["blink_l"].get<double>(), 0.5);
    const auto none = lines(stream(ev, "--no-channels").out);
    ASSERT_FALSE(none.empty());
    EXPECT_FALSE(none[0].contains("channels"));
}

// Open phones (each until the next), the end event, contractions, DECtalk names.
TEST(OrisStream, OpenPhonesEndEventAndContractions) {
    const std::string ev =
        "{\"t\": 0.0, \"phone\": \"m\"}\n"
        "{\"t\": 0.1, \"phone\": \"aa\"}\n"
        "{\"t\": 0.3, \"end\": true}\n";
    const auto r = stream(ev, "--names dectalk --contractions --mode dynamics --json");
    ASSERT_EQ(r.code, 0) << r.err;
    // the frames, then the --json summary
    const auto end = r.out.find("\n{\n");
    ASSERT_NE(end, std::string::npos) << r.out;
    const auto f = lines(r.out.substr(0, end + 1));
    ASSERT_EQ(f.size(), 9u);  // 0.3 s at 30 fps
    EXPECT_EQ(f[0]["weights"].size(), 62u);
    EXPECT_EQ(f[0]["contractions"].size(), 26u);
    EXPECT_GT(f[2]["weights"]["m"].get<double>(), 0.5);  // t = 0.067: the closure
    const auto summary = nlohmann::json::parse(r.out.substr(end + 1));
    EXPECT_EQ(summary["frames"], 9);
    EXPECT_EQ(summary["events"], 3);
}

// With a look-ahead the frames come out early and --stats says how far they were from final.
TEST(OrisStream, LookAheadWritesEarlyFramesAndSaysHowFarOff) {
    const std::string ev =
        "{\"t\": 0.0, \"phone\": \"sil\"}\n"
        "{\"t\": 0.1, \"phone\": \"m\"}\n"
        "{\"t\": 0.2, \"phone\": \"aa\"}\n"
        "{\"t\": 0.4, \"phone\": \"sil\"}\n"
        "{\"t\": 0.6, \"end\": true}\n";
    const auto final_only = stream(ev, "--stats");
    ASSERT_EQ(final_only.code, 0) << final_only.err;
    EXPECT_NE(final_only.err.find("; 0 frames written before final"), std::string::npos) << final_only.err;
    const auto early = stream(ev, "--look-ahead 0 --stats");
    ASSERT_EQ(early.code, 0) << early.err;
    EXPECT_EQ(lines(early.out).size(), 18u);
    EXPECT_EQ(early.err.find("; 0 frames written before final"), std::string::npos) << early.err;
    EXPECT_NE(early.err.find("frames written before final, off by at most"), std::string::npos) << early.err;
    EXPECT_EQ(stream(ev, "--look-ahead -1").code, 1);
}

TEST(OrisStream, BadEventsNameTheLine) {
    const auto bad_phone = stream("{\"t\": 0, \"phone\": \"sil\", \"end\": 0.1}\n\n{\"t\": 0.1, \"phone\": \"XQ\"}\n");
    EXPECT_EQ(bad_phone.code, 1);
    EXPECT_NE(bad_phone.err.find("stdin:3"), std::string::npos) << bad_phone.err;
    EXPECT_NE(bad_phone.err.find("XQ"), std::string::npos) << bad_phone.err;
    const auto not_json = stream("{\"t\": 0, \"phone\": \"sil\"}\n{t: 1}\n");
    EXPECT_EQ(not_json.code, 1);
    EXPECT_NE(not_json.err.find("stdin:2: not JSON"), std::string::npos) << not_json.err;
    const auto order = stream("{\"t\": 0.5, \"phone\": \"sil\"}\n{\"t\": 0.2, \"phone\": \"aa\"}\n");
    EXPECT_EQ(order.code, 1);
    EXPECT_NE(order.err.find("stdin:2"), std::string::npos) << order.err;
    EXPECT_NE(order.err.find("time order"), std::string::npos) << order.err;
    const auto field = stream("{\"t\": 0.5, \"phone\": \"sil\", \"lenght\": 2}\n");
    EXPECT_NE(field.err.find("stdin:1: unknown field \"lenght\""), std::string::npos) << field.err;
    const auto emotion = stream("{\"t\": 0.5, \"emotion\": \"glee\"}\n");
    EXPECT_NE(emotion.err.find("stdin:1"), std::string::npos) << emotion.err;
    EXPECT_NE(emotion.err.find("glee"), std::string::npos) << emotion.err;
    const auto weight = stream("{\"t\": 0.5, \"weights\": {\"viseme_aa\": 1.5}}\n");
    EXPECT_NE(weight.err.find("outside [0, 1]"), std::string::npos) << weight.err;
    // an event past the frame limit (video-frames) is refused on its own line, not at the end
    const auto far = stream("{\"t\": 0, \"phone\": \"sil\"}\n{\"t\": 1e8, \"phone\": \"aa\"}\n");
    EXPECT_EQ(far.code, 1);
    EXPECT_NE(far.err.find("stdin:2: t = 100000000 s"), std::string::npos) << far.err;
    EXPECT_NE(far.err.find("video-frames"), std::string::npos) << far.err;
    const auto long_phone = stream("{\"t\": 0, \"phone\": \"aa\", \"duration\": 1e8}\n");
    EXPECT_EQ(long_phone.code, 1);
    EXPECT_NE(long_phone.err.find("stdin:1: the phone's end"), std::string::npos) << long_phone.err;
    const auto names = stream("", "--names arkit");
    EXPECT_EQ(names.code, 1);
    EXPECT_NE(names.err.find("dectalk or oculus"), std::string::npos) << names.err;
}

// Event text that is not UTF-8 is refused by the JSON parser on its line; an escaped NUL parses
// and names no phone, emotion or table name, and the message shows it as \x00 (not a raw NUL
// byte on stderr). With --json the error is still a JSON document.
TEST(OrisStream, EventTextThatIsNotUtf8OrHoldsANulNamesTheLine) {
    const auto latin1 = stream("{\"t\": 0, \"phone\": \"sil\"}\n{\"t\": 0.1, \"phone\": \"h\xe9\"}\n");
    EXPECT_EQ(latin1.code, 1);
    EXPECT_NE(latin1.err.find("stdin:2: not JSON"), std::string::npos) << latin1.err;
    const auto nul = stream("{\"t\": 0, \"phone\": \"a\\u0000a\"}\n");
    EXPECT_EQ(nul.code, 1);
    EXPECT_NE(nul.err.find("stdin:1: \"a\\x00a\" is not a phone"), std::string::npos) << nul.err;
    const auto key = stream("{\"t\": 0, \"phone\": \"sil\", \"x\\u0000\": 1}\n");
    EXPECT_NE(key.err.find("stdin:1: unknown field \"x\\x00\""), std::string::npos) << key.err;
    const auto emotion = stream("{\"t\": 0, \"emotion\": \"joy\\u0000\"}\n");
    EXPECT_NE(emotion.err.find("stdin:1: \"joy\\x00\" is not an emotion"), std::string::npos) << emotion.err;
    const auto json = stream("{\"t\": 0, \"phone\": \"h\xe9\"}\n", "--json");
    EXPECT_EQ(json.code, 1);
    const auto doc = nlohmann::json::parse(json.out, nullptr, false);
    ASSERT_FALSE(doc.is_discarded()) << json.out;
    EXPECT_EQ(doc["ok"], false);
    EXPECT_NE(doc["error"].get<std::string>().find("stdin:1: not JSON"), std::string::npos) << json.out;
}

// Found feeding the new fuzz_stream_events target by hand (its first 60-s run, 23,495 executions,
// was clean; the inputs are kept in tests/data/fuzz/stream_events/): a number past a double
// (1e400) made nlohmann-json throw out_of_range, which escaped bare with no line; a field of
// another kind of event ("weight" on a phone, "end" on an emotion) or both "end" and "duration"
// was silently dropped.
TEST(OrisStream, NumbersPastADoubleAndFieldsOfAnotherEventAreRefusedNamingTheLine) {
    const struct {
        std::string events, want;
    } cases[] = {
        {"{\"t\": 0, \"phone\": \"sil\"}\n{\"t\": 1e400, \"phone\": \"aa\"}\n", "stdin:2: not JSON"},
        {"{\"t\": 0, \"weights\": {\"viseme_aa\": 1e400}}\n", "stdin:1: not JSON"},
        {"{\"t\": 0, \"phone\": \"aa\", \"weight\": 3}\n", "stdin:1: \"weight\" belongs to an \"emotion\" event"},
        {"{\"t\": 0, \"emotion\": \"anger\", \"duration\": 1}\n", "stdin:1: \"duration\" belongs to a \"phone\""},
        {"{\"t\": 0, \"emotion\": \"anger\", \"end\": 2}\n", "stdin:1: \"end\" is true"},
        {"{\"t\": 0, \"phone\": \"aa\", \"end\": 0.5, \"duration\": 0.2}\n", "stdin:1: give a phone's \"end\" or its \"duration\""},
    };
    for (const auto& c : cases) {
        const auto r = stream(c.events);
        EXPECT_EQ(r.code, 1) << c.events;
        EXPECT_NE(r.err.find(c.want), std::string::npos) << c.want << "\n" << r.err;
        EXPECT_EQ(r.err.find("std::"), std::string::npos) << r.err;
    }
}

// Weight frames in (an OVRLipSync-style producer) come back out on the same names.
TEST(OrisStream, WeightFramesInWeightsOut) {
    const auto r = stream(
        "{\"t\": 0.0, \"weights\": {\"viseme_sil\": 1}}\n"
        "{\"t\": 0.2, \"weights\": {\"viseme_aa\": 0.8}}\n");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto f = lines(r.out);
    ASSERT_EQ(f.size(), 7u);  // to t = 0.2, the last frame's time (final, so written)
    EXPECT_NEAR(f[3]["weights"]["viseme_aa"].get<double>(), 0.4, 1e-6);  // t = 0.1: half way
    EXPECT_NEAR(f[3]["weights"]["viseme_sil"].get<double>(), 0.5, 1e-6);
}

}  // namespace
