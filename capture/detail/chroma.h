#pragma once
//! \file Private: painted lips by chroma key (front) and lip protrusion from a profile view.

#include <array>
#include <optional>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

namespace oris::capture::detail {

//! Lip paint in 8-bit sRGB and how far in hue (degrees) a pixel may be from it.
struct ChromaKey {
    std::array<int, 3> rgb{0, 0, 255};
    double hue_tolerance_deg = 20.0;
};

//! Lip-paint mask of a BGR frame: 255 where the pixel's hue is within the tolerance of the
//! paint's, its saturation at least kMinSaturation and its value at least kMinValue. Hue is kept
//! by shading (darker) and by white highlights (less saturated), which is why it is the key;
//! a blend with skin at the paint's edge turns the hue.
cv::Mat lip_mask(const cv::Mat& bgr, const ChromaKey& key);

//! The 20 mouth points (iBUG 48..67, image pixels) of painted lips seen from the front: corners
//! at the mask's leftmost and rightmost pixels, midline points where the vertical line halfway
//! between the corners enters and leaves the paint, the inner points at the edges of the
//! unpainted gap between the lips (both at the lips' meeting line when closed), the others at a
//! sixth and a third of the width from the midline. Empty when no paint is found.
std::optional<std::array<glm::dvec2, 20>> painted_mouth(const cv::Mat& bgr, const ChromaKey& key);

//! Profile view: the column (image x, pixels) of the upper and of the lower lip on the silhouette.
//! `facing` is +1 when the face looks toward +x in the image, -1 toward -x. With a key: the
//! front edge of the head's silhouette where the paint begins (upper vermilion border, P51 on
//! the midline) and where it ends (lower vermilion border, P57). Without a key, the lips are found on the
//! silhouette against the plain background (the colour of the image border): below the nose tip
//! (the frontmost point of the silhouette), the first two forward bulges are the upper and the
//! lower lip.
struct ProfileLips {
    double upper_front_px = 0, lower_front_px = 0;
    int facing = 1;
};
std::optional<ProfileLips> profile_lips(const cv::Mat& bgr, const std::optional<ChromaKey>& key);

}  // namespace oris::capture::detail
