// capture_video: decode, track, measure, smooth, assemble the lip track (see capture.h).

#include "capture/capture.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "capture/detail/chroma.h"
#include "capture/detail/face_tracker.h"
#include "capture/detail/head_pose.h"
#include "capture/detail/lip_closure.h"
#include "capture/detail/lip_refine.h"
#include "capture/detail/median.h"
#include "capture/detail/mpeg_ps.h"
#include "capture/lip_geometry.h"
#include "capture/one_euro.h"
#include "rig/vocab/atomic_file.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/limits.h"

namespace oris::capture {
namespace {

constexpr double kDegToRad = 0.017453292519943295;
// A container that states its length (MP4, AVI, MKV) and decodes to fewer frames than that by
// more than this is truncated (a few frames of slack: stated counts are rounded from durations).
constexpr int kTruncationSlackFrames = 3;
constexpr double kFallbackFps = 25.0;  // image sequences state no rate

struct Video {
    cv::VideoCapture cap;
    double fps = 0;
    int stated_frames = 0;
};

Video open_video(const std::filesystem::path& path, const char* what) {
    Video v;
    const std::string name = path.string();
    const bool pattern = name.find('%') != std::string::npos;
    if (!pattern && !std::filesystem::is_regular_file(path))
        throw IoError(name + ": " + what + " not found");
    v.cap.open(name, pattern ? cv::CAP_IMAGES : cv::CAP_FFMPEG);
    if (!v.cap.isOpened() && !pattern) v.cap.open(name, cv::CAP_IMAGES);  // a single image
    if (!v.cap.isOpened())
        throw IoError(name + ": cannot open " + what +
                      " (expected a video FFmpeg can decode, an image, or a %d image pattern)");
    check_limit(Limit::VideoPixels, v.cap.get(cv::CAP_PROP_FRAME_WIDTH), name + ": width");
    check_limit(Limit::VideoPixels, v.cap.get(cv::CAP_PROP_FRAME_HEIGHT), name + ": height");
    v.fps = v.cap.get(cv::CAP_PROP_FPS);
    if (!(v.fps > 0 && v.fps < 1000)) v.fps = kFallbackFps;
    const double n = v.cap.get(cv::CAP_PROP_FRAME_COUNT);
    v.stated_frames = n > 0 && n < 1e9 ? static_cast<int>(std::lround(n)) : 0;
    return v;
}

void check_complete(const Video& v, int decoded, const std::filesystem::path& path, const char* what) {
    if (decoded == 0) throw IoError(path.string() + ": " + what + " decodes to no frame");
    // Only containers with an index state a reliable count; MPEG program streams estimate it
    // from the bit rate, so a shortfall there is not evidence of truncation.
    const std::string ext = path.extension().string();
    const bool indexed = ext == ".mp4" || ext == ".mov" || ext == ".m4v" || ext == ".avi" ||
                         ext == ".mkv" || ext == ".webm";
    if (indexed && v.stated_frames > 0 && decoded + kTruncationSlackFrames < v.stated_frames)
        throw IoError(path.string() + ": " + what + " is truncated: decoded " + std::to_string(decoded) +
                      " of the " + std::to_string(v.stated_frames) + " frames its container states");
    // A program stream (MPEG-1/2 .mpg, .vob; recognised by its first pack header, whatever the
    // extension) states no length, but every structure in it states its own size: a file cut
    // short ends inside one (see detail/mpeg_ps.h).
    if (!indexed && std::filesystem::is_regular_file(path)) {
        const auto ps = detail::check_program_stream(path);
        if (ps.verdict == detail::ProgramStreamCheck::Verdict::Truncated)
            throw IoError(path.string() + ": " + what + " is truncated: " + detail::describe(ps) + " (" +
                          std::to_string(decoded) + " frames decoded)");
    }
}

std::optional<detail::LipRefineSettings> refine_settings(const LipRefinement& r) {
    if (!r.any()) return std::nullopt;
    detail::LipRefineSettings s;
    s.inner = r.inner;
    s.corners = r.corners;
    s.outer = r.outer;
    return s;
}

struct RawFrame {
    bool valid = false;
    double confidence = 0;
    Points68 points{};  // image pixels; in painted-lip mode only 48..67 are set
    std::optional<HeadPose> pose;
    bool lips_closed = false;  // the picture shows the inner lips closed (detail/lip_closure.h)
};

// The earlier frames the tracker found by tracking backward from a face its search found
// (offsets counted back from frame `at`).
void backfill(std::vector<RawFrame>& raw, detail::FaceTracker& tracker, std::size_t at) {
    for (const auto& [back, t] : tracker.take_backfill()) {
        if (back < 0 || static_cast<std::size_t>(back) > at) continue;
        RawFrame& f = raw[at - static_cast<std::size_t>(back)];
        f.valid = t.found;
        f.confidence = t.confidence;
        f.points = t.points;
    }
}

// Smooths every landmark coordinate (and yaw, pitch) over each run of consecutive valid frames;
// coordinates are divided by the face scale first so the filter's parameters are scale-free.
void smooth_runs(std::vector<RawFrame>& frames, double fps, double scale, const OneEuroParams& p) {
    std::size_t i = 0;
    while (i < frames.size()) {
        if (!frames[i].valid) {
            ++i;
            continue;
        }
        std::size_t j = i;
        while (j < frames.size() && frames[j].valid) ++j;
        const std::size_t n = j - i;
        std::vector<double> s(n);
        for (int k = 0; k < 68; ++k)
            for (int c = 0; c < 2; ++c) {
                for (std::size_t f = 0; f < n; ++f) s[f] = frames[i + f].points[static_cast<std::size_t>(k)][c] / scale;
                const auto out = smooth_series(s, fps, p);
                for (std::size_t f = 0; f < n; ++f) frames[i + f].points[static_cast<std::size_t>(k)][c] = out[f] * scale;
            }
        i = j;
    }
}

void draw_overlay_frame(cv::Mat& img, const LipFrame& f, const LipTrack& track, bool painted) {
    const cv::Scalar green(80, 230, 80), yellow(40, 220, 240), red(60, 60, 230), white(255, 255, 255);
    const int thick = std::max(1, img.cols / 360);
    const double font = 0.4 * img.cols / 360.0;
    auto pt = [&](int i) {
        const auto& p = f.mouth_px[static_cast<std::size_t>(i - 48)];
        return cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
    };
    if (!f.valid) {
        cv::putText(img, "no face", {8, static_cast<int>(20 * font / 0.4)}, cv::FONT_HERSHEY_SIMPLEX, font, red, thick);
        return;
    }
    std::vector<cv::Point> outer, inner;
    for (int i = 48; i <= 59; ++i) outer.push_back(pt(i));
    for (int i = 60; i <= 67; ++i) inner.push_back(pt(i));
    cv::polylines(img, outer, true, green, thick, cv::LINE_AA);
    cv::polylines(img, inner, true, yellow, thick, cv::LINE_AA);
    for (int i = 48; i <= 67; ++i) cv::circle(img, pt(i), thick + 1, painted ? yellow : red, cv::FILLED, cv::LINE_AA);
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(1);
    s << "W " << f.mm[LipDim::Width].value_or(0) << "  H " << f.mm[LipDim::Openness].value_or(0) << " mm";
    if (f.mm[LipDim::Protrusion]) s << "  Pr " << *f.mm[LipDim::Protrusion];
    const int line = static_cast<int>(18 * font / 0.4);
    cv::putText(img, s.str(), {8, line}, cv::FONT_HERSHEY_SIMPLEX, font, white, thick, cv::LINE_AA);
    std::ostringstream c;
    c.setf(std::ios::fixed);
    c.precision(2);
    c << "#" << f.index << " conf " << f.confidence;
    if (f.head_pose) c << " yaw " << static_cast<int>(std::lround(f.head_pose->yaw_deg));
    cv::putText(img, c.str(), {8, 2 * line}, cv::FONT_HERSHEY_SIMPLEX, font, white, thick, cv::LINE_AA);
    (void)track;
}

void write_overlay(const std::filesystem::path& video, const std::filesystem::path& out,
                   const LipTrack& track, bool painted, const ProgressFn& progress, int done, int total) {
    replace_file_atomically(out, [&](const std::filesystem::path& tmp) {
        Video v = open_video(video, "video");
        cv::VideoWriter writer;
        const cv::Size size(track.width, track.height);
        // H.264 when Debian's FFmpeg has an encoder for it, else MPEG-4 part 2.
        for (const char* cc : {"avc1", "mp4v", "MJPG"}) {
            writer.open(tmp.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc(cc[0], cc[1], cc[2], cc[3]),
                        track.fps, size);
            if (writer.isOpened()) break;
        }
        if (!writer.isOpened()) throw IoError(out.string() + ": cannot open a video writer");
        cv::Mat img;
        for (const auto& f : track.frames) {
            if (!v.cap.read(img) || img.empty()) break;
            if (img.channels() == 1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
            draw_overlay_frame(img, f, track, painted);
            writer.write(img);
            if (progress) progress(++done, total);
        }
        writer.release();
    });
}

}  // namespace

LipColour parse_lip_colour(const std::string& text) {
    const std::string expected = "--lip-colour: '" + text +
        "': expected #rrggbb, r,g,b (0-255) or one of blue, green, red, magenta, cyan, yellow";
    static const std::pair<const char*, std::array<int, 3>> kNamed[] = {
        {"blue", {0, 0, 255}}, {"green", {0, 255, 0}}, {"red", {255, 0, 0}},
        {"magenta", {255, 0, 255}}, {"cyan", {0, 255, 255}}, {"yellow", {255, 255, 0}}};
    for (const auto& [name, rgb] : kNamed)
        if (text == name) return {rgb};
    std::string hex = text;
    if (!hex.empty() && hex[0] == '#') hex = hex.substr(1);
    if (hex.size() == 6 && hex.find_first_not_of("0123456789abcdefABCDEF") == std::string::npos) {
        LipColour c;
        for (int k = 0; k < 3; ++k) c.rgb[static_cast<std::size_t>(k)] = std::stoi(hex.substr(static_cast<std::size_t>(2 * k), 2), nullptr, 16);
        return c;
    }
    LipColour c;
    std::istringstream in(text);
    std::string part;
    int k = 0;
    while (std::getline(in, part, ',')) {
        if (k >= 3 || part.empty() || part.find_first_not_of("0123456789 ") != std::string::npos)
            throw InvalidInput(expected);
        const int v = std::stoi(part);
        if (v > 255) throw InvalidInput(expected);
        c.rgb[static_cast<std::size_t>(k++)] = v;
    }
    if (k != 3) throw InvalidInput(expected);
    return c;
}

void CaptureOptions::validate() const {
    auto bad = [](const std::string& field, double value, const std::string& rule) {
        std::ostringstream s;
        s << "capture options: " << field << " = " << value << ": " << rule;
        throw InvalidInput(s.str());
    };
    if (mm_per_px && !(*mm_per_px > 0 && *mm_per_px < 100)) bad("mm_per_px", *mm_per_px, "expected 0 < value < 100");
    if (profile_mm_per_px && !(*profile_mm_per_px > 0 && *profile_mm_per_px < 100))
        bad("profile_mm_per_px", *profile_mm_per_px, "expected 0 < value < 100");
    if (!(eye_corner_distance_mm > 40 && eye_corner_distance_mm < 150))
        bad("eye_corner_distance_mm", eye_corner_distance_mm, "expected 40 < value < 150");
    if (!(smooth_min_cutoff_hz > 0)) bad("smooth_min_cutoff_hz", smooth_min_cutoff_hz, "expected > 0");
    if (!(smooth_beta >= 0)) bad("smooth_beta", smooth_beta, "expected >= 0");
    if (redetect_every < 1) bad("redetect_every", redetect_every, "expected >= 1");
    if (search_every < 1) bad("search_every", search_every, "expected >= 1");
    if (!(min_appearance >= 0 && min_appearance <= 1)) bad("min_appearance", min_appearance, "expected 0..1");
    if (neutral_frames < 1) bad("neutral_frames", neutral_frames, "expected >= 1");
    if (!(colour_tolerance_deg > 0 && colour_tolerance_deg <= 90))
        bad("colour_tolerance_deg", colour_tolerance_deg, "expected 0 < value <= 90");
    if (lip_colour && !mm_per_px)
        throw InvalidInput("capture options: lip_colour: painted-lip mode needs mm_per_px (the head "
                           "frame is the camera's, so there is no face scale to take it from)");
}

const char* to_string(NeutralChoice c) { return c == NeutralChoice::Closed ? "closed" : "first-frames"; }

std::string to_string(const LipRefinement& r) {
    std::string out;
    for (const auto& [on, name] : {std::pair{r.inner, "inner"}, std::pair{r.corners, "corners"}, std::pair{r.outer, "outer"}})
        if (on) {
            if (!out.empty()) out += ',';
            out += name;
        }
    return out.empty() ? "off" : out;
}

NeutralChoice parse_neutral_choice(const std::string& text) {
    for (auto c : {NeutralChoice::FirstFrames, NeutralChoice::Closed})
        if (text == to_string(c)) return c;
    throw InvalidInput("--neutral: '" + text + "': expected first-frames or closed");
}

LipRefinement parse_lip_refinement(const std::string& text) {
    const std::string expected = "--refine-lips: '" + text +
        "': expected off, on (= inner,corners), all, or a comma-separated list of inner, corners, outer";
    if (text == "on") return kOnRefinement;
    if (text == "off") return LipRefinement{false, false, false};
    if (text == "all") return LipRefinement{true, true, true};
    LipRefinement r{false, false, false};
    std::istringstream in(text);
    std::string part;
    int parts = 0;
    while (std::getline(in, part, ',')) {
        ++parts;
        if (part == "inner") r.inner = true;
        else if (part == "corners") r.corners = true;
        else if (part == "outer") r.outer = true;
        else throw InvalidInput(expected);
    }
    if (parts == 0 || !r.any()) throw InvalidInput(expected);
    return r;
}

struct Capturer::Impl {
    CaptureOptions options;
    std::optional<detail::FaceTracker> tracker;
};

Capturer::Capturer(CaptureOptions options) : impl_(std::make_unique<Impl>()) {
    options.validate();
    impl_->options = std::move(options);
    if (!impl_->options.lip_colour)
        impl_->tracker.emplace(impl_->options.model,
                               detail::TrackerSettings{impl_->options.redetect_every, impl_->options.min_appearance,
                                                       impl_->options.refine_lips.any() ? 1 : impl_->options.search_every});
}

Capturer::~Capturer() = default;

LipTrack capture_video(const std::filesystem::path& video,
                       const CaptureOptions& options,
                       CaptureStats* stats,
                       const ProgressFn& progress) {
    return Capturer(options).capture(video, stats, progress);
}

LipTrack Capturer::capture(const std::filesystem::path& video, CaptureStats* stats, const ProgressFn& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    const CaptureOptions& options = impl_->options;
    const bool painted = options.lip_colour.has_value();
    auto& tracker = impl_->tracker;
    if (tracker) tracker->reset();
    const int runs0 = tracker ? tracker->detector_runs() : 0;
    const int lost0 = tracker ? tracker->lost_count() : 0;
    std::optional<detail::ChromaKey> key;
    if (painted) key = detail::ChromaKey{options.lip_colour->rgb, options.colour_tolerance_deg};
    const auto refine = painted ? std::nullopt : refine_settings(options.refine_lips);
    int unrefined_grey = 0;  // valid frames left unrefined because the video has no colour
    const bool closure = !painted && options.lip_closure;
    int closure_unmeasured = 0;  // valid frames whose closure could not be read (no colour, ...)

    Video v = open_video(video, "video");
    std::optional<Video> side;
    if (options.profile) side = open_video(*options.profile, "profile video");
    const int total = std::max(v.stated_frames, 0) * (options.overlay ? 2 : 1);

    LipTrack track;
    track.source = video.string();
    if (options.profile) track.profile = options.profile->string();
    track.fps = v.fps;

    // ---- pass 1: decode and find the face (or the paint) on every frame ----
    std::vector<RawFrame> raw;
    std::vector<std::optional<detail::ProfileLips>> side_lips;
    cv::Mat img, grey, side_img;
    int side_frames = 0;
    while (v.cap.read(img) && !img.empty()) {
        check_limit(Limit::VideoFrames, static_cast<double>(raw.size() + 1), video.string());
        if (track.width == 0) {
            track.width = img.cols;
            track.height = img.rows;
        }
        RawFrame r;
        if (painted) {
            if (img.channels() == 1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
            if (auto m = detail::painted_mouth(img, *key)) {
                r.valid = true;
                r.confidence = 1.0;
                for (int i = 0; i < 20; ++i) r.points[static_cast<std::size_t>(48 + i)] = (*m)[static_cast<std::size_t>(i)];
            }
        } else {
            if (img.channels() == 3) cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
            else grey = img;
            const auto t = tracker->track(grey);
            r.valid = t.found;
            r.confidence = t.confidence;
            r.points = t.points;
            // Closure is read on dlib's points (before any refinement moves them).
            if (r.valid && closure) {
                const auto e = img.channels() == 3
                                   ? detail::lip_closure(img, r.points, glm::length(r.points[45] - r.points[36]))
                                   : detail::ClosureEvidence{};
                r.lips_closed = e.closed;
                if (!e.measured) ++closure_unmeasured;
            }
            // The tracker follows the landmarks it found; the refined ones are measured only.
            if (r.valid && refine && img.channels() == 3)
                detail::refine_lips(img, r.points, glm::length(r.points[45] - r.points[36]), *refine);
            else if (r.valid && refine)
                ++unrefined_grey;  // refinement needs colour
        }
        raw.push_back(r);
        if (tracker) backfill(raw, *tracker, raw.size() - 1);
        if (side) {
            std::optional<detail::ProfileLips> lips;
            if (side->cap.read(side_img) && !side_img.empty()) {
                ++side_frames;
                if (side_img.channels() == 1) cv::cvtColor(side_img, side_img, cv::COLOR_GRAY2BGR);
                lips = detail::profile_lips(side_img, key);
            }
            side_lips.push_back(lips);
        }
        if (progress) progress(static_cast<int>(raw.size()), total);
    }
    if (tracker && !raw.empty()) {
        tracker->finish();
        backfill(raw, *tracker, raw.size() - 1);
    }
    check_complete(v, static_cast<int>(raw.size()), video, "video");
    if (side) {
        while (side->cap.read(side_img) && !side_img.empty()) ++side_frames;
        check_complete(*side, side_frames, *options.profile, "profile video");
        if (side_frames != static_cast<int>(raw.size()))
            throw InvalidInput(options.profile->string() + ": profile video has " + std::to_string(side_frames) +
                               " frames, the front video " + std::to_string(raw.size()) +
                               ": expected synchronised videos of the same length");
    }
    const int valid_count = static_cast<int>(std::count_if(raw.begin(), raw.end(), [](const RawFrame& r) { return r.valid; }));
    if (valid_count == 0)
        throw InvalidInput(video.string() + ": " + (painted ? "no lip paint of the given colour" : "no face") +
                           " found in any of its " + std::to_string(raw.size()) + " frames");

    // ---- head pose, face scale ----
    const cv::Size size(track.width, track.height);
    double s_ref = 0;
    if (!painted) {
        std::optional<HeadPose> last;
        for (auto& r : raw) {
            if (!r.valid) {
                last.reset();
                continue;
            }
            r.pose = detail::estimate_head_pose(r.points, size, last);
            last = r.pose;
        }
        std::vector<double> s;
        for (const auto& r : raw)
            if (r.valid) s.push_back(face_scale_px(r.points, r.pose ? r.pose->yaw_deg * kDegToRad : 0.0));
        s_ref = detail::median(s);
        if (options.smooth)
            smooth_runs(raw, v.fps, s_ref, {options.smooth_min_cutoff_hz, options.smooth_beta, 4.0});
        // After smoothing, so a closure keeps openness 0 (smoothing would lift a 2-frame one).
        // dlib's gap on the closed frames is this clip's closed-lip offset: it is taken off every
        // frame, so an open frame's openness is measured from lips that meet, and a frame as
        // nearly closed as the marked ones does not stay 2-4 mm open beside a closure.
        if (closure) {
            std::vector<const Points68*> closed;
            for (const auto& r : raw)
                if (r.valid && r.lips_closed) closed.push_back(&r.points);
            const auto offsets = detail::closed_lip_offsets(closed);
            for (auto& r : raw) {
                if (!r.valid) continue;
                if (r.lips_closed) detail::close_inner_lips(r.points);
                else detail::remove_closed_lip_offset(r.points, offsets);
            }
        }
    }

    // ---- scale: pixels to millimetres ----
    if (options.mm_per_px) {
        track.mm_per_px = *options.mm_per_px;
        track.scale_source = "--mm-per-px";
    } else {
        track.mm_per_px = options.eye_corner_distance_mm / s_ref;
        std::ostringstream s;
        s << "assumed outer-eye-corner distance " << options.eye_corner_distance_mm
          << " mm (a round adult value; published means are 88-98 mm by sex and population, so "
          << "about 5-10 % uncertain for one talker) over the median |P36-P45| of " << s_ref << " px";
        track.scale_source = s.str();
    }
    // Painted-lip mode has no eyes: the face scale is the assumed eye distance at this scale.
    if (painted) s_ref = options.eye_corner_distance_mm / track.mm_per_px;
    track.face_scale_px = s_ref;
    track.neutral_method = to_string(options.neutral);
    track.lip_refinement = painted ? "off" : to_string(options.refine_lips);
    if (unrefined_grey > 0)  // say so rather than record a refinement that did not happen
        track.lip_refinement += " (not applied on " + std::to_string(unrefined_grey) + " grey frames)";
    if (closure) {
        const auto closed = std::count_if(raw.begin(), raw.end(), [](const RawFrame& r) { return r.valid && r.lips_closed; });
        track.lip_closure = "on: " + std::to_string(closed) + " of " + std::to_string(valid_count) + " valid frames closed";
        if (closure_unmeasured > 0)
            track.lip_closure += " (" + std::to_string(closure_unmeasured) + " not measured: no colour or mouth at the border)";
    } else {
        track.lip_closure = "off";
    }

    // ---- head frame and neutral ----
    // The neutral frames: the first valid ones, or the run of valid frames whose inner lips are
    // least open (raw image gap |P66 - P62| over the face scale).
    std::vector<std::size_t> neutral_idx;
    {
        std::vector<std::size_t> valid_idx;
        for (std::size_t i = 0; i < raw.size(); ++i)
            if (raw[i].valid) valid_idx.push_back(i);
        const std::size_t n = std::min(valid_idx.size(), static_cast<std::size_t>(options.neutral_frames));
        std::size_t start = 0;
        if (options.neutral == NeutralChoice::Closed && n > 0) {
            auto gap = [&](std::size_t i) {
                const auto& q = raw[i].points;
                return glm::length(q[66] - q[62]);
            };
            double best = std::numeric_limits<double>::infinity();
            for (std::size_t k = 0; k + n <= valid_idx.size(); ++k) {
                double sum = 0;
                for (std::size_t j = 0; j < n; ++j) sum += gap(valid_idx[k + j]);
                if (sum < best) {
                    best = sum;
                    start = k;
                }
            }
        }
        for (std::size_t j = 0; j < n; ++j) neutral_idx.push_back(valid_idx[start + j]);
    }
    double pitch0 = 0;
    {
        std::vector<double> p;
        for (std::size_t i : neutral_idx)
            if (raw[i].pose) p.push_back(raw[i].pose->pitch_deg);
        if (!p.empty()) pitch0 = std::accumulate(p.begin(), p.end(), 0.0) / static_cast<double>(p.size());
    }
    auto head_points = [&](const RawFrame& r) {
        if (painted) {  // the camera's frame: x right, y up, origin at the image centre
            Points68 h{};
            for (int i = 48; i < 68; ++i) {
                const auto& q = r.points[static_cast<std::size_t>(i)];
                h[static_cast<std::size_t>(i)] = {q.x - 0.5 * track.width, 0.5 * track.height - q.y};
            }
            return h;
        }
        const double yaw = r.pose ? r.pose->yaw_deg * kDegToRad : 0.0;
        const double pitch = r.pose ? (r.pose->pitch_deg - pitch0) * kDegToRad : 0.0;
        return to_head_frame(r.points, yaw, pitch, s_ref);
    };
    Points68 neutral{};
    {
        for (std::size_t f : neutral_idx) {
            const auto h = head_points(raw[f]);
            for (std::size_t i = 0; i < 68; ++i) neutral[i] += h[i];
        }
        for (auto& q : neutral) q /= static_cast<double>(neutral_idx.size());
    }
    const LipDimensions neutral_px = lip_dimensions(neutral, neutral);

    // ---- profile: protrusion relative to the neutral frames ----
    const double side_mm_per_px = options.profile_mm_per_px.value_or(track.mm_per_px);
    double upper0 = 0, lower0 = 0;
    int facing = 1;
    if (side) {
        int n = 0;
        for (std::size_t i : neutral_idx)
            if (side_lips[i]) {
                upper0 += side_lips[i]->upper_front_px;
                lower0 += side_lips[i]->lower_front_px;
                facing = side_lips[i]->facing;
                ++n;
            }
        if (n == 0)
            throw InvalidInput(options.profile->string() + ": no lips found on the profile view's silhouette");
        upper0 /= n;
        lower0 /= n;
    }

    // ---- assemble ----
    track.frames.resize(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
        const auto& r = raw[i];
        LipFrame& f = track.frames[i];
        f.index = static_cast<int>(i);
        f.time_s = static_cast<double>(i) / v.fps;
        f.valid = r.valid;
        f.confidence = r.valid ? r.confidence : 0.0;
        if (!r.valid) continue;
        for (int k = 0; k < kMouthPointCount; ++k) f.mouth_px[static_cast<std::size_t>(k)] = r.points[static_cast<std::size_t>(48 + k)];
        f.head_pose = r.pose;
        f.px = lip_dimensions(head_points(r), neutral);
        if (side) {
            if (side_lips[i]) {
                const double up = facing * (side_lips[i]->upper_front_px - upper0) * side_mm_per_px / track.mm_per_px;
                const double lo = facing * (side_lips[i]->lower_front_px - lower0) * side_mm_per_px / track.mm_per_px;
                f.px[LipDim::ProtrusionUpper] = up;
                f.px[LipDim::ProtrusionLower] = lo;
                f.px[LipDim::Protrusion] = 0.5 * (up + lo);
            } else {
                f.confidence *= 0.5;  // front measured, profile not: protrusion left unobserved
            }
        }
        for (int k = 0; k < kLipDimCount; ++k)
            if (f.px.mm[static_cast<std::size_t>(k)]) f.mm.mm[static_cast<std::size_t>(k)] = *f.px.mm[static_cast<std::size_t>(k)] * track.mm_per_px;
        f.normalised = normalise(f.px, neutral_px, s_ref);
    }
    for (int k = 0; k < kLipDimCount; ++k)
        if (neutral_px.mm[static_cast<std::size_t>(k)]) track.neutral_mm.mm[static_cast<std::size_t>(k)] = *neutral_px.mm[static_cast<std::size_t>(k)] * track.mm_per_px;
    if (side)
        for (auto d : {LipDim::Protrusion, LipDim::ProtrusionUpper, LipDim::ProtrusionLower}) track.neutral_mm[d] = 0.0;

    if (options.overlay)
        write_overlay(video, *options.overlay, track, painted, progress, static_cast<int>(raw.size()), total);

    if (stats) {
        stats->frames = static_cast<int>(raw.size());
        stats->valid = valid_count;
        stats->detector_runs = tracker ? tracker->detector_runs() - runs0 : 0;
        stats->lost = tracker ? tracker->lost_count() - lost0 : 0;
        stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return track;
}

}  // namespace oris::capture
