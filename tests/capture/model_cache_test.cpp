// The landmark model's cache (capture/detail/landmark_predictor.cpp): `oris capture` maps a flat
// copy of the repacked model from $XDG_CACHE_HOME/oris. The tracks must not depend on whether
// the model came from dlib's file, from the cache or from a rebuilt cache; a changed model gets
// a cache of its own (never a stale one) and a damaged cache file is rebuilt.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "capture/capture.h"
#include "support/run_oris.h"

namespace oris::capture {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<fs::path> cache_files(const fs::path& dir) {
    std::vector<fs::path> out;
    if (fs::exists(dir))
        for (const auto& e : fs::directory_iterator(dir))
            if (e.path().filename().string().rfind("landmark-model-", 0) == 0) out.push_back(e.path());
    return out;
}

TEST(ModelCache, TracksAreTheSameFromTheModelTheCacheAndARebuiltCache) {
    const auto scratch = oris::test::scratch_dir("model_cache_test");
    const fs::path cache = scratch / "xdg";
    fs::remove_all(cache);
    // a copy of the model, so changing it below does not touch the system's
    const fs::path model = scratch / "model.dat";
    fs::copy_file(kDefaultModelPath, model, fs::copy_options::overwrite_existing);
    const std::string clip = (fs::path(ORIS_TEST_DATA_DIR) / "capture" / "swwp2s.mpg").string();
    auto capture = [&](const std::string& env, const std::string& out) {
        const auto r = oris::test::run_shell(env + " XDG_CACHE_HOME=" + cache.string() + " " + ORIS_BINARY +
                                                 " capture " + clip + " --model " + model.string() + " -q -o " +
                                                 (scratch / out).string(),
                                             scratch);
        EXPECT_EQ(r.code, 0) << r.err;
        return read_text(scratch / out);
    };
    const std::string direct = capture("ORIS_NO_MODEL_CACHE=1", "direct.tsv");
    EXPECT_TRUE(cache_files(cache / "oris").empty()) << "ORIS_NO_MODEL_CACHE writes no cache";
    const std::string first = capture("", "first.tsv");  // builds the cache
    ASSERT_EQ(cache_files(cache / "oris").size(), 1u);
    const fs::path file = cache_files(cache / "oris").front();
    const auto bytes = fs::file_size(file);
    EXPECT_GT(bytes, std::uintmax_t{50} << 20) << "the flat trees";
    const std::string mapped = capture("", "mapped.tsv");  // maps it
    EXPECT_EQ(direct, first);
    EXPECT_EQ(direct, mapped);
    EXPECT_EQ(std::distance(fs::directory_iterator(cache / "oris"), fs::directory_iterator{}), 2)
        << "the landmark model and the face detector, no temporary left behind";

    // a damaged cache (cut short) is not read: it is rebuilt, and the track is the same
    fs::resize_file(file, bytes / 2);
    EXPECT_EQ(direct, capture("", "damaged.tsv"));
    EXPECT_EQ(fs::file_size(file), bytes);

    // a changed model (a new modification time) gets a cache of its own
    fs::last_write_time(model, fs::last_write_time(model) + std::chrono::seconds(5));
    EXPECT_EQ(direct, capture("", "changed.tsv"));
    EXPECT_EQ(cache_files(cache / "oris").size(), 2u);
    fs::remove_all(scratch);
}

}  // namespace
}  // namespace oris::capture
