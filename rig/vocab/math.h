#pragma once
//! \file Small numeric helpers shared by the rig's placement and deformation.

#include <algorithm>

namespace oris {

//! Hermite smoothstep: 0 at or below e0, 1 at or above e1, 3t² − 2t³ between (e0 < e1).
inline double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

}  // namespace oris
