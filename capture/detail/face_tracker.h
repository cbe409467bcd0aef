#pragma once
//! \file Private: dlib face detection + 68-point landmarks, followed from frame to frame.
//! Compiled with -O2 in every build type (dlib at -O0 is ~300x slower).

#include <array>
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

namespace oris::capture::detail {

using Landmarks68 = std::array<glm::dvec2, 68>;  //!< image pixels, x right, y down

struct TrackerSettings {
    int redetect_every = 250;     //!< confirm with the detector every N tracked frames
    double min_appearance = 0.55; //!< patch correlation below this: the face is lost
    //! While no face is found, the full-frame detector runs on every Nth frame only; when it finds
    //! the face, the frames skipped since the last search are tracked backward from it (they come
    //! back from take_backfill()). 1: search every frame.
    int search_every = 4;
};

struct TrackResult {
    bool found = false;
    bool detected = false;   //!< the detector ran and found the face on this frame
    double confidence = 0;   //!< 0..1: 1 on a detection, else the patch correlation
    Landmarks68 points{};
};

//! Follows one face. Tracking: the shape predictor runs on a box predicted from the previous
//! landmarks; an eyes-and-nose patch, warped to a canonical frame by the eye corners, is
//! correlated with the patch of the last detection; below `min_appearance` (or with the eyes
//! outside the image) the face is lost and the full-frame detector runs until it comes back.
class FaceTracker {
public:
    //! \throw oris::IoError when the model file is missing or is not a dlib shape predictor.
    FaceTracker(const std::filesystem::path& model, const TrackerSettings& settings);
    ~FaceTracker();
    FaceTracker(const FaceTracker&) = delete;
    FaceTracker& operator=(const FaceTracker&) = delete;

    //! One 8-bit grey frame. Frames must come in order. A frame skipped by the search (see
    //! TrackerSettings::search_every) is returned not found, and may be found later by
    //! take_backfill().
    TrackResult track(const cv::Mat& grey);
    //! The earlier frames found, after the last track() or finish(), by tracking backward from a
    //! face the search found: (how many frames before that call's frame, result), nearest first.
    //! For finish(), 0 is the last frame given.
    std::vector<std::pair<int, TrackResult>> take_backfill();
    //! At the end of the frames: searches the last skipped frame, if any, and tracks backward
    //! from it (results by take_backfill()).
    void finish();
    //! Forget the face (next frame runs the full detector).
    void reset();

    int detector_runs() const;
    int lost_count() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace oris::capture::detail
