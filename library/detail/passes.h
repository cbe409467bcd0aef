#pragma once
//! \file Building blocks of the animator's passes, shared by the whole-transcript animator
//! (library/animate.cpp) and the streaming one (library/stream.cpp) so that both compute every
//! pass with the same arithmetic (docs/model.md 11). Internal: not part of the installed API.

#include <algorithm>
#include <cstddef>
#include <span>

#include "library/animate.h"

namespace oris::library::detail {

inline constexpr double kKeyMergeS = 1e-9;         //!< keys closer than this are one key
//! A pause longer than twice this has two rest keys, this far inside either end (docs/model.md
//! 11.1): the lips close within about a phone's length after the speech and open as late before it.
inline constexpr double kPauseReachS = 0.1;
inline constexpr double kMaxDynamicsStepS = 1e-3;  //!< integration sub-step of the muscle dynamics

//! Cubic Hermite on [x0, x1] through y0, y1 with tangents m0, m1, at t.
inline double hermite(double x0, double x1, double y0, double y1, double m0, double m1, double t) {
    const double h = x1 - x0;
    const double s = (t - x0) / h;
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * m0 + (-2 * s3 + 3 * s2) * y1 +
           (s3 - s2) * h * m1;
}

//! Linear interpolation on [x0, x1] at t.
inline double lerp(double x0, double x1, double y0, double y1, double t) {
    const double s = (t - x0) / (x1 - x0);
    return y0 + s * (y1 - y0);
}

//! Fritsch-Carlson monotone tangents computed left to right as points arrive. The limiter step k
//! reads the initial tangent of point k + 1, which needs point k + 2, so tangent k is final once
//! point k + 2 has arrived; finish() (no more points) gives the last two.
class MonotoneTangents {
public:
    //! Appends point (x, y), x increasing; writes the tangent that became final, if any, to
    //! out[0] and returns how many (0 or 1).
    int push(double x, double y, double* out);
    //! No more points: writes the remaining tangents (1, or 2 when there were >= 2 points) and
    //! returns how many.
    int finish(double* out) const;

private:
    static void limit(double d, double& mk, double& mk1);
    std::size_t count_ = 0;
    double x_ = 0, y_ = 0;  //!< the last point
    double d_ = 0;          //!< slope from the point before it to the last point
    double m_ = 0;          //!< tangent of the point before the last, limited from the left
};

//! Unnormalised Cohen-Massaro dominance of each key on actuator p at time t, exp(log D_s - max),
//! written to w[0 .. keys.size()); returns their sum, 0 when no key has alpha > 0 on p.
double dominance(std::span<const Key> keys, double t, int p, const DominanceTable& dom, double* w);

//! The coarticulated value of actuator p at t over `keys` (w: scratch of keys.size()).
double coarticulate_at(std::span<const Key> keys, double t, int p, const DominanceTable& dom, double* w);

//! One semi-implicit Euler step of x'' = w^2 (target - x) - 2 w x' (critical damping, unit mass).
inline void spring_step(double& x, double& v, double target, double dt, double omega) {
    v += dt * (omega * omega * (target - x) - 2 * omega * v);
    x += dt * v;
}

//! The muscle dynamics' state: time, contractions, their rates, and the key whose target drives
//! them (the first key with t + lead < end_s, else the last; keys' end times never decrease).
struct DynamicsState {
    double t = 0;
    Activations x, v;
    std::size_t target = 0;
};

//! Advances `s` to time `to` in sub-steps of at most kMaxDynamicsStepS, the last landing on `to`;
//! on_step(dt, target_key) is called before each sub-step (the streaming animator integrates its
//! morph weights in the same steps).
template <class OnStep>
void advance_dynamics(DynamicsState& s,
                      std::span<const Key> keys,
                      double to,
                      double omega,
                      double lead,
                      OnStep&& on_step) {
    while (s.t < to - 1e-12) {
        const double dt = std::min(kMaxDynamicsStepS, to - s.t);
        while (s.target + 1 < keys.size() && !(s.t + lead < keys[s.target].end_s)) ++s.target;
        on_step(dt, s.target);
        const Activations& xt = keys[s.target].target;
        for (int p = 0; p < kActuatorCount; ++p) spring_step(s.x[p], s.v[p], xt[p], dt, omega);
        s.t += dt;
    }
}

}  // namespace oris::library::detail
