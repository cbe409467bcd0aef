// The one phone table: every table derived from it equals the table it replaced (copied here as
// the reference, from the tree before issue 10), and every ARPAbet, TIMIT and espeak-ng name maps
// onto a row.

#include "speech/phone_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "speech/align.h"
#include "speech/labels.h"
#include "speech/phonemes.h"
#include "speech/transcript.h"

namespace oris::speech {
namespace {

bool in(std::string_view c, std::initializer_list<std::string_view> set) {
    return std::find(set.begin(), set.end(), c) != set.end();
}

// ---- the tables as they were before the phone table -----------------------------------------

constexpr std::array<std::string_view, 56> kOldCodes = {
    "_",  "iy", "ih", "ey", "eh", "ae", "aa", "ay", "aw", "ah", "ao", "ow", "oy", "uh",
    "uw", "rr", "yu", "ax", "ix", "ir", "er", "ar", "or", "ur", "w",  "y",  "r",  "ll",
    "hx", "rx", "lx", "m",  "n",  "nx", "el", "dz", "en", "f",  "v",  "th", "dh", "s",
    "z",  "sh", "zh", "p",  "b",  "t",  "d",  "k",  "g",  "dx", "tx", "q",  "ch", "jh"};

constexpr std::array<std::string_view, 39> kOldArpabet = {
    "aa", "ae", "ah", "ao", "aw", "ay", "b",  "ch", "d", "dh", "eh", "er", "ey",
    "f",  "g",  "hh", "ih", "iy", "jh", "k",  "l",  "m", "n",  "ng", "ow", "oy",
    "p",  "r",  "s",  "sh", "t",  "th", "uh", "uw", "v", "w",  "y",  "z",  "zh"};
constexpr std::array<std::string_view, 15> kOldArpaVowels = {
    "aa", "ae", "ah", "ao", "aw", "ay", "eh", "er", "ey", "ih", "iy", "ow", "oy", "uh", "uw"};

std::optional<char> old_perceptual_class(std::string_view c) {
    if (in(c, {"p", "b", "m"})) return 'a';
    if (c == "w") return 'b';
    if (in(c, {"f", "v"})) return 'c';
    if (in(c, {"ae", "eh", "ih"})) return 'd';
    if (c == "ow") return 'e';
    if (in(c, {"r", "rx"})) return 'f';
    if (c == "ao") return 'g';
    if (in(c, {"sh", "zh", "z"})) return 'h';
    return std::nullopt;
}

constexpr std::array<std::string_view, 56> kOldMeta = {
    "sil", "ih", "ih", "E",  "E",  "aa", "aa", "aa", "aa", "aa", "oh", "oh", "oh", "ou",
    "ou",  "RR", "ou", "aa", "ih", "ih", "E",  "aa", "oh", "ou", "ou", "ih", "RR", "nn",
    "",    "RR", "nn", "PP", "nn", "kk", "nn", "DD", "nn", "FF", "FF", "TH", "TH", "SS",
    "SS",  "CH", "CH", "PP", "PP", "DD", "DD", "kk", "kk", "DD", "DD", "",   "CH", "CH"};

char old_rhubarb_shape(std::string_view c) {
    if (c == "_") return 'X';
    if (in(c, {"p", "b", "m"})) return 'A';
    if (in(c, {"f", "v"})) return 'G';
    if (in(c, {"uw", "w", "uh", "ow", "yu", "ur", "or"})) return 'F';
    if (in(c, {"ao", "oy", "rr", "r", "rx", "er", "sh", "zh", "ch", "jh"})) return 'E';
    if (in(c, {"aa", "ah", "ay", "aw", "ar"})) return 'D';
    if (in(c, {"ae", "eh", "ey", "ih", "ax", "ir"})) return 'C';
    if (in(c, {"ll", "lx", "el"})) return 'H';
    return 'B';
}

// speech/phonemes.cpp kEspeak (espeak-ng -> DECtalk) and speech/align.cpp kEspeakArpabet
// (espeak-ng -> ARPAbet) as they were.
struct OldPair {
    std::string_view name, to;
};
constexpr OldPair kOldEspeakDectalk[] = {
    {"@", "ax"},  {"@2", "ax"},  {"@5", "ax"},  {"@-", "ax"},   {"@L", "el"},  {"@r", "rr"},
    {"3", "rr"},  {"3:", "rr"},  {"a", "ae"},   {"a#", "ax"},   {"a2", "ax"},  {"aa", "ae"},
    {"A:", "aa"}, {"A@", "ar"},  {"A", "aa"},   {"aI", "ay"},   {"aI@", "ay"}, {"aI3", "ay"},
    {"aU", "aw"}, {"aU@", "aw"}, {"e", "eh"},   {"e@", "er"},   {"eI", "ey"},  {"E", "eh"},
    {"E2", "eh"}, {"E@", "er"},  {"i", "iy"},   {"i:", "iy"},   {"i@", "ir"},  {"i@3", "ir"},
    {"I", "ih"},  {"I#", "ix"},  {"I2", "ix"},  {"0", "aa"},    {"0@", "or"},  {"O", "ao"},
    {"O:", "ao"}, {"O@", "or"},  {"o@", "or"},  {"OI", "oy"},   {"o", "ow"},   {"oU", "ow"},
    {"oU#", "ow"}, {"u", "uw"},  {"u:", "uw"},  {"u@", "ur"},   {"U", "uh"},   {"U@", "ur"},
    {"V", "ah"},  {"p", "p"},    {"b", "b"},    {"t", "t"},     {"d", "d"},    {"k", "k"},
    {"g", "g"},   {"f", "f"},    {"v", "v"},    {"T", "th"},    {"D", "dh"},   {"s", "s"},
    {"z", "z"},   {"S", "sh"},   {"Z", "zh"},   {"h", "hx"},    {"tS", "ch"},  {"dZ", "jh"},
    {"m", "m"},   {"n", "n"},    {"N", "nx"},   {"l", "ll"},    {"L", "el"},   {"r", "r"},
    {"r-", "rx"}, {"j", "y"},    {"w", "w"},    {"W", "w"},     {"x", "k"},    {"?", "q"},
    {"t#", "dx"}, {"d#", "dx"},  {"n-", "en"},  {"m-", "m"},    {"l-", "el"},  {"z#", "z"},
    {"s2", "s"},  {"_", "_"},    {"_:", "_"},   {"_!", "_"},
};
constexpr OldPair kOldEspeakArpabet[] = {
    {"@", "ah"}, {"@2", "ah"}, {"@5", "ah"}, {"@-", "ah"}, {"@L", "ah l"}, {"@r", "er"},
    {"3", "er"}, {"3:", "er"}, {"a", "ae"}, {"a#", "ah"}, {"a2", "ah"}, {"aa", "ae"},
    {"A:", "aa"}, {"A@", "aa r"}, {"A", "aa"}, {"aI", "ay"}, {"aI@", "ay er"}, {"aI3", "ay er"},
    {"aU", "aw"}, {"aU@", "aw er"}, {"e", "eh"}, {"e@", "eh r"}, {"eI", "ey"}, {"E", "eh"},
    {"E2", "eh"}, {"E@", "eh r"}, {"i", "iy"}, {"i:", "iy"}, {"i@", "ih r"}, {"i@3", "ih r"},
    {"I", "ih"}, {"I#", "ih"}, {"I2", "ih"}, {"0", "aa"}, {"0@", "aa r"}, {"O", "ao"},
    {"O:", "ao"}, {"O2", "ao"}, {"O@", "ao r"}, {"o@", "ao r"}, {"OI", "oy"}, {"o", "ow"},
    {"oU", "ow"}, {"oU#", "ow"}, {"u", "uw"}, {"u:", "uw"}, {"u@", "uh r"}, {"U", "uh"},
    {"U@", "uh r"}, {"V", "ah"},
    {"p", "p"}, {"b", "b"}, {"t", "t"}, {"d", "d"}, {"k", "k"}, {"g", "g"}, {"f", "f"},
    {"v", "v"}, {"T", "th"}, {"D", "dh"}, {"s", "s"}, {"z", "z"}, {"S", "sh"}, {"Z", "zh"},
    {"h", "hh"}, {"tS", "ch"}, {"dZ", "jh"}, {"m", "m"}, {"n", "n"}, {"N", "ng"}, {"l", "l"},
    {"L", "l"}, {"r", "r"}, {"r-", "r"}, {"j", "y"}, {"w", "w"}, {"W", "w"}, {"x", "k"},
    {"?", "t"}, {"t#", "t"}, {"d#", "d"}, {"n-", "ah n"}, {"m-", "ah m"}, {"l-", "ah l"},
    {"z#", "z"}, {"s2", "s"}, {"t2", "t"},
};

std::vector<std::string> words_of(std::string_view s) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
        if (c == ' ') {
            if (!cur.empty()) out.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    if (!cur.empty()) out.push_back(cur);
    return out;
}

// ---- derived tables equal the old ones ------------------------------------------------------

TEST(PhoneTable, CodesInTheirOrder) {
    for (std::size_t i = 0; i < kOldCodes.size(); ++i) {
        EXPECT_EQ(kVisemeCodes[i], kOldCodes[i]) << i;
        EXPECT_EQ(viseme_index(kOldCodes[i]), static_cast<int>(i));
        EXPECT_FALSE(kPhoneTable[i].example.empty()) << kOldCodes[i];
    }
    EXPECT_EQ(viseme_index("zz"), -1);
}

TEST(PhoneTable, VowelsTable2AndMetaColumns) {
    for (int c = 0; c < kVisemeCount; ++c) {
        const auto name = kOldCodes[static_cast<std::size_t>(c)];
        EXPECT_EQ(is_vowel(c), (c >= 1 && c <= 23) || name == "el" || name == "en") << name;
        EXPECT_EQ(perceptual_class(c), old_perceptual_class(name)) << name;
        const auto m = meta_viseme(c);
        const auto old = kOldMeta[static_cast<std::size_t>(c)];
        if (old.empty()) {
            EXPECT_FALSE(m) << name;
        } else {
            ASSERT_TRUE(m) << name;
            EXPECT_EQ(kMetaVisemeNames[static_cast<std::size_t>(*m)], old) << name;
        }
        EXPECT_EQ(kPhoneTable[static_cast<std::size_t>(c)].lip == LipClass::Silence, c == 0);
    }
    EXPECT_FALSE(is_vowel(-1));
    EXPECT_FALSE(is_vowel(kVisemeCount));
}

TEST(PhoneTable, RhubarbShapeIsItsLipClassRule) {
    for (int c = 0; c < kVisemeCount; ++c)
        EXPECT_EQ(rhubarb_shape(c), old_rhubarb_shape(kOldCodes[static_cast<std::size_t>(c)]))
            << kOldCodes[static_cast<std::size_t>(c)];
    EXPECT_EQ(rhubarb_shape(-1), 'X');
    EXPECT_EQ(rhubarb_shape(kVisemeCount), 'X');
}

TEST(PhoneTable, ArpabetNamesAndVowels) {
    EXPECT_EQ(kArpabetPhones, kOldArpabet);
    for (const auto p : kOldArpabet) {
        const bool vowel =
            std::find(kOldArpaVowels.begin(), kOldArpaVowels.end(), p) != kOldArpaVowels.end();
        EXPECT_EQ(is_arpabet_vowel(p), vowel) << p;
        const auto c = arpabet_code(p);
        ASSERT_TRUE(c) << p;
        EXPECT_EQ(map_phone(p, PhoneSet::Arpabet), c) << p;
        EXPECT_EQ(is_vowel(*c), vowel) << p << ": its DECtalk row's vowel column";
    }
    EXPECT_FALSE(arpabet_code("dx"));
    EXPECT_FALSE(arpabet_code("AA"));  // lower case only
}

TEST(PhoneTable, EveryTimitNameMapsToARow) {
    for (const auto& n : kTimitNames) {
        const auto c = map_phone(n.name, PhoneSet::Timit);
        ASSERT_TRUE(c) << n.name;
        EXPECT_GE(*c, 0);
        EXPECT_LT(*c, kVisemeCount);
    }
    for (const auto p : kArpabetPhones) EXPECT_TRUE(map_phone(p, PhoneSet::Timit)) << p;
}

TEST(PhoneTable, OneEspeakTableGivesBothOldTables) {
    for (const auto& o : kOldEspeakDectalk) {
        EXPECT_EQ(map_phone(o.name, PhoneSet::Espeak), viseme_index(o.to)) << o.name;
        EXPECT_TRUE(std::any_of(std::begin(kEspeakNames), std::end(kEspeakNames),
                                [&](const EspeakName& e) { return e.name == o.name; }))
            << o.name;
    }
    for (const auto& o : kOldEspeakArpabet)
        EXPECT_EQ(espeak_to_arpabet(o.name), words_of(o.to)) << o.name;
    std::set<std::string_view> names;
    for (const auto& e : kEspeakNames) {
        EXPECT_TRUE(names.insert(e.name).second) << "twice: " << e.name;
        EXPECT_GE(viseme_index(e.code), 0) << e.name << ": every espeak-ng name has a DECtalk code";
        if (e.code != "_") {
            EXPECT_FALSE(e.arpabet.empty()) << e.name << ": and ARPAbet phones";
        }
        for (const auto& p : words_of(e.arpabet)) {
            EXPECT_TRUE(arpabet_code(p)) << e.name << " -> " << p;
        }
    }
}

TEST(PhoneTable, OneSilenceSet) {
    for (const auto l : kPauseLabels) {
        EXPECT_TRUE(is_pause_label(l)) << l;
        for (auto set : {PhoneSet::Arpabet, PhoneSet::Timit, PhoneSet::Dectalk})
            EXPECT_EQ(map_phone(l, set), 0) << l;
    }
    EXPECT_TRUE(is_pause_label("SIL"));
    EXPECT_FALSE(is_pause_label("s"));
}

}  // namespace
}  // namespace oris::speech
