#pragma once
//! \file The FACS sign check of an emotion (docs/model.md 7.4): the motion of the brow, eye,
//! cheek and mouth landmarks of a posed face, measured from rest in the rig frame, checked
//! against the sign pattern of the emotion's FACS prototype (docs/model.md 7.2), each motion by
//! a visibility threshold that scales with the face.

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "library/viseme_library.h"
#include "rig/deform.h"
#include "rig/eyelids.h"
#include "rig/rig.h"

namespace oris::library {

//! A motion that must show is at least this fraction of the face scale (~1.8 mm at s ~ 89 mm).
inline constexpr double kFacsVisibleFraction = 0.02;
//! The cheek moves less than the lips: its raise must be at least this fraction (~0.9 mm).
inline constexpr double kFacsCheekFraction = 0.01;
//! A motion that must not go the wrong way may go at most this fraction the wrong way (~0.45 mm).
inline constexpr double kFacsStillFraction = 0.005;
//! Contempt: the raised corner at least this fraction above the other one (~3.1 mm).
inline constexpr double kFacsContemptFraction = 0.035;
//! Jaw-open emotions (surprise): the inner-lip gap at least this fraction above rest (~4.5 mm).
inline constexpr double kFacsJawOpenFraction = 0.05;

//! The cheek patch measured on each side: skin vertices within this fraction of the face scale
//! (frontal projection) of the point below the lower-lid centre kCheekDepth of the way down to
//! the base of the nose (P33's height), on the front surface: the infraorbital triangle.
inline constexpr double kCheekPatchRadiusFraction = 0.06;
inline constexpr double kCheekDepth = 0.6;

//! Landmark motion of a posed face relative to rest, mm, rig frame (+y up, +x subject's left).
//! Pairs are {right, left} (the subject's sides; iBUG 17-21 / 36-41 / 48 are the right's).
struct FaceMotion {
    std::array<double, 2> brow_inner_raise{};  //!< y of P21 / P22
    std::array<double, 2> brow_outer_raise{};  //!< mean y of P17, P18 / P26, P25 (the brow's tail)
    double brow_gap = 0;                       //!< change of the x-distance P21-P22 (< 0: together)
    std::array<double, 2> eye_aperture{};      //!< change of upper lid (37,38 / 43,44) - lower lid (40,41 / 46,47)
    std::array<double, 2> lower_lid_raise{};   //!< y of the lower-lid centre
    std::array<double, 2> cheek_raise{};       //!< mean y of the cheek patch
    std::array<double, 2> corner_raise{};      //!< y of P48 / P54
    std::array<double, 2> corner_out{};        //!< lateral (outward) motion of P48 / P54
    double openness = 0;                       //!< change of the inner-lip gap P62-P66
    double outer_height = 0;                   //!< change of P51-P57 (< 0: lips thinned / pressed)
    double chin_drop = 0;                      //!< -y of P8 (> 0: jaw open)
};

//! The rest-face geometry the measurement needs: the cheek patches (vertex ids per side).
struct FaceMotionSetup {
    std::array<std::vector<int>, 2> cheek;  //!< {right, left}
};

//! \pre rest has the rig's (cut) vertex count. \throw oris::InvalidInput when a brow or eye
//! landmark (17-26, 36-47) is absent or a cheek patch is empty.
FaceMotionSetup face_motion_setup(const rig::Rig& rig, const std::vector<glm::dvec3>& rest);

//! The motion of `posed` from `rest`. \pre both have the rig's (cut) vertex count.
FaceMotion measure_face_motion(const rig::Rig& rig,
                               const FaceMotionSetup& setup,
                               const std::vector<glm::dvec3>& posed,
                               const std::vector<glm::dvec3>& rest);

//! One criterion of a prototype: e.g. "corners up", value 3.2 mm, needs >= 1.8 mm.
struct FacsCriterion {
    std::string what;
    double value_mm = 0;
    double threshold_mm = 0;
    bool at_least = true;  //!< value >= threshold, else value <= threshold
    bool pass = false;
};

struct FacsCheck {
    int emotion = 0;  //!< kEmotionNames index
    std::vector<FacsCriterion> criteria;
    bool pass = false;
    //! The failed criteria as "what value (needs >= threshold)", "; "-separated; empty if pass.
    std::string failures() const;
};

//! Checks a measured motion against the FACS prototype of emotion `emotion` (kEmotionNames
//! index; docs/model.md 7.4 lists the criteria). \pre 0 <= emotion < kEmotionCount
FacsCheck check_facs(int emotion, const FaceMotion& motion, double face_scale_mm);

//! Emotion `emotion` of `lib` posed at full weight: its contractions by the muscles, then its eye
//! channels (library/eyes.h) by the lids. \pre lids were made for the deformer's rig and rest.
std::vector<glm::dvec3> pose_emotion(const VisemeLibrary& lib,
                                     int emotion,
                                     const rig::Deformer& deformer,
                                     const rig::Eyelids& lids);

//! Every emotion of `lib` posed on the deformer's face and checked (kEmotionNames order).
std::vector<FacsCheck> check_emotions(const VisemeLibrary& lib, const rig::Deformer& deformer);

}  // namespace oris::library
