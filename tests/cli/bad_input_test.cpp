// The bad-input table (issue 16, README "Hostile input"): malformed, hostile and oversized files
// handed to every reader through the commands that read them. Each case must exit 1 (bad input)
// or 2 (usage) with a message naming the file (or the option), never die of a signal, and never
// leave the output or a temporary file behind. With ORIS_BAD_INPUT_TABLE=FILE the test also
// writes the table (case, command, exit code, first line of the message) as Markdown.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/run_oris.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSamples = ORIS_SAMPLES_DIR;
const fs::path kData = ORIS_TEST_DATA_DIR;

fs::path work() {
    static const fs::path p = oris::test::scratch_dir("oris_bad_input_test");
    return p;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

// Writes `text` as work()/name and returns the path.
std::string file(const std::string& name, const std::string& text) {
    const fs::path p = work() / "in" / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
}

std::string nested(int depth) {
    return std::string(static_cast<std::size_t>(depth), '[') + std::string(static_cast<std::size_t>(depth), ']');
}

const std::string kMesh = (kSamples / "mediapipe" / "canonical_face_model_open_mouth.obj").string();
const std::string kLandmarks = (kSamples / "mediapipe" / "landmarks.json").string();
const std::string kRig = (kSamples / "mediapipe" / "rig.json").string();
const std::string kLibrary = (kSamples / "mediapipe" / "starter_library.json").string();
const std::string kTranscript = (kData / "speech" / "hello.lab").string();

json sample(const std::string& path) { return json::parse(slurp(path)); }

// The sample rig with `edit` applied, its mesh path made absolute so it reads from work().
std::string rig_with(const std::string& name, const std::function<void(json&)>& edit) {
    json r = sample(kRig);
    r["mesh"]["path"] = kMesh;
    edit(r);
    return file(name, r.dump());
}
std::string library_with(const std::string& name, const std::function<void(json&)>& edit) {
    json l = sample(kLibrary);
    edit(l);
    return file(name, l.dump());
}
std::string landmarks_with(const std::string& name, const std::function<void(json&)>& edit) {
    json l = sample(kLandmarks);
    edit(l);
    return file(name, l.dump());
}

struct Case {
    std::string reader;   //!< what is read
    std::string what;     //!< what is wrong with it
    std::string args;     //!< the oris command line
    std::string named;    //!< what the message must name (the file, or the option)
    int code = 1;         //!< the exit code expected: 1 bad input, 2 usage
};

std::vector<Case> cases() {
    const std::string out = (work() / "out").string();
    std::vector<Case> c;
    auto place_mesh = [&](const std::string& what, const std::string& f) {
        c.push_back({"mesh", what, "rig place --mesh " + f + " --landmarks " + kLandmarks + " -o " + out + ".json", f});
    };
    place_mesh("empty OBJ", file("empty.obj", ""));
    place_mesh("OBJ vertex with two numbers", file("two.obj", "v 1 2\nv 0 0 0\nv 1 0 0\nf 1 2 3\n"));
    place_mesh("OBJ face of a vertex not defined", file("face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 999\n"));
    place_mesh("OBJ face index not a number", file("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"));
    place_mesh("OBJ of binary garbage", file("garbage.obj", std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10)));
    place_mesh("PLY declaring 4 billion vertices",
               file("huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                                "property float y\nproperty float z\nend_header\n"));
    place_mesh("PLY binary cut short",
               file("cut.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
                               "vertex_indices\nend_header\n\x01\x02"));
    place_mesh("OFF declaring 10^11 faces", file("huge.off", "OFF\n3 99999999999 0\n0 0 0\n1 0 0\n0 1 0\n"));
    place_mesh("OFF face of 4 billion corners",
               file("corners.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4294967295 0 1 2\n"));
    place_mesh("binary STL declaring 268 million triangles", file("huge.stl", std::string(80, ' ') + "\xff\xff\xff\x0f"));
    place_mesh("mesh that is not a face (a triangle)", file("triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
    c.back().named = "mesh has 3 vertices";  // the landmark file is named, with the mesh's size
    place_mesh("unsupported extension", file("mesh.xyz", "0 0 0\n"));
    place_mesh(".obj.gz that is not gzip", file("fake.obj.gz", "v 0 0 0\n"));
    c.push_back({"mesh", "no such file", "rig place --mesh " + (work() / "none.obj").string() + " --landmarks " +
                                             kLandmarks + " -o " + out + ".json",
                 (work() / "none.obj").string(), 2});

    auto place_lm = [&](const std::string& what, const std::string& f) {
        c.push_back({"landmarks", what, "rig place --mesh " + kMesh + " --landmarks " + f + " -o " + out + ".json", f});
    };
    place_lm("not JSON", file("lm_text.json", "vertices: 1, 2, 3"));
    place_lm("200000 nested brackets", file("lm_deep.json", nested(200000)));
    place_lm("wrong scheme", landmarks_with("lm_scheme.json", [](json& j) { j["scheme"] = "mediapipe468"; }));
    place_lm("67 points", landmarks_with("lm_67.json", [](json& j) { j["vertices"].erase(j["vertices"].begin()); }));
    place_lm("index out of range", landmarks_with("lm_range.json", [](json& j) { j["vertices"][10] = 100000; }));
    place_lm("index a string", landmarks_with("lm_string.json", [](json& j) { j["vertices"][3] = "3"; }));
    place_lm("index 1e300", landmarks_with("lm_huge.json", [](json& j) { j["vertices"][3] = 1e300; }));
    place_lm("a required point absent", landmarks_with("lm_absent.json", [](json& j) { j["vertices"][62] = -1; }));
    place_lm("all 68 points on one vertex", landmarks_with("lm_same.json", [](json& j) {
                 for (auto& v : j["vertices"]) v = 5;
             }));
    place_lm("left and right swapped", landmarks_with("lm_mirror.json", [](json& j) {
                 std::swap(j["vertices"][36], j["vertices"][45]);
                 std::swap(j["vertices"][48], j["vertices"][54]);
             }));
    place_lm("an array, not an object", file("lm_array.json", "[1, 2, 3]"));
    place_lm("empty file", file("lm_empty.json", ""));
    {
        const std::string f = file("lipline.txt", "12 13 zz 14\n");
        c.push_back({"lip line", "a vertex id that is not a number",
                     "rig place --mesh " + kMesh + " --landmarks " + kLandmarks + " --lip-line " + f + " -o " + out + ".json", f});
    }

    auto pose_rig = [&](const std::string& what, const std::string& f) {
        c.push_back({"rig", what, "pose --rig " + f + " -o " + out + ".obj", f});
    };
    pose_rig("not JSON", file("rig_text.json", "oris-rig 1"));
    pose_rig("200000 nested brackets (crashed oris pose)", file("rig_deep.json", nested(200000)));
    pose_rig("3000 nested objects", file("rig_deep_obj.json", [] {
                 std::string s;
                 for (int i = 0; i < 3000; ++i) s += "{\"a\":";
                 return s + "1" + std::string(3000, '}');
             }()));
    pose_rig("wrong format tag", rig_with("rig_format.json", [](json& j) { j["format"] = "oris-library"; }));
    pose_rig("version 99", rig_with("rig_version.json", [](json& j) { j["version"] = 99; }));
    pose_rig("clamp min > max", rig_with("rig_clamp.json", [](json& j) { j["muscles"][3]["clamp"] = {1.0, 0.0}; }));
    pose_rig("muscle attachment a string",
             rig_with("rig_attach.json", [](json& j) { j["muscles"][0]["attachment"] = "here"; }));
    pose_rig("gain 1e308 squared to inf", rig_with("rig_gain.json", [](json& j) { j["muscles"][0]["gain_mm"] = 1e308; }));
    pose_rig("vertex count not the mesh's", rig_with("rig_count.json", [](json& j) { j["mesh"]["vertex_count"] = 12; }));
    pose_rig("mesh file missing", rig_with("rig_nomesh.json", [](json& j) { j["mesh"]["path"] = "no_such_mesh.obj"; }));
    pose_rig("jaw weight of vertex 10^9", rig_with("rig_jaw.json", [](json& j) {
                 j["jaw"]["weights"] = json::array({json::array({1000000000, 0.5})});
             }));
    pose_rig("truncated half way (a killed writer)", file("rig_cut.json", slurp(kRig).substr(0, slurp(kRig).size() / 2)));
    pose_rig("empty file", file("rig_empty.json", ""));
    {
        const std::string f = rig_with("rig_text_measure.json", [](json& j) { j.erase("muscles"); });
        c.push_back({"rig", "muscles missing (oris measure)", "measure --rig " + f, f});
    }

    auto set = [&](const std::string& what, const std::string& spec) {
        c.push_back({"--set", what, "pose --rig " + kRig + " --set '" + spec + "' -o " + out + ".obj", "--set"});
    };
    set("unknown muscle", "zygomatic_majr=0.5");
    set("value not a number", "jaw=abc");
    set("value out of the clamp range", "jaw=5");
    set("no '='", "jaw");
    set("value nan", "jaw=nan");
    set("value 1e999", "jaw=1e999");
    set("a 5000-character name", std::string(5000, 'x') + "=1");

    auto emotion = [&](const std::string& what, const std::string& spec) {
        c.push_back({"--emotion", what,
                     "library pose --library " + kLibrary + " --rig " + kRig + " --emotion '" + spec + "' -o " + out + ".png",
                     "emotion"});
    };
    emotion("unknown emotion", "glee:0.5");
    emotion("weight not a number", "happiness:lots");
    emotion("weight inf", "happiness:inf");

    auto check_lib = [&](const std::string& what, const std::string& f) {
        c.push_back({"viseme library", what, "library check --library " + f + " --rig " + kRig, f});
    };
    check_lib("not JSON", file("lib_text.json", "{visemes}"));
    check_lib("200000 nested brackets", file("lib_deep.json", nested(200000)));
    check_lib("wrong format tag", library_with("lib_format.json", [](json& j) { j["format"] = "oris-rig"; }));
    check_lib("version 99", library_with("lib_version.json", [](json& j) { j["version"] = 99; }));
    check_lib("a contraction a string", library_with("lib_string.json", [](json& j) {
                  j["visemes"]["ah"]["contractions"]["jaw"] = "open";
              }));
    check_lib("an unknown muscle", library_with("lib_muscle.json", [](json& j) {
                  j["visemes"]["ah"]["contractions"]["nose_wiggle"] = 0.5;
              }));
    check_lib("truncated half way (a killed writer)",
              file("lib_cut.json", slurp(kLibrary).substr(0, slurp(kLibrary).size() / 2)));

    auto fit_targets = [&](const std::string& what, const std::string& f) {
        c.push_back({"viseme targets", what, "fit --rig " + kRig + " --targets " + f + " -o " + out + ".json", f});
    };
    fit_targets("a NaN-like value", (kData / "fit" / "targets_nan.json").string());
    fit_targets("negative width", (kData / "fit" / "targets_negative_width.json").string());
    fit_targets("a value a string", (kData / "fit" / "targets_string_value.json").string());
    fit_targets("an unknown dimension", (kData / "fit" / "targets_unknown_dim.json").string());
    fit_targets("200000 nested brackets", file("targets_deep.json", nested(200000)));

    auto fit_track = [&](const std::string& what, const std::string& f) {
        c.push_back({"lip track", what, "fit --rig " + kRig + " --track " + f + " -o " + out + ".json", f});
    };
    const std::string track = slurp(kData / "fit" / "grid_swwp2s_track.json");
    fit_track("not JSON", file("track_text.json", "frames"));
    fit_track("wrong format tag", file("track_format.json", R"({"format": "oris-rig", "version": 1})"));
    fit_track("truncated half way (a killed writer)", file("track_cut.json", track.substr(0, track.size() / 2)));
    fit_track("fps -25", file("track_fps.json", [&] {
                  json j = json::parse(track);
                  j["fps"] = -25;
                  return j.dump();
              }()));
    fit_track("200000 nested brackets", file("track_deep.json", nested(200000)));

    auto animate = [&](const std::string& reader, const std::string& what, const std::string& f,
                       const std::string& extra = "") {
        c.push_back({reader, what,
                     "animate --library " + kLibrary + " --rig " + kRig + " --transcript " + f + extra + " -o " + out +
                         ".mp4 --width 64 --height 48",
                     f});
    };
    animate("transcript .align", "end time 99999999999999999999 (was std::bad_alloc)",
            (kData / "speech" / "bad_huge_end.align").string());
    animate("transcript .align", "a word not in the dictionary", (kData / "speech" / "bad_word.align").string());
    animate("transcript .lab", "entries overlapping", (kData / "speech" / "bad_overlap.lab").string());
    animate("transcript .lab", "end before start", file("back.lab", "0 100 sil\n100 50 AA\n"));
    animate("transcript .lab", "a label of 5000 characters", file("long.lab", "0 1000000 " + std::string(5000, 'a') + "\n"));
    animate("transcript .tsv", "a time that is not a number", (kData / "speech" / "bad_number.tsv").string());
    animate("transcript .tsv", "a time of inf", file("inf.tsv", "0 inf AA\n"));
    animate("transcript .tsv", "negative start", file("neg.tsv", "-1 0.5 AA\n"));
    animate("transcript .TextGrid", "cut after the header", file("cut.TextGrid", "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\n"));
    animate("transcript .TextGrid", "xmax 1e300", file("huge.TextGrid", "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n1e300\n<exists>\n1\n\"IntervalTier\"\n\"phones\"\n0\n1e300\n1\n0\n1e300\n\"AA\"\n"));
    animate("transcript MFA .json", "200000 nested brackets", file("mfa_deep.json", nested(200000)));
    animate("transcript MFA .json", "no tiers", file("mfa_none.json", R"({"start": 0, "end": 1})"));
    animate("transcript MFA .json", "an entry of one number", file("mfa_short.json", R"({"tiers": {"phones": {"entries": [[0]]}}})"));
    animate("transcript Rhubarb .json", "a cue without a value", file("rhubarb.json", R"({"mouthCues": [{"start": 0, "end": 1}]})"), " --format rhubarb-json");
    animate("transcript Rhubarb .tsv", "an unknown mouth shape", file("rhubarb.tsv", "0.0\tA\n0.5\tQ\n"), " --format rhubarb-tsv");
    animate("transcript .tsv", "a label that is not UTF-8 (Latin-1)", file("latin1.tsv", "0 0.1 sil\n0.1 0.3 h\xe9\n"));
    animate("transcript MFA .json", "a label holding an escaped NUL",
            file("mfa_nul.json", R"({"tiers": {"phones": {"entries": [[0, 0.1, "A\u0000A"]]}}})"));
    animate("transcript", "an unknown extension", file("t.xyz", "0 1 AA\n"));
    animate("transcript", "2 entries over --limit transcript-entries=1", kTranscript, " ");
    c.back().args = "--limit transcript-entries=1 " + c.back().args;
    // a second input of animate beside a good transcript: --emotion-track, --audio
    auto animate_with = [&](const std::string& reader, const std::string& what, const std::string& option,
                            const std::string& f) {
        c.push_back({reader, what,
                     "animate --library " + kLibrary + " --rig " + kRig + " --transcript " + kTranscript + " " +
                         option + " " + f + " -o " + out + ".mp4 --width 64 --height 48",
                     f});
    };
    animate_with("emotion track", "an unknown emotion", "--emotion-track",
                 (kData / "library" / "bad_emotion_track.tsv").string());
    animate_with("emotion track", "a weight nan", "--emotion-track", file("emotion_nan.tsv", "0 happiness nan\n"));

    auto align = [&](const std::string& what, const std::string& f) {
        c.push_back({"audio", what, "align " + f + " --text 'hello' -o " + out + ".lab", f});
    };
    align("a text file", file("speech.wav", "this is not audio\n"));
    align("empty file", file("empty.wav", ""));
    align("WAV header only", file("header.wav", std::string("RIFF\x24\0\0\0WAVEfmt ", 16)));
    animate_with("audio", "--audio of animate not audio", "--audio", file("notaudio.wav", "RIFF....WAVEjunk"));

    auto capture = [&](const std::string& what, const std::string& f) {
        c.push_back({"video", what, "capture " + f + " -o " + out + ".json --quiet", f});
    };
    capture("a text file named .mpg", file("clip.mpg", "not a video\n"));
    capture("empty .mp4", file("clip.mp4", ""));
    capture("GRID clip cut at 100 kB", file("cut.mpg", slurp(kData / "capture" / "swwp2s.mpg").substr(0, 100000)));
    capture("pack header only", file("pack.mpg", std::string("\x00\x00\x01\xba\x44\x00\x04\x00\x04\x01\x01\x89\xc3\xf8", 14)));

    // the clip manifest of oris build / eval resynth, and the shape map of oris rig calibrate
    auto build = [&](const std::string& what, const std::string& f) {
        c.push_back({"clip manifest", what, "build --rig " + kRig + " --manifest " + f + " -o " + out + ".json", f});
    };
    build("a talker that is not UTF-8 (Latin-1)", file("clips_latin1.tsv", "a.mpg\t-\tbin blue\tJos\xe9\n"));
    build("five fields", file("clips_five.tsv", "a.mpg\t-\tbin blue\ts1\textra\n"));
    build("a header and no clip", file("clips_header.tsv", "video\ttranscript\ttext\ttalker\n"));
    auto calibrate = [&](const std::string& what, const std::string& f) {
        c.push_back({"shape map", what,
                     "rig calibrate --rig " + kRig + " --shapes " + work().string() + " --map " + f + " -o " + out + ".json",
                     f});
    };
    calibrate("an unknown muscle",
              file("map_muscle.json", R"({"format": "oris-shape-map", "version": 1, "shapes": {"jawOpen": {"jw": 1}}})"));
    calibrate("a contraction outside the clamp range",
              file("map_range.json", R"({"format": "oris-shape-map", "version": 1, "shapes": {"jawOpen": {"jaw": 3}}})"));
    calibrate("an actuator named twice",
              file("map_twice.json",
                   R"({"format": "oris-shape-map", "version": 1, "shapes": {"x": {"risorius": 1, "risorius_l": "free"}}})"));

    // usage errors: exit 2, naming the option
    // names that are not UTF-8: a mesh file's (the rig file cannot hold its path), --id
    c.push_back({"mesh", "a file name that is not UTF-8 (Latin-1): the rig cannot hold its path",
                 "rig place --mesh " + file("Jos\xe9.obj", slurp(kMesh)) + " --landmarks " + kLandmarks + " -o " + out +
                     ".json",
                 "mesh.path"});
    c.push_back({"say text", "not UTF-8 (Latin-1)", "say h\xe9llo --rig " + kRig + " -o " + out + ".mp4", "text", 2});
    c.push_back({"--id", "not UTF-8 (Latin-1)",
                 "rig place --mesh " + kMesh + " --landmarks " + kLandmarks + " -o " + out + ".json --id caf\xe9", "--id", 2});
    c.push_back({"--limit", "unknown limit name", "--limit no-such=3 measure --rig " + kRig, "--limit", 2});
    c.push_back({"--width", "3 pixels", "pose --rig " + kRig + " -o " + out + ".png --width 3", "--width", 2});
    return c;
}

TEST(BadInput, EveryCaseExitsWithAMessageNamingTheFileAndNoSignal) {
    const auto all = cases();
    EXPECT_GE(all.size(), 60u);
    std::ofstream table;
    if (const char* t = std::getenv("ORIS_BAD_INPUT_TABLE")) {
        table.open(t);
        table << "| # | reader | input | exit | message (first line, paths shortened) |\n|---|---|---|---|---|\n";
    }
    int n = 0;
    for (const auto& k : all) {
        ++n;
        SCOPED_TRACE(std::to_string(n) + " " + k.reader + ": " + k.what + ": oris " + k.args);
        for (const auto& e : fs::directory_iterator(work()))
            if (e.path().filename().string().rfind("out", 0) == 0) fs::remove_all(e.path());
        const auto r = oris::test::run_oris(k.args, work());
        EXPECT_EQ(r.code, k.code) << r.err;  // -1: died of a signal
        EXPECT_NE(r.err.find(k.named), std::string::npos) << "the message must name " << k.named << ":\n" << r.err;
        EXPECT_EQ(r.err.find("std::"), std::string::npos) << r.err;  // no bare library exception
        for (const auto& e : fs::directory_iterator(work())) {
            const auto name = e.path().filename().string();
            EXPECT_NE(name.rfind("out", 0), 0u) << "left behind: " << name;
        }
        if (table.is_open()) {
            // oris's own line (FFmpeg and OpenCV may log before it)
            const auto own = r.err.find("oris: error: ");
            std::string first = r.err.substr(own == std::string::npos ? 0 : own);
            first = first.substr(0, first.find('\n'));
            for (const auto& prefix : {work().string() + "/in/", work().string() + "/", kSamples.string() + "/",
                                       kData.string() + "/"})
                for (auto at = first.find(prefix); at != std::string::npos; at = first.find(prefix))
                    first.replace(at, prefix.size(), "");
            for (auto at = first.find('|'); at != std::string::npos; at = first.find('|', at + 2))
                first.replace(at, 1, "\\|");
            if (first.size() > 160) first = first.substr(0, 157) + "...";
            table << "| " << n << " | " << k.reader << " | " << k.what << " | " << r.code << " | " << first << " |\n";
        }
    }
}

// A long command interrupted while it writes its output (Ctrl-C, or SIGTERM from a job
// scheduler): it dies of the signal, the previous output is untouched, no temporary is left.
TEST(Interrupts, AnimateKilledMidWriteKeepsThePreviousOutputAndNoTemporary) {
    for (const int sig : {SIGINT, SIGTERM}) {
        SCOPED_TRACE(sig);
        const fs::path dir = work() / ("interrupt_" + std::to_string(sig));
        fs::create_directories(dir);
        const fs::path out = dir / "anim.mp4";
        std::ofstream(out) << "previous output\n";
        // 60 s of speech: the GRID sentence 20 times (1,800 frames, far longer than the wait below)
        std::string words;
        for (int k = 0; k < 20; ++k)
            for (const char* w : {"0 12250 sil", "12250 19250 set", "19250 27250 white", "27250 30500 with",
                                  "30500 36000 p", "36000 43250 two", "43250 55250 soon", "55250 74500 sil"}) {
                long a = 0, b = 0;
                char word[16] = {};
                std::sscanf(w, "%ld %ld %15s", &a, &b, word);
                words += std::to_string(a + 75000L * k) + " " + std::to_string(b + 75000L * k) + " " + word + "\n";
            }
        const std::string transcript = file("long.align", words);
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            ::execl(ORIS_BINARY, ORIS_BINARY, "animate", "--library", kLibrary.c_str(), "--rig", kRig.c_str(),
                    "--transcript", transcript.c_str(), "-o", out.c_str(), static_cast<char*>(nullptr));
            ::_exit(127);
        }
        // Wait until the video is being written (its temporary exists), then interrupt.
        auto temporaries = [&] {
            int n = 0;
            for (const auto& e : fs::directory_iterator(dir)) n += e.path().string().find(".tmp") != std::string::npos;
            return n;
        };
        bool writing = false;
        for (int i = 0; i < 6000 && !writing; ++i) {
            writing = temporaries() > 0;
            if (!writing) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        EXPECT_TRUE(writing) << "animate never started writing";
        ::kill(child, sig);
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        EXPECT_TRUE(WIFSIGNALED(status)) << "status " << status;
        if (WIFSIGNALED(status)) {
            EXPECT_EQ(WTERMSIG(status), sig);
        }
        EXPECT_EQ(slurp(out), "previous output\n");
        EXPECT_EQ(temporaries(), 0);
    }
}

}  // namespace
