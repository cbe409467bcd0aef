#include "rig/eyelids.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "rig/vocab/errors.h"
#include "rig/vocab/math.h"

namespace oris::rig {
namespace {

// Vertices within this many face scales below the upper-lid line still count as its margin.
constexpr double kMarginToleranceFraction = 0.015;
// A closed lid overlaps the lower lid by this many face scales at the widest part of the eye (less
// toward the corners), a little in front of it: the lid lines are chords of the curved margins,
// and a lid stopping on them would leave a slit.
constexpr double kOverlapFraction = 0.012, kOverlapForwardFraction = 0.004;
// The muscles' hold on the upper lid margin is full wherever the eye is open at least this share of
// its widest opening, and fades to none toward the corners.
constexpr double kHoldFullOpening = 0.5;
// Nothing farther behind the eye corners than this many face scales moves (the back of the head).
constexpr double kDepthFraction = 0.15;

struct Eye {
    int outer, upper_outer, upper_inner, inner, lower_inner, lower_outer;  // iBUG points
    int blink, cheek;                                                      // channels
    double outward;                                                        // +1: +x is lateral
};
// Subject's right eye 36-41 (x < 0), left eye 42-47.
constexpr Eye kEyes[2] = {{36, 37, 38, 39, 40, 41, kBlinkR, kCheekRaiseR, -1.0},
                          {45, 44, 43, 42, 47, 46, kBlinkL, kCheekRaiseL, +1.0}};

// A lid line: frame-coordinate points ordered by x; `at` interpolates y and z in x by monotone
// cubic Hermite splines (Fritsch & Carlson 1980): smooth through the landmarks, never above or
// below them between two, so a lid raised or closed along it arches instead of peaking at 37/38
// (43/44) as the polyline did on MakeHuman's narrow-set lid landmarks.
struct Line {
    std::vector<glm::dvec3> p;
    std::vector<double> dy, dz;  // slopes at the points
    std::optional<glm::dvec3> at(double x) const {
        if (x < p.front().x || x > p.back().x) return std::nullopt;
        for (std::size_t i = 0; i + 1 < p.size(); ++i)
            if (x <= p[i + 1].x) {
                const double h = p[i + 1].x - p[i].x;
                if (!(h > 0)) return p[i];
                const double t = (x - p[i].x) / h, t2 = t * t, t3 = t2 * t;
                const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2,
                             h11 = t3 - t2;
                return glm::dvec3(x, h00 * p[i].y + h10 * h * dy[i] + h01 * p[i + 1].y + h11 * h * dy[i + 1],
                                  h00 * p[i].z + h10 * h * dz[i] + h01 * p[i + 1].z + h11 * h * dz[i + 1]);
            }
        return p.back();
    }
};

// Fritsch-Carlson slopes of values v at abscissae x: zero at a local extremum, limited so that
// the spline stays monotone between the points.
std::vector<double> monotone_slopes(const std::vector<double>& x, const std::vector<double>& v) {
    const std::size_t n = x.size();
    std::vector<double> secant(n > 1 ? n - 1 : 0), m(n, 0.0);
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const double h = x[i + 1] - x[i];
        secant[i] = h > 0 ? (v[i + 1] - v[i]) / h : 0.0;
    }
    if (n < 2) return m;
    m[0] = secant[0];
    m[n - 1] = secant[n - 2];
    for (std::size_t i = 1; i + 1 < n; ++i)
        m[i] = secant[i - 1] * secant[i] <= 0 ? 0.0 : 0.5 * (secant[i - 1] + secant[i]);
    for (std::size_t i = 0; i + 1 < n; ++i) {
        if (secant[i] == 0) {
            m[i] = m[i + 1] = 0;
            continue;
        }
        const double a = m[i] / secant[i], b = m[i + 1] / secant[i];
        const double r = a * a + b * b;
        if (r > 9) {
            const double tau = 3 / std::sqrt(r);
            m[i] = tau * a * secant[i];
            m[i + 1] = tau * b * secant[i];
        }
    }
    return m;
}

Line make_line(std::vector<glm::dvec3> pts) {
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
    std::vector<double> x, y, z;
    for (const auto& q : pts) {
        x.push_back(q.x);
        y.push_back(q.y);
        z.push_back(q.z);
    }
    return {std::move(pts), monotone_slopes(x, y), monotone_slopes(x, z)};
}

glm::dvec3 in_frame(const Frame& f, const glm::dvec3& p) {
    const glm::dvec3 d = p - f.origin;
    return {glm::dot(d, f.x), glm::dot(d, f.y), glm::dot(d, f.z)};
}

// One eye's lid lines in frame coordinates, from its landmarks (`point(i)`: landmark i in frame
// coordinates), what the lid and hold fields share.
struct EyeLines {
    glm::dvec3 outer, inner;  // the corners
    Line upper, lower;
    double front;   // nothing behind this depth moves (the back of the head)
    double widest;  // the largest height of the upper line over the lower one at its points
};

template <class Point>
EyeLines eye_lines(const Eye& e, const Point& point, double s) {
    EyeLines eye{point(e.outer), point(e.inner), {}, {}, 0, 0};
    eye.upper = make_line({eye.outer, point(e.upper_outer), point(e.upper_inner), eye.inner});
    eye.lower = make_line({eye.outer, point(e.lower_outer), point(e.lower_inner), eye.inner});
    eye.front = std::min(eye.outer.z, eye.inner.z) - kDepthFraction * s;
    for (const auto& q : eye.upper.p)
        if (const auto lq = eye.lower.at(q.x)) eye.widest = std::max(eye.widest, q.y - lq->y);
    return eye;
}

// The upper lid's band, for a vertex `h` above the upper line (kMarginToleranceFraction below it
// still counts as the margin): 1 at the margin falling to 0 at the crease, kUpperLidHeightFraction
// above it; nothing off the band.
std::optional<double> upper_lid_weight(double h, double s) {
    const double upper_height = kUpperLidHeightFraction * s;
    if (h < -kMarginToleranceFraction * s || h >= upper_height) return std::nullopt;
    return 1.0 - smoothstep(0.0, upper_height, std::max(h, 0.0));
}

// How open the eye is at the lid points u over l, as a share of `full` times its widest opening,
// clamped to [0, 1]: 0 at the corners.
double opening_share(const EyeLines& eye, const glm::dvec3& u, const glm::dvec3& l, double full) {
    return eye.widest > 0 ? std::clamp((u.y - l.y) / (full * eye.widest), 0.0, 1.0) : 0.0;
}

}  // namespace

