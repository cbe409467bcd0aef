// The shape predictor: dlib's model file repacked into flat arrays, our cascade (see
// shape_model.h), and the run-time choice between its builds.

#include "capture/detail/landmark_predictor.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <dlib/image_processing/shape_predictor.h>
#include <dlib/serialize.h>

#include "capture/detail/model_cache.h"
#include "capture/detail/shape_model.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"

namespace oris::capture::detail {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

using Cascade = void (*)(const ShapeModelView&, const GreyView&, const BoxTransform&, const CascadeScratch&, float*);

struct FreeDeleter {
    void operator()(float* p) const { std::free(p); }
};

// Where a model's flat arrays live: built in memory from dlib's file (FlatModel) or mapped
// from the cache (MappedModel). The view points into them.
class ModelStore {
public:
    virtual ~ModelStore() = default;
    const ShapeModelView& view() const { return view_; }

protected:
    ShapeModelView view_;
};

// The model in flat arrays (ShapeModelView points into them).
class FlatModel final : public ModelStore {
public:
    explicit FlatModel(const std::filesystem::path& path);
    //! The arrays in the cache's layout (see MappedModel).
    void write_cache(std::ostream& out, const struct ModelKey& key) const;

private:
    std::vector<float> initial_;
    std::vector<double> initial_centred_;
    std::vector<int> trees_, features_;
    std::vector<std::size_t> tree_offset_, feature_offset_;
    std::vector<FeaturePixel> pixels_;
    std::vector<SplitNode> nodes_;
    std::unique_ptr<float[], FreeDeleter> leaves_;
};

// dlib::shape_predictor's file format (dlib/image_processing/shape_predictor.h, serialize()):
// int version (1), the mean shape, the forests (one vector of regression trees per cascade
// level), and per level the anchor landmark and offset of each feature pixel.
FlatModel::FlatModel(const std::filesystem::path& path) {
    const std::string name = path.string();
    int version = 0;
    dlib::matrix<float, 0, 1> initial;
    std::vector<std::vector<dlib::impl::regression_tree>> forests;
    std::vector<std::vector<unsigned long>> anchors;
    std::vector<std::vector<dlib::vector<float, 2>>> deltas;
    try {
        auto in = dlib::deserialize(name);
        in >> version;
        if (version != 1) throw IoError(name + ": not a dlib shape predictor model (version " +
                                        std::to_string(version) + ")");
        in >> initial >> forests >> anchors >> deltas;
    } catch (const IoError&) {
        throw;
    } catch (const std::exception& e) {
        throw IoError(name + ": not a dlib shape predictor model: " + e.what());
    }
    if (initial.size() != kShapeCoords)
        throw IoError(name + ": expected a 68-point shape predictor, got " + std::to_string(initial.size() / 2) +
                      " points");
    auto bad = [&](const std::string& what) { throw IoError(name + ": unsupported shape predictor layout: " + what); };
    if (forests.empty() || anchors.size() != forests.size() || deltas.size() != forests.size())
        bad("cascade levels disagree");
    if (forests.front().empty()) bad("empty cascade level");
    int depth = 0;
    while ((std::size_t{1} << depth) < forests.front().front().leaf_values.size()) ++depth;
    if (depth < 1 || depth > 10) bad("tree depth " + std::to_string(depth));
    const std::size_t fanout = std::size_t{1} << depth;

    initial_.assign(initial.begin(), initial.end());
    double mx = 0, my = 0;
    for (int i = 0; i < kShapeParts; ++i) {
        mx += static_cast<double>(initial_[2 * i]);
        my += static_cast<double>(initial_[2 * i + 1]);
    }
    mx /= kShapeParts;
    my /= kShapeParts;
    double sigma = 0;
    initial_centred_.resize(kShapeCoords);
    for (int i = 0; i < kShapeParts; ++i) {
        initial_centred_[2 * i] = static_cast<double>(initial_[2 * i]) - mx;
        initial_centred_[2 * i + 1] = static_cast<double>(initial_[2 * i + 1]) - my;
        sigma += initial_centred_[2 * i] * initial_centred_[2 * i] +
                 initial_centred_[2 * i + 1] * initial_centred_[2 * i + 1];
    }
    sigma /= kShapeParts;
    // A corrupt model must not turn into NaN landmarks: every number it holds must be finite.
    if (!(sigma > 0) || !std::isfinite(sigma)) bad("mean shape of zero or non-finite spread");

    std::size_t total_trees = 0;
    for (std::size_t c = 0; c < forests.size(); ++c) {
        const auto& forest = forests[c];
        if (forest.empty()) bad("level " + std::to_string(c) + " has " +
                                                               std::to_string(forest.size()) + " trees");
        if (anchors[c].size() != deltas[c].size() || anchors[c].empty() || anchors[c].size() > kMaxFeatures)
            bad("level " + std::to_string(c) + " has " + std::to_string(anchors[c].size()) + " feature pixels");
        trees_.push_back(static_cast<int>(forest.size()));
        features_.push_back(static_cast<int>(anchors[c].size()));
        tree_offset_.push_back(total_trees);
        feature_offset_.push_back(pixels_.size());
        total_trees += forest.size();
        for (std::size_t i = 0; i < anchors[c].size(); ++i) {
            if (anchors[c][i] >= static_cast<unsigned long>(kShapeParts)) bad("feature anchor out of range");
            if (!std::isfinite(deltas[c][i].x()) || !std::isfinite(deltas[c][i].y())) bad("non-finite feature offset");
            pixels_.push_back({static_cast<std::uint32_t>(anchors[c][i]), deltas[c][i].x(), deltas[c][i].y()});
        }
    }
    nodes_.assign(total_trees * fanout, SplitNode{0, 0, 0.0f});
    const std::size_t leaf_floats = total_trees * fanout * kLeafStride;
    // 70 MB read at ~7500 scattered leaves a frame: on 4 KB pages nearly every leaf would miss
    // the TLB, so the block is 2 MB aligned and asked for huge pages (Linux, where enabled).
    const std::size_t leaf_bytes = (leaf_floats * sizeof(float) + kHugePage - 1) / kHugePage * kHugePage;
    leaves_.reset(static_cast<float*>(std::aligned_alloc(kHugePage, leaf_bytes)));
    if (!leaves_) throw IoError(name + ": out of memory for the shape predictor's trees");
#if defined(MADV_HUGEPAGE)
    madvise(leaves_.get(), leaf_bytes, MADV_HUGEPAGE);  // advice only: fine if refused
#endif
    std::size_t tree = 0;
    for (std::size_t c = 0; c < forests.size(); ++c)
        for (const auto& t : forests[c]) {
            if (t.leaf_values.size() != fanout || t.splits.size() != fanout - 1) bad("trees of different depths");
            for (std::size_t i = 0; i < t.splits.size(); ++i) {
                const auto& s = t.splits[i];
                if (s.idx1 >= anchors[c].size() || s.idx2 >= anchors[c].size()) bad("split feature out of range");
                if (!std::isfinite(s.thresh)) bad("non-finite split threshold");
                nodes_[tree * fanout + i] = {static_cast<std::uint16_t>(s.idx1), static_cast<std::uint16_t>(s.idx2),
                                             s.thresh};
            }
            for (std::size_t l = 0; l < fanout; ++l) {
                const auto& v = t.leaf_values[l];
                if (v.size() != kShapeCoords) bad("leaf vector of " + std::to_string(v.size()) + " values");
                float* out = leaves_.get() + (tree * fanout + l) * kLeafStride;
                for (int k = 0; k < kLeafStride; ++k) out[k] = k < kShapeCoords ? v(k) : 0.0f;
                for (int k = 0; k < kShapeCoords; ++k)
                    if (!std::isfinite(out[k])) bad("non-finite leaf value");
            }
            ++tree;
        }

    view_.cascades = static_cast<int>(forests.size());
    view_.depth = depth;
    view_.initial = initial_.data();
    view_.initial_centred = initial_centred_.data();
    view_.initial_sigma = sigma;
    view_.trees = trees_.data();
    view_.features = features_.data();
    view_.tree_offset = tree_offset_.data();
    view_.feature_offset = feature_offset_.data();
    view_.pixels = pixels_.data();
    view_.nodes = nodes_.data();
    view_.leaves = leaves_.get();
    for (std::size_t c = 0; c < forests.size(); ++c) {
        view_.max_trees = std::max(view_.max_trees, trees_[c]);
        view_.max_features = std::max(view_.max_features, features_[c]);
    }
}

// ---- the cache: the flat arrays in one file, mapped from disk ------------------------------

// What a cache file is valid for: the model file as it is now. A changed model (size, time of
// last change or inode) gets another cache file name, and the header repeats the key, so a
// stale cache is never read.
struct ModelKey {
    std::string path;  // canonical
    std::uint64_t size = 0;
    std::int64_t mtime_ns = 0;
    std::uint64_t inode = 0;
};

// Bump when the layout below or the arrays' meaning changes.
constexpr std::uint32_t kCacheLayout = 1;
constexpr char kCacheMagic[8] = {'O', 'R', 'I', 'S', 'L', 'M', 'C', '1'};
constexpr std::size_t kSectionAlign = 64, kLeafAlign = 4096;

struct CacheHeader {
    char magic[8];
    std::uint32_t layout, leaf_stride;
    std::uint64_t model_size;
    std::int64_t model_mtime_ns;
    std::uint64_t model_inode;
    std::int32_t cascades, depth, max_trees, max_features;
    double initial_sigma;
    std::uint64_t total_trees, total_pixels;
    // byte offsets of the arrays, and the file's size
    std::uint64_t initial, centred, trees, features, tree_offset, feature_offset, pixels, nodes, leaves, file_size;
};

std::size_t align_up(std::size_t n, std::size_t a) { return (n + a - 1) / a * a; }

ModelKey model_key(const std::filesystem::path& model) {
    struct stat st {};
    if (::stat(model.c_str(), &st) != 0) throw IoError(model.string() + ": cannot read the landmark model");
    ModelKey k;
    k.path = std::filesystem::weakly_canonical(model).string();
    k.size = static_cast<std::uint64_t>(st.st_size);
    k.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
    k.inode = static_cast<std::uint64_t>(st.st_ino);
    return k;
}

std::filesystem::path cache_file(const ModelKey& k) {
    const auto dir = model_cache_dir();
    if (dir.empty()) return {};
    std::uint64_t h = 1469598103934665603ULL;  // FNV-1a of the key
    auto mix = [&h](const void* p, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            h ^= static_cast<const unsigned char*>(p)[i];
            h *= 1099511628211ULL;
        }
    };
    mix(k.path.data(), k.path.size());
    mix(&k.size, sizeof k.size);
    mix(&k.mtime_ns, sizeof k.mtime_ns);
    mix(&k.inode, sizeof k.inode);
    mix(&kCacheLayout, sizeof kCacheLayout);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    std::string name = "landmark-model-";
    name += hex;
    name += ".bin";
    return dir / name;
}

