#pragma once
//! \file Reference video in, per-frame lip measurements out (MODEL.md 0.3): `capture_video`.
//!
//! Pipeline: decode (OpenCV's FFmpeg backend) -> find the face (dlib HOG detector) and its 68
//! iBUG landmarks (dlib shape predictor), then follow it from frame to frame: the shape predictor
//! runs on a box predicted from the previous landmarks, an appearance check (normalised cross
//! correlation of an eyes-and-nose patch against the patch of the last detection) catches a lost
//! face, and the detector runs again only when the face is lost or every `redetect_every`
//! frames -> head pose (solvePnP against a generic 3-D face) -> an adaptive temporal filter (One
//! Euro: strong smoothing when still, none in fast motion, so closures keep their depth) -> lip
//! dimensions in a head-fixed frame, in pixels, millimetres and normalised by face scale.
//!
//! Painted-lip mode (`lip_colour`) measures the lips from a chroma key instead of the landmarks;
//! a profile video (`profile`) adds upper and lower lip protrusion from the silhouette.

#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "rig/vocab/lip_track.h"

namespace oris::capture {

//! Default outer-eye-corner (exocanthion to exocanthion) distance, mm, used to turn pixels into
//! millimetres when no --mm-per-px is given: Farkas, "Anthropometry of the Head and Face" (2nd
//! ed., 1994), ex-ex of North American adults, about 91 mm in men and 88 mm in women; 90 mm is
//! used for a talker of unknown sex.
inline constexpr double kDefaultEyeCornerDistanceMm = 90.0;

//! The dlib model from Debian's libdlib-data. Its training data (iBUG 300-W) restricts
//! commercial use.
inline constexpr const char* kDefaultModelPath =
    "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";

//! A lip paint colour for the chroma-key mode, 8-bit sRGB.
struct LipColour {
    std::array<int, 3> rgb{0, 0, 255};
};

//! Parses "#rrggbb", "rrggbb" or "r,g,b" (0..255) or a name: blue, green, red, magenta, cyan,
//! yellow. \throw oris::InvalidInput naming the value and the expected forms.
LipColour parse_lip_colour(const std::string& text);

struct CaptureOptions {
    std::filesystem::path model = kDefaultModelPath;  //!< dlib 68-point shape predictor
    //! Millimetres per pixel at the lips; empty: from the face scale and eye_corner_distance_mm.
    std::optional<double> mm_per_px;
    double eye_corner_distance_mm = kDefaultEyeCornerDistanceMm;  //!< (40, 150)
    bool smooth = true;               //!< One Euro filter on the landmarks
    double smooth_min_cutoff_hz = 4.0;  //!< cut-off when still, Hz (> 0)
    double smooth_beta = 20.0;        //!< cut-off rise, Hz per face scale per second of speed
    int redetect_every = 25;          //!< confirm with the detector every N frames (>= 1)
    double min_appearance = 0.55;     //!< patch correlation below this: face lost (0..1)
    int neutral_frames = 5;           //!< valid frames averaged as neutral (>= 1)
    //! Which frames are neutral: false = the first valid ones (the clip starts at rest); true =
    //! the run of consecutive valid frames whose lips are least open (a clip that starts
    //! mid-breath, as GRID clips often do, but closes its lips at rest somewhere).
    bool neutral_closed = false;
    //! Painted-lip mode: lips by chroma key in this colour (front and profile).
    std::optional<LipColour> lip_colour;
    double colour_tolerance_deg = 20.0;  //!< hue difference accepted as lip paint, degrees (0, 90]
    //! Profile video, synchronised with the front one, face looking left or right against a
    //! plain background: upper and lower lip protrusion from the silhouette.
    std::optional<std::filesystem::path> profile;
    //! Mm per pixel of the profile video; empty: the front video's.
    std::optional<double> profile_mm_per_px;
    //! Write the video with contour, landmarks and dimensions drawn (.mp4, .avi).
    std::optional<std::filesystem::path> overlay;

    //! \throw oris::InvalidInput naming the field, the value and the rule.
    void validate() const;
};

//! What happened, besides the track.
struct CaptureStats {
    int frames = 0;
    int valid = 0;
    int detector_runs = 0;  //!< full-frame or region detections
    int lost = 0;           //!< times the tracker lost the face
    double seconds = 0;     //!< wall time of the whole capture
};

//! Called after each frame: (frames done, total frames or 0 when unknown).
using ProgressFn = std::function<void(int done, int total)>;

//! Captures a video (any file OpenCV's FFmpeg backend reads, or an image-sequence pattern such
//! as `frames/%04d.png`) into a lip track. Every decoded frame gets a LipFrame; frames without
//! a face are invalid (confidence 0, no dimensions), never dropped and never filled in.
//! Without a profile video, protrusion is not observed (empty).
//! \throw oris::IoError when the video (or profile video) cannot be opened or decodes to no
//!        frame, when the file is truncated (decoding stops well before its stated length),
//!        when the model file is missing or unreadable, or when the overlay cannot be written.
//! \throw oris::InvalidInput when options are out of range, when no frame has a face (naming
//!        the video), or when the profile video does not match the front video's frame count.
LipTrack capture_video(const std::filesystem::path& video,
                       const CaptureOptions& options,
                       CaptureStats* stats = nullptr,
                       const ProgressFn& progress = {});

//! The same, for many videos with one set of options: the landmark model (about 100 MB, most
//! of a short clip's time) is loaded once, by the constructor.
class Capturer {
public:
    //! \throw oris::InvalidInput for options out of range; oris::IoError for a missing model.
    explicit Capturer(CaptureOptions options);
    ~Capturer();
    Capturer(const Capturer&) = delete;
    Capturer& operator=(const Capturer&) = delete;
    //! As capture_video; `stats->seconds` excludes the model loading.
    LipTrack capture(const std::filesystem::path& video,
                     CaptureStats* stats = nullptr,
                     const ProgressFn& progress = {});

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace oris::capture
