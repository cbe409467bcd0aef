#pragma once
//! \file Numbers as text, the same way in every report, file and message.

#include <cstdio>
#include <string>

namespace oris {

//! Fixed-point with `decimals` digits after the point: fixed(1.23456, 2) == "1.23".
inline std::string fixed(double v, int decimals) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    return b;
}

//! The shortest of fixed or exponent form with `digits` significant digits, as C's %g and an
//! unformatted std::ostream write it: general(0.5) == "0.5", general(1e-7) == "1e-07".
inline std::string general(double v, int digits = 6) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    return b;
}

}  // namespace oris