void FlatModel::write_cache(std::ostream& out, const ModelKey& key) const {
    const std::size_t fanout = std::size_t{1} << view_.depth;
    const std::size_t total_trees = tree_offset_.back() + static_cast<std::size_t>(trees_.back());
    CacheHeader h{};
    std::memcpy(h.magic, kCacheMagic, sizeof h.magic);
    h.layout = kCacheLayout;
    h.leaf_stride = kLeafStride;
    h.model_size = key.size;
    h.model_mtime_ns = key.mtime_ns;
    h.model_inode = key.inode;
    h.cascades = view_.cascades;
    h.depth = view_.depth;
    h.max_trees = view_.max_trees;
    h.max_features = view_.max_features;
    h.initial_sigma = view_.initial_sigma;
    h.total_trees = total_trees;
    h.total_pixels = pixels_.size();
    struct Section {
        std::uint64_t* offset;
        const void* data;
        std::size_t bytes, align;
    };
    const Section sections[] = {
        {&h.initial, initial_.data(), initial_.size() * sizeof(float), kSectionAlign},
        {&h.centred, initial_centred_.data(), initial_centred_.size() * sizeof(double), kSectionAlign},
        {&h.trees, trees_.data(), trees_.size() * sizeof(int), kSectionAlign},
        {&h.features, features_.data(), features_.size() * sizeof(int), kSectionAlign},
        {&h.tree_offset, tree_offset_.data(), tree_offset_.size() * sizeof(std::size_t), kSectionAlign},
        {&h.feature_offset, feature_offset_.data(), feature_offset_.size() * sizeof(std::size_t), kSectionAlign},
        {&h.pixels, pixels_.data(), pixels_.size() * sizeof(FeaturePixel), kSectionAlign},
        {&h.nodes, nodes_.data(), nodes_.size() * sizeof(SplitNode), kSectionAlign},
        {&h.leaves, leaves_.get(), total_trees * fanout * kLeafStride * sizeof(float), kLeafAlign},
    };
    std::size_t at = sizeof(CacheHeader);
    for (const auto& sec : sections) {
        at = align_up(at, sec.align);
        *sec.offset = at;
        at += sec.bytes;
    }
    h.file_size = at;
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    std::size_t pos = sizeof h;
    const std::string zeros(kLeafAlign, '\0');
    for (const auto& sec : sections) {
        out.write(zeros.data(), static_cast<std::streamsize>(*sec.offset - pos));
        out.write(static_cast<const char*>(sec.data), static_cast<std::streamsize>(sec.bytes));
        pos = *sec.offset + sec.bytes;
    }
}