std::vector<double> upper_lid_hold(const Rig& rig, const std::vector<glm::dvec3>& rest) {
    std::vector<double> hold(rest.size(), 1.0);
    for (int i = 36; i <= 47; ++i) {
        const int v = rig.landmarks[i];
        if (v < 0 || static_cast<std::size_t>(v) >= rest.size()) return hold;  // no eyes: nothing held
    }
    const double s = rig.face_scale_mm;
    auto point = [&](int i) { return in_frame(rig.frame, rest[static_cast<std::size_t>(rig.landmarks[i])]); };
    auto region = [&](std::size_t v) { return v < rig.labels.region.size() ? rig.labels.region[v] : 0; };
    for (const Eye& e : kEyes) {
        const EyeLines eye = eye_lines(e, point, s);
        for (std::size_t v = 0; v < rest.size(); ++v) {
            if (region(v) != 0 && region(v) != 3) continue;
            const glm::dvec3 p = in_frame(rig.frame, rest[v]);
            if (p.z < eye.front) continue;
            const auto u = eye.upper.at(p.x), l = eye.lower.at(p.x);
            if (!u || !l) continue;
            if (const auto w = upper_lid_weight(p.y - u->y, s))
                hold[v] = std::min(hold[v], 1.0 - opening_share(eye, *u, *l, kHoldFullOpening) * *w);
        }
    }
    return hold;
}

