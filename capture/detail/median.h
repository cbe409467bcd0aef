#pragma once
//! \file The median capture takes of its samples (the face scale over a clip's frames, the skin's
//! and the lips' colour in a mouth crop): the upper of the two middle values for an even count.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace oris::capture::detail {

//! The upper median of `v`; 0 for none.
inline double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

}  // namespace oris::capture::detail
