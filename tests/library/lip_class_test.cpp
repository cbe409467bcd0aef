// The library's phone rules are functions of the phone table's lip class: each equals the set of
// codes it was written as before the phone table (copied here as the reference).

#include <gtest/gtest.h>

#include <algorithm>

#include "library/animate.h"
#include "library/lip_checks.h"

namespace oris::library {
namespace {

bool in(std::string_view c, std::initializer_list<std::string_view> set) {
    return std::find(set.begin(), set.end(), c) != set.end();
}

LipRequirement old_lip_requirement(std::string_view c) {
    if (in(c, {"p", "b", "m"})) return LipRequirement::Closed;
    if (in(c, {"f", "v"})) return LipRequirement::TeethTuck;
    if (in(c, {"w", "uw", "uh"})) return LipRequirement::RoundedProtruded;
    if (in(c, {"ow", "oy", "ao"})) return LipRequirement::Rounded;
    if (in(c, {"aa", "ah", "ae", "ay", "aw"})) return LipRequirement::Open;
    return LipRequirement::None;
}

bool old_closure(std::string_view c) { return in(c, {"p", "b", "m", "f", "v"}); }
bool old_rounded(std::string_view c) {
    return in(c, {"w", "uw", "uh", "ow", "oy", "ao", "yu", "ur", "or"});
}
bool old_weak(std::string_view c) {
    return in(c, {"hx", "ax", "ix", "q", "t", "d", "n", "k", "g", "nx", "ll", "lx", "el", "en",
                  "dx", "tx", "dz", "s", "z", "th", "dh"});
}

TEST(LipClass, LipRequirementOfEveryCode) {
    for (int v = 0; v < kVisemeCount; ++v)
        EXPECT_EQ(lip_requirement(v), old_lip_requirement(kVisemeCodes[static_cast<std::size_t>(v)]))
            << kVisemeCodes[static_cast<std::size_t>(v)];
    EXPECT_EQ(lip_requirement(-1), LipRequirement::None);
    EXPECT_EQ(lip_requirement(kVisemeCount), LipRequirement::None);
}

TEST(LipClass, ClosuresAndDominanceGroupsOfEveryCode) {
    const DominanceTable d = default_dominance();
    for (int v = 0; v < kVisemeCount; ++v) {
        const std::string_view c = kVisemeCodes[static_cast<std::size_t>(v)];
        EXPECT_EQ(is_closure_code(v), old_closure(c)) << c;
        const bool strong = old_closure(c) || old_rounded(c);
        const double a = v == 0 ? 0.5 : strong ? 1.0 : old_weak(c) ? 0.2 : 0.6;
        const auto& row = d.alpha[static_cast<std::size_t>(v)];
        for (int p = 0; p < kActuatorCount; ++p) {
            double want = a;
            if (p == kJawId && strong) want = old_closure(c) ? 1.0 : 0.6;
            EXPECT_EQ(row[static_cast<std::size_t>(p)], want) << c << " actuator " << p;
        }
        if (old_closure(c)) {
            const auto act = closure_actuators(v);
            EXPECT_EQ(act.size(), in(c, {"f", "v"}) ? 3u : 7u) << c;
        } else {
            EXPECT_TRUE(closure_actuators(v).empty()) << c;
        }
    }
    EXPECT_FALSE(is_closure_code(-1));
}

}  // namespace
}  // namespace oris::library
