// The reduce (fit/viseme_pool.h): robust statistics, outliers, and associativity (pooling pools
// equals pooling the clips), through files too.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "fit/viseme_pool.h"
#include "fit/viseme_targets.h"
#include "rig/vocab/errors.h"

namespace oris::fit {
namespace {

constexpr double kExact = 1e-12;

std::string text_of(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A clip's targets: `n` observations of each of a few labels, normalised values around a
// per-label centre.
VisemeTargets clip(const std::string& name, unsigned seed, int n = 3) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.01);
    VisemeTargets t;
    t.phone_set = "arpabet";
    t.source = name;
    t.sources.push_back({name, "s1", 88.0 + seed % 5});
    const std::vector<std::pair<std::string, double>> labels = {{"p", -0.05}, {"aa", 0.12}, {"uw", -0.08}};
    for (const auto& [label, centre] : labels) {
        VisemeTarget v;
        v.label = label;
        for (int i = 0; i < n; ++i) {
            TargetObservation o;
            o.clip = name;
            o.frame = 10 * i + static_cast<int>(seed % 7);
            o.normalised[LipDim::Openness] = centre + noise(rng);
            o.normalised[LipDim::Width] = 0.5 * centre + noise(rng);
            o.mm[LipDim::Openness] = 5.0 + 90.0 * *o.normalised[LipDim::Openness];
            o.mm[LipDim::Width] = 50.0 + 90.0 * *o.normalised[LipDim::Width];
            v.observations.push_back(o);
        }
        t.targets.push_back(v);
    }
    return pool_viseme_targets({t}, {name});
}

TEST(Viseme_pool, MedianAndMadOfKnownValues) {
    EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
    EXPECT_DOUBLE_EQ(median({4.0, 1.0, 2.0, 3.0}), 2.5);
    VisemeTargets t;
    t.phone_set = "arpabet";
    VisemeTarget v;
    v.label = "aa";
    for (double x : {0.10, 0.11, 0.12, 0.13, 0.60}) {  // 0.60 is an outlier
        TargetObservation o;
        o.clip = "c.mpg";
        o.frame = static_cast<int>(x * 100);
        o.normalised[LipDim::Openness] = x;
        o.mm[LipDim::Openness] = 100 * x;
        v.observations.push_back(o);
    }
    t.targets.push_back(v);
    const auto p = pool_viseme_targets({t}, {"c.json"});
    ASSERT_EQ(p.targets.size(), 1u);
    const auto& r = p.targets[0];
    EXPECT_EQ(r.samples, 5);
    EXPECT_NEAR(*r.normalised[LipDim::Openness], 0.12, kExact);
    EXPECT_NEAR(*r.mm[LipDim::Openness], 12.0, 1e-9);
    // deviations 0.02 0.01 0 0.01 0.48 -> MAD 0.01
    EXPECT_NEAR(*r.spread_normalised[LipDim::Openness], kMadToSigma * 0.01, 1e-12);
    ASSERT_EQ(r.outliers.size(), 1u);
    EXPECT_EQ(r.outliers[0], "c.mpg@60");
    EXPECT_FALSE(r.normalised[LipDim::Width].has_value()) << "an unobserved dimension stays unobserved";
}

TEST(Viseme_pool, PoolingPoolsEqualsPoolingClips) {
    std::vector<VisemeTargets> clips;
    std::vector<std::string> names;
    for (unsigned i = 0; i < 6; ++i) {
        names.push_back("clip" + std::to_string(i) + ".mpg");
        clips.push_back(clip(names.back(), i + 1, 2 + static_cast<int>(i % 3)));
    }
    const auto all = pool_viseme_targets(clips, names);
    const auto a = pool_viseme_targets({clips[0], clips[1], clips[2]}, {names[0], names[1], names[2]});
    const auto b = pool_viseme_targets({clips[3], clips[4], clips[5]}, {names[3], names[4], names[5]});
    const auto halves = pool_viseme_targets({b, a}, {"b.json", "a.json"});  // order does not matter
    const auto dir = std::filesystem::temp_directory_path() / ("pool_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    write_viseme_targets(dir / "all.json", all);
    write_viseme_targets(dir / "halves.json", halves);
    EXPECT_EQ(text_of(dir / "all.json"), text_of(dir / "halves.json"));
    // through files: pool of the written halves, read back, is the same again
    write_viseme_targets(dir / "a.json", a);
    write_viseme_targets(dir / "b.json", b);
    const auto again = pool_viseme_targets({read_viseme_targets(dir / "a.json"), read_viseme_targets(dir / "b.json")},
                                           {"a.json", "b.json"});
    write_viseme_targets(dir / "again.json", again);
    EXPECT_EQ(text_of(dir / "all.json"), text_of(dir / "again.json"));
    EXPECT_EQ(all.sources.size(), 6u);
    EXPECT_EQ(all.source, "pool of 6 clips");
    std::filesystem::remove_all(dir);
}

TEST(Viseme_pool, AClipPooledTwiceOrAnotherPhoneSetIsRefused) {
    const auto a = clip("a.mpg", 1);
    try {
        pool_viseme_targets({a, a}, {"x.json", "y.json"});
        FAIL() << "a clip pooled twice";
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("a.mpg"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("x.json"), std::string::npos) << e.what();
    }
    auto b = clip("b.mpg", 2);
    b.phone_set = "timit";
    EXPECT_THROW(pool_viseme_targets({a, b}, {"a.json", "b.json"}), InvalidInput);
    EXPECT_THROW(pool_viseme_targets({}, {}), InvalidInput);
}

TEST(Viseme_pool, AFileWithoutObservationsEntersWithItsMeans) {
    VisemeTargets old;
    old.phone_set = "arpabet";
    old.source = "old.mpg";
    VisemeTarget v;
    v.label = "m";
    v.samples = 2;
    v.frames = {4, 9};
    v.normalised[LipDim::Openness] = -0.04;
    v.mm[LipDim::Openness] = 1.0;
    old.targets.push_back(v);
    const auto p = pool_viseme_targets({old, clip("new.mpg", 3)}, {"old.json", "new.json"});
    const auto it = std::find_if(p.targets.begin(), p.targets.end(), [](const auto& t) { return t.label == "m"; });
    ASSERT_NE(it, p.targets.end());
    EXPECT_EQ(it->samples, 2);
    EXPECT_NEAR(*it->normalised[LipDim::Openness], -0.04, kExact);
    EXPECT_EQ(it->observations[0].clip, "old.mpg");
}

}  // namespace
}  // namespace oris::fit
