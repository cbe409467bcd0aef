#pragma once
//! \file LipTrack: per-frame lip measurements of a video, the meeting point of capture (which
//! makes it) and fit (which turns it into contractions). Plain data; IO in rig/track_io.h.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "rig/vocab/lip_dimensions.h"

namespace oris {

//! Head pose from solvePnP against a generic 3-D face: camera-from-head.
struct HeadPose {
    glm::dvec3 rotation{0.0};        //!< Rodrigues vector, radians
    glm::dvec3 translation_mm{0.0};  //!< head origin in camera coordinates
    double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;
};

inline constexpr int kMouthPointCount = 20;  //!< iBUG points 48..67

struct LipFrame {
    int index = 0;        //!< frame number in the video, from 0
    double time_s = 0;    //!< presentation time
    bool valid = false;   //!< a face was found and measured; invalid frames are kept, never dropped
    double confidence = 0;  //!< 0..1
    std::array<glm::dvec2, kMouthPointCount> mouth_px{};  //!< image pixels, x right, y down
    std::optional<HeadPose> head_pose;
    LipDimensions px;          //!< in image pixels, head-pose corrected
    LipDimensions mm;          //!< px * mm_per_px
    LipDimensions normalised;  //!< (X - X0) / s relative to the track's neutral
};

struct LipTrack {
    int version = 1;
    std::string source;                  //!< the video it came from
    std::optional<std::string> profile;  //!< the profile video, if protrusion was measured
    double fps = 0;
    int width = 0, height = 0;           //!< video frame size, pixels
    double mm_per_px = 0;
    std::string scale_source;            //!< how mm_per_px was obtained (option or assumption)
    double face_scale_px = 0;            //!< s = |P36 - P45| in pixels (median over valid frames)
    LipDimensions neutral_mm;            //!< the neutral reference for relative dimensions
    //! How the neutral frames were chosen ("first-frames", "closed"); empty when not recorded.
    std::string neutral_method;
    //! Which lip landmarks were refined on the image after tracking ("off", or a list such as
    //! "inner,corners"); empty when not recorded (tracks written before it was).
    std::string lip_refinement;
    //! Whether closed inner lips were read from the picture ("off", or "on: N of M valid frames
    //! closed"); empty when not recorded (tracks written before it was).
    std::string lip_closure;
    std::vector<LipFrame> frames;
};

}  // namespace oris