// A cache file mapped read-only; nullptr from open() when it is missing, of another key or
// layout, or inconsistent (then it is rebuilt).
class MappedModel final : public ModelStore {
public:
    static std::unique_ptr<MappedModel> open(const std::filesystem::path& file, const ModelKey& key) {
        const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) return nullptr;
        struct stat st {};
        const bool sized = ::fstat(fd, &st) == 0 && static_cast<std::size_t>(st.st_size) >= sizeof(CacheHeader);
        void* p = sized ? ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0)
                        : MAP_FAILED;
        ::close(fd);
        if (p == MAP_FAILED) return nullptr;
        std::unique_ptr<MappedModel> m(new MappedModel(p, static_cast<std::size_t>(st.st_size)));
        return m->check(key) ? std::move(m) : nullptr;
    }
    ~MappedModel() override { ::munmap(base_, bytes_); }
    MappedModel(const MappedModel&) = delete;
    MappedModel& operator=(const MappedModel&) = delete;

private:
    MappedModel(void* base, std::size_t bytes) : base_(base), bytes_(bytes) {}

    bool check(const ModelKey& key) {
        CacheHeader h;
        std::memcpy(&h, base_, sizeof h);
        if (std::memcmp(h.magic, kCacheMagic, sizeof h.magic) != 0 || h.layout != kCacheLayout ||
            h.leaf_stride != static_cast<std::uint32_t>(kLeafStride) || h.model_size != key.size ||
            h.model_mtime_ns != key.mtime_ns || h.model_inode != key.inode || h.file_size != bytes_)
            return false;
        if (h.cascades < 1 || h.depth < 1 || h.depth > 10 || h.max_trees < 1 || h.max_features < 1 ||
            h.max_features > kMaxFeatures)
            return false;
        const std::size_t fanout = std::size_t{1} << h.depth, c = static_cast<std::size_t>(h.cascades);
        auto fits = [&](std::uint64_t off, std::size_t n, std::size_t size, std::size_t align) {
            return off % align == 0 && off <= bytes_ && n <= (bytes_ - off) / size;
        };
        if (!fits(h.initial, kShapeCoords, sizeof(float), kSectionAlign) ||
            !fits(h.centred, kShapeCoords, sizeof(double), kSectionAlign) ||
            !fits(h.trees, c, sizeof(int), kSectionAlign) || !fits(h.features, c, sizeof(int), kSectionAlign) ||
            !fits(h.tree_offset, c, sizeof(std::size_t), kSectionAlign) ||
            !fits(h.feature_offset, c, sizeof(std::size_t), kSectionAlign) ||
            !fits(h.pixels, h.total_pixels, sizeof(FeaturePixel), kSectionAlign) ||
            !fits(h.nodes, h.total_trees * fanout, sizeof(SplitNode), kSectionAlign) ||
            !fits(h.leaves, h.total_trees * fanout * kLeafStride, sizeof(float), kLeafAlign))
            return false;
        const char* b = static_cast<const char*>(base_);
        view_.cascades = h.cascades;
        view_.depth = h.depth;
        view_.initial = reinterpret_cast<const float*>(b + h.initial);
        view_.initial_centred = reinterpret_cast<const double*>(b + h.centred);
        view_.initial_sigma = h.initial_sigma;
        view_.trees = reinterpret_cast<const int*>(b + h.trees);
        view_.features = reinterpret_cast<const int*>(b + h.features);
        view_.tree_offset = reinterpret_cast<const std::size_t*>(b + h.tree_offset);
        view_.feature_offset = reinterpret_cast<const std::size_t*>(b + h.feature_offset);
        view_.pixels = reinterpret_cast<const FeaturePixel*>(b + h.pixels);
        view_.nodes = reinterpret_cast<const SplitNode*>(b + h.nodes);
        view_.leaves = reinterpret_cast<const float*>(b + h.leaves);
        view_.max_trees = h.max_trees;
        view_.max_features = h.max_features;
        // The arrays index one another: the levels must tile the trees and pixels they claim.
        for (std::size_t i = 0; i < c; ++i)
            if (view_.trees[i] < 1 || view_.trees[i] > h.max_trees || view_.features[i] < 1 ||
                view_.features[i] > h.max_features || view_.tree_offset[i] + static_cast<std::size_t>(view_.trees[i]) > h.total_trees ||
                view_.feature_offset[i] + static_cast<std::size_t>(view_.features[i]) > h.total_pixels)
                return false;
        return true;
    }

    void* base_;
    std::size_t bytes_;
};