double clamp_eye(int channel, double c) {
    const auto& r = channel == kBlinkL || channel == kBlinkR ? kBlinkRange
                    : channel == kLipTuck                    ? kLipTuckRange
                                                             : kCheekRaiseRange;
    return std::clamp(c, r[0], r[1]);
}

Eyelids make_eyelids(const Rig& rig, const std::vector<glm::dvec3>& rest, const MouthParts* parts) {
    const Frame& f = rig.frame;
    const double s = rig.face_scale_mm;
    auto to_frame = [&](const glm::dvec3& p) { return in_frame(f, p); };
    auto to_mesh = [&](const glm::dvec3& d) { return d.x * f.x + d.y * f.y + d.z * f.z; };
    auto point = [&](int i) {
        const int v = rig.landmarks[i];
        if (v < 0 || static_cast<std::size_t>(v) >= rest.size())
            throw InvalidInput("eyelids: landmark " + std::to_string(i) + " is absent (the lids need 36-47)");
        return to_frame(rest[static_cast<std::size_t>(v)]);
    };
    std::vector<glm::dvec3> local(rest.size());
    for (std::size_t v = 0; v < rest.size(); ++v) local[v] = to_frame(rest[v]);
    auto region = [&](std::size_t v) { return v < rig.labels.region.size() ? rig.labels.region[v] : 0; };
    std::vector<glm::dvec3> eyeballs;  // frame coordinates
    if (parts)
        for (std::size_t i = 0; i < parts->rest.size(); ++i)
            if (parts->kind[i] == PartKind::Sclera || parts->kind[i] == PartKind::Iris) eyeballs.push_back(to_frame(parts->rest[i]));
    // How far forward a closed-lid point at frame (x, y, z) must come to clear the eyeballs.
    const double near = 0.02 * s, clearance = kLidEyeClearanceFraction * s;
    auto forward_needed = [&](const glm::dvec3& p) {
        double need = 0;
        for (const auto& q : eyeballs)
            if (glm::length(glm::dvec2(q.x - p.x, q.y - p.y)) < near) need = std::max(need, q.z + clearance - p.z);
        return need;
    };

    Eyelids lids;
    const double tolerance = kMarginToleranceFraction * s;
    const double radius = kCheekRadiusFraction * s;
    for (const Eye& e : kEyes) {
        const EyeLines eye = eye_lines(e, point, s);
        const glm::dvec3 &outer = eye.outer, &inner = eye.inner;
        const glm::dvec3 lid_centre = 0.5 * (point(e.lower_outer) + point(e.lower_inner));
        const glm::dvec2 cheek(lid_centre.x + e.outward * 0.03 * s, lid_centre.y - kCheekCentreBelowLidFraction * s);
        auto& blink = lids.basis[static_cast<std::size_t>(e.blink)];
        auto& raise = lids.basis[static_cast<std::size_t>(e.cheek)];
        for (std::size_t v = 0; v < rest.size(); ++v) {
            const glm::dvec3& p = local[v];
            if (region(v) == 2 || p.z < eye.front) continue;  // never the mouth interior or the back
            const auto u = eye.upper.at(p.x), l = eye.lower.at(p.x);
            // Upper lid: from the margin (weight 1) to the crease (0), brought down onto the
            // lower lid at the same x; the corners, where the lines meet, do not move. The lid's
            // inner rim at the margin (labelled eye, as on MakeHuman, whose lid turns in under the
            // landmarks) moves with it: left behind it cut a notch into the raised lid.
            if (u && l && (region(v) == 0 || region(v) == 3)) {
                if (const auto w = upper_lid_weight(p.y - u->y, s)) {
                    const double taper = opening_share(eye, *u, *l, 1.0);
                    const glm::dvec3 overlap(0.0, -kOverlapFraction * s * taper, kOverlapForwardFraction * s * taper);
                    glm::dvec3 d = *w * (*l - *u + overlap);
                    if (!eyeballs.empty()) d.z += forward_needed(p + d);
                    if (glm::length(d) > 0) {
                        blink.vertex.push_back(static_cast<int>(v));
                        blink.displacement.push_back(to_mesh(d));
                    }
                }
            }
            // Cheek raiser: skin below the lower lid (beyond the corners: below the corner).
            if (region(v) != 0) continue;
            const double below = l ? l->y : (p.x * e.outward > outer.x * e.outward ? outer.y : inner.y);
            if (p.y > below + tolerance) continue;
            const double d = glm::length(glm::dvec2(p.x, p.y) - cheek);
            if (d >= radius) continue;
            const double b = (1 - (d / radius) * (d / radius)) * (1 - (d / radius) * (d / radius));
            raise.vertex.push_back(static_cast<int>(v));
            raise.displacement.push_back(to_mesh(glm::dvec3(0.0, kCheekRaiseFraction * s * b, 0.0)));
        }
    }

    // The lower-lip tuck (docs/model.md 6.8): the middle of the lower lip back onto the stop plane
    // and up a little, as the lip is drawn against the upper incisors for /f v/.
    {
        const glm::dvec3 right = point(48), left = point(54), outer = point(57), upper = point(62);
        (void)point(66);
        const double mid_x = 0.5 * (left.x + right.x), half = 0.5 * std::abs(left.x - right.x);
        double stop = upper.z - kLipTuckBehindUpperLipFraction * s;
        if (parts) {
            // the front of the upper incisors, near the midline and up to the lip line
            double front = -1e300;
            const double incisors = 0.04 * s;
            for (std::size_t i = 0; i < parts->rest.size(); ++i) {
                if (parts->kind[i] != PartKind::UpperTeeth) continue;
                const glm::dvec3 q = to_frame(parts->rest[i]);
                if (std::abs(q.x - mid_x) < incisors) front = std::max(front, q.z);
            }
            if (front > -1e300) stop = front + kLipTuckClearanceMm;
        }
        const double reach = kLipTuckBackFraction * s, depth = kLipTuckDepthFraction * s;
        auto& tuck = lids.basis[kLipTuck];
        for (std::size_t v = 0; v < rest.size(); ++v) {
            const double lower = v < rig.labels.lower.size() ? rig.labels.lower[v] : 0.0;
            const bool excluded = v < rig.labels.excluded.size() && rig.labels.excluded[v];
            if (region(v) > 1 || excluded || !(lower > 0)) continue;  // skin and lip of the lower face
            const glm::dvec3& p = local[v];
            const double back = std::min(reach, p.z - stop);
            if (!(back > 0) || p.y > upper.y) continue;
            const double across = 1.0 - smoothstep(kLipTuckFullWidth * half, half, std::abs(p.x - mid_x));
            const double down = 1.0 - smoothstep(outer.y, outer.y - depth, p.y);
            const double w = lower * across * down;
            if (!(w > 0)) continue;
            tuck.vertex.push_back(static_cast<int>(v));
            tuck.displacement.push_back(to_mesh(glm::dvec3(0.0, kLipTuckRise * w * back, -w * back)));
        }
    }
    return lids;
}

void pose_eyelids(const Eyelids& lids, const EyeActivations& c, std::vector<glm::dvec3>& posed) {
    for (int ch = 0; ch < kEyeActuatorCount; ++ch) {
        const double k = clamp_eye(ch, c[static_cast<std::size_t>(ch)]);
        if (k == 0) continue;
        const auto& b = lids.basis[static_cast<std::size_t>(ch)];
        for (std::size_t i = 0; i < b.vertex.size(); ++i)
            posed[static_cast<std::size_t>(b.vertex[i])] += k * b.displacement[i];
    }
}

}  // namespace oris::rig
