#pragma once
//! \file Reference video in, per-frame lip measurements out (docs/model.md 0.3): `capture_video`.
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
//! Optionally (`refine_lips`, off by default) chosen mouth landmarks are moved onto the nearest
//! strong lip-colour edge before smoothing (detail/lip_refine.h).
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

//! Default outer-eye-corner (exocanthion to exocanthion, ex-ex) distance, mm, used to turn
//! pixels into millimetres when no --mm-per-px is given: a round adult value for a talker of
//! unknown sex and origin. Farkas' "Anthropometry of the Head and Face" (2nd ed., 1994) is the
//! usual source for North American adults (about 91 mm in men and 88 mm in women, as quoted in
//! this project; not checked against the book). Published means found and checked differ by
//! population: Hong Kong Chinese young adults 93.0 mm (men) and 88.4 mm (women) (BioMed Res.
//! Int. 2013, 821428, table 2); 98.2 and 94.4 mm in the adult sample of J. Korean Assoc.
//! Maxillofac. Plast. Reconstr. Surg. 2019, s40902-019-0191-7, table 9. So mm from this are
//! uncertain by about 5-10 % for any one talker; calibrate with --mm-per-px where it matters.
inline constexpr double kDefaultEyeCornerDistanceMm = 90.0;

//! How often the tracked face is confirmed by the face detector (near its last place), in frames,
//! when tracking has not lost it: 10 s at 25 fps. Between confirmations the shape predictor runs
//! on a box predicted from the previous frame's landmarks, and a face the appearance check loses
//! is found again by the full-frame detector at once, so the confirmation is only a safety net
//! for long takes. It was every 25 frames; on the bundled GRID clips the tracked lips are as close
//! to those of a detection on every frame without the confirmations as with them (`ctest -R
//! TrackedLips`), and a confirmation near the face costs ~4.4 ms, ~25 runs of the landmark
//! predictor: the two of a 3-s clip were about a sixth of its capture time (~9 of ~50 ms).
inline constexpr int kDefaultRedetectEvery = 250;

//! While no face is found (the clip's start, a cut-away, undecodable frames), the full-frame
//! detector searches every this many frames, not every frame; when it finds the face, the frames
//! skipped since its last search are tracked backward from it, so a face that comes back is
//! measured from the frame it came back on as before (`ctest -R FaceLeaves`, `-R SearchEvery`).
//! A full-frame search costs as much as ~50 runs of the landmark predictor (GRID, 360x288:
//! ~8 ms); s1_pbwx1s starts with 12 undecodable grey frames, which were 13 of the 22 detections
//! of the bundled batch.
inline constexpr int kDefaultSearchEvery = 4;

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

//! The neutral frames of a clip, the reference of its relative and normalised dimensions.
enum class NeutralChoice {
    FirstFrames,  //!< the first valid frames: for a clip that starts at rest
    Closed,       //!< the run of consecutive valid frames whose lips are least open: the rest
                  //!< closure of a clip that starts mid-breath, as GRID clips do
};

//! Lip-contour refinement after tracking (capture/README.md, "Lip-contour refinement"): which
//! landmarks are moved along their contour normals to the strongest nearby edge of lip colour.
//! Off by default: on oris's own renders the inner midline and the corners bring openness and
//! width nearer the mesh's (kOnRefinement, "--refine-lips on"), but on the GRID clips, the only
//! real video at hand and without ground truth, the inner midline moves swwp2s's openness
//! extremes off the phones that should hold them and the corners follow the end of the red
//! vermilion, inside the commissure (bbaf2n: up to 5.5 mm narrower). See capture/README.md.
struct LipRefinement {
    bool inner = false;    //!< the inner midline points 61-63, 65-67 (openness)
    bool corners = false;  //!< the corners 48, 54, along the mouth's axis (width)
    bool outer = false;    //!< the outer contour 49-53, 55-59 (outer height)
    bool any() const { return inner || corners || outer; }
    bool operator==(const LipRefinement&) const = default;
};

//! "--refine-lips on": the parts that measurably helped on the renders.
inline constexpr LipRefinement kOnRefinement{true, true, false};

//! "first-frames", "closed" / "off", or the parts refined, comma-separated, in the order
//! "inner,corners,outer": the names of the command line and of the track file. The refinement
//! parser also takes "on" (kOnRefinement) and "all". The parsers throw oris::InvalidInput
//! naming the value.
const char* to_string(NeutralChoice c);
std::string to_string(const LipRefinement& r);
NeutralChoice parse_neutral_choice(const std::string& text);
LipRefinement parse_lip_refinement(const std::string& text);

struct CaptureOptions {
    std::filesystem::path model = kDefaultModelPath;  //!< dlib 68-point shape predictor
    //! Millimetres per pixel at the lips; empty: from the face scale and eye_corner_distance_mm.
    std::optional<double> mm_per_px;
    double eye_corner_distance_mm = kDefaultEyeCornerDistanceMm;  //!< (40, 150)
    bool smooth = true;               //!< One Euro filter on the landmarks
    double smooth_min_cutoff_hz = 4.0;  //!< cut-off when still, Hz (> 0)
    double smooth_beta = 20.0;        //!< cut-off rise, Hz per face scale per second of speed
    int redetect_every = kDefaultRedetectEvery;  //!< confirm with the detector every N frames (>= 1)
    //! While no face is found, search every N frames (>= 1; kDefaultSearchEvery). With
    //! refine_lips the search runs on every frame (refinement needs the colour frame).
    int search_every = kDefaultSearchEvery;
    double min_appearance = 0.55;     //!< patch correlation below this: face lost (0..1)
    int neutral_frames = 5;           //!< valid frames averaged as neutral (>= 1)
    //! Which frames are neutral (NeutralChoice).
    NeutralChoice neutral = NeutralChoice::Closed;
    //! Which lip landmarks are moved onto the lip-colour edge after tracking (LipRefinement);
    //! not used in painted-lip mode, whose points come from the paint's edges already.
    LipRefinement refine_lips;
    //! Lip closure (capture/README.md, "Lip closure"; detail/lip_closure.h): on a frame whose
    //! picture between dlib's inner-lip points shows only lip (no dark cavity, no teeth) and
    //! whose inner gap is small, the inner lips are taken as closed (each inner pair moved to its
    //! midpoint: openness 0), and dlib's gap on those frames, the clip's closed-lip offset, is
    //! taken off the others. Needs colour frames; not in painted-lip mode. Off by default: it
    //! reads s1's closures right, but `oris eval resynth` within talker falls from 0.72 to 0.65
    //! with it (capture/README.md).
    bool lip_closure = false;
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