// The model of `path`, once per process: from the cache when it holds this model, else built
// from dlib's file and written to the cache (atomically; a cache that cannot be written is
// skipped).
std::shared_ptr<const ModelStore> shared_model(const std::filesystem::path& path) {
    const ModelKey key = model_key(path);
    const std::string id = key.path + '\n' + std::to_string(key.size) + '\n' + std::to_string(key.mtime_ns) + '\n' +
                           std::to_string(key.inode);
    static std::mutex mutex;
    static std::map<std::string, std::shared_ptr<const ModelStore>> loaded;
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = loaded.find(id); it != loaded.end()) return it->second;
    std::shared_ptr<const ModelStore> store;
    const auto file = cache_file(key);
    if (!file.empty()) store = MappedModel::open(file, key);
    if (!store) {
        auto flat = std::make_shared<FlatModel>(path);
        if (!file.empty()) write_cache_file(file, [&](std::ostream& out) { flat->write_cache(out, key); });
        store = std::move(flat);
    }
    loaded.emplace(id, store);
    return store;
}

}  // namespace

dlib::point_transform_affine box_to_image(const dlib::rectangle& box) {
    // As in dlib::find_affine_transform (geometry/point_transforms.h) called by
    // unnormalizing_tform: the same matrix types and expression, so the same arithmetic.
    static const dlib::matrix<double, 0, 3> pinv_p = [] {
        dlib::matrix<double, 3, 0> p(3, 3);
        const float from[3][2] = {{0, 0}, {1, 0}, {1, 1}};
        for (long i = 0; i < 3; ++i) {
            p(0, i) = from[i][0];
            p(1, i) = from[i][1];
            p(2, i) = 1;
        }
        return dlib::matrix<double, 0, 3>(dlib::pinv(p));
    }();
    const dlib::vector<float, 2> to[3] = {box.tl_corner(), box.tr_corner(), box.br_corner()};
    dlib::matrix<double, 2, 0> q(2, 3);
    for (long i = 0; i < 3; ++i) {
        q(0, i) = to[i].x();
        q(1, i) = to[i].y();
    }
    const dlib::matrix<double, 2, 3> m = q * pinv_p;
    return dlib::point_transform_affine(dlib::subm(m, 0, 0, 2, 2), dlib::colm(m, 2));
}

namespace {

class FastPredictor final : public LandmarkPredictor {
public:
    FastPredictor(std::shared_ptr<const ModelStore> model, Cascade cascade, const char* build)
        : model_(std::move(model)), cascade_(cascade), build_(build) {}

    std::array<glm::dvec2, 68> predict(const cv::Mat& grey, const cv::Rect& box) const override {
        CV_Assert(grey.type() == CV_8UC1);
        // dlib's box-to-image transform, taken from dlib itself so the doubles are its own.
        const dlib::rectangle r(box.x, box.y, box.x + box.width - 1, box.y + box.height - 1);
        const dlib::point_transform_affine to_img = box_to_image(r);
        const auto& M = to_img.get_m();
        const auto& B = to_img.get_b();
        const BoxTransform T{M(0, 0), M(0, 1), M(1, 0), M(1, 1), B(0), B(1)};
        const GreyView img{grey.data, grey.step[0], grey.cols, grey.rows};
        const ShapeModelView& m = model_->view();
        // Scratch kept per thread (a predictor may serve several): no allocation per frame.
        thread_local std::vector<float> feature;
        thread_local std::vector<const float*> leaf;
        feature.resize(std::max(feature.size(), static_cast<std::size_t>(m.max_features)));
        leaf.resize(std::max(leaf.size(), static_cast<std::size_t>(m.max_trees + kPrefetchAhead)));
        float shape[kShapeCoords];
        cascade_(m, img, T, CascadeScratch{feature.data(), leaf.data()}, shape);
        // To image pixels, rounded to the nearest whole pixel as dlib's full_object_detection is.
        std::array<glm::dvec2, 68> out{};
        for (int i = 0; i < kShapeParts; ++i) {
            const double x = static_cast<double>(shape[2 * i]), y = static_cast<double>(shape[2 * i + 1]);
            const double X = T.m00 * x + T.m01 * y + T.b0;
            const double Y = T.m10 * x + T.m11 * y + T.b1;
            out[static_cast<std::size_t>(i)] = {std::floor(X + 0.5), std::floor(Y + 0.5)};
        }
        return out;
    }
    const char* build() const override { return build_; }

private:
    std::shared_ptr<const ModelStore> model_;
    Cascade cascade_;
    const char* build_;
};

}  // namespace

std::filesystem::path model_cache_dir() {
    if (std::getenv("ORIS_NO_MODEL_CACHE")) return {};
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "oris";
    if (const char* h = std::getenv("HOME"); h && *h) return std::filesystem::path(h) / ".cache" / "oris";
    return {};
}

bool write_cache_file(const std::filesystem::path& file, const std::function<void(std::ostream&)>& writer) {
    auto mine = file;
    const std::string pid = std::to_string(::getpid());
    mine += '.';
    mine += pid;
    try {
        std::filesystem::create_directories(file.parent_path());
        write_file_atomically(mine, writer, true);
        std::filesystem::rename(mine, file);
        return true;
    } catch (const std::exception&) {
        std::error_code ignored;
        std::filesystem::remove(mine, ignored);
        return false;  // a read-only or full cache folder: built again next time
    }
}

bool cpu_has_avx2() {
#if defined(ORIS_HAVE_AVX2_PREDICTOR)
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
    return false;
#endif
}

std::unique_ptr<LandmarkPredictor> load_landmark_predictor(const std::filesystem::path& model, bool avx2) {
    if (!std::filesystem::is_regular_file(model))
        throw IoError(model.string() +
                      ": dlib landmark model not found (Debian package libdlib-data installs "
                      "/usr/share/dlib/shape_predictor_68_face_landmarks.dat)");
#if defined(ORIS_HAVE_AVX2_PREDICTOR)
    if (avx2 && cpu_has_avx2()) return std::make_unique<FastPredictor>(shared_model(model), run_cascade_avx2, "avx2");
#endif
    (void)avx2;
    return std::make_unique<FastPredictor>(shared_model(model), run_cascade_baseline, "baseline");
}

std::unique_ptr<LandmarkPredictor> load_landmark_predictor(const std::filesystem::path& model) {
    return load_landmark_predictor(model, true);
}

}  // namespace oris::capture::detail
