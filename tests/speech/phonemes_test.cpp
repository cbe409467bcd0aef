#include "speech/phonemes.h"

#include <gtest/gtest.h>

#include <set>

#include "library/viseme_library.h"
#include "rig/vocab/errors.h"

namespace oris::speech {
namespace {

int code(std::string_view c) {
    const int i = viseme_index(c);
    EXPECT_GE(i, 0) << c;
    return i;
}

std::vector<int> codes_of(const std::vector<MappedPhone>& m) {
    std::vector<int> out;
    for (const auto& p : m) out.push_back(p.code);
    return out;
}

std::vector<int> word(std::initializer_list<std::string> phones, PhoneSet set) {
    const std::vector<std::string> v(phones);
    return codes_of(map_word(v, set));
}

std::vector<int> dt(std::initializer_list<std::string_view> names) {
    std::vector<int> out;
    for (auto n : names) out.push_back(code(n));
    return out;
}

TEST(Phonemes, ArpabetOneToOneIgnoresStress) {
    for (std::string_view same :
         {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "EY", "IH", "IY", "OW", "OY",
          "UH", "UW", "B",  "CH", "D",  "DH", "F",  "G",  "JH", "K",  "M",  "N",
          "P",  "R",  "S",  "SH", "T",  "TH", "V",  "W",  "Z",  "ZH"}) {
        std::string l(same);
        for (auto& c : l) c = static_cast<char>(std::tolower(c));
        EXPECT_EQ(map_phone(same, PhoneSet::Arpabet), code(l)) << same;
        EXPECT_EQ(map_phone(std::string(same) + "1", PhoneSet::Arpabet), code(l)) << same;
    }
    EXPECT_EQ(map_phone("ER0", PhoneSet::Arpabet), code("rr"));
    EXPECT_EQ(map_phone("ER1", PhoneSet::Arpabet), code("rr"));
    EXPECT_EQ(map_phone("HH", PhoneSet::Arpabet), code("hx"));
    EXPECT_EQ(map_phone("L", PhoneSet::Arpabet), code("ll"));
    EXPECT_EQ(map_phone("NG", PhoneSet::Arpabet), code("nx"));
    EXPECT_EQ(map_phone("Y", PhoneSet::Arpabet), code("y"));
    EXPECT_EQ(map_phone("AH0", PhoneSet::Arpabet), code("ax"));
    EXPECT_EQ(map_phone("aa1", PhoneSet::Arpabet), code("aa"));  // case-insensitive
    for (std::string_view p : {"sil", "sp", "pau", "SIL"})
        EXPECT_EQ(map_phone(p, PhoneSet::Arpabet), 0) << p;
    EXPECT_FALSE(map_phone("XX", PhoneSet::Arpabet));
    EXPECT_FALSE(map_phone("dx", PhoneSet::Arpabet));  // a TIMIT label, not ARPAbet
}

TEST(Phonemes, ArpabetContextRules) {
    using P = PhoneSet;
    // Y UW -> yu: "cute" K Y UW T
    EXPECT_EQ(word({"K", "Y", "UW1", "T"}, P::Arpabet), dt({"k", "yu", "t"}));
    // vowel + R, no vowel after -> r-coloured vowels
    EXPECT_EQ(word({"B", "IH1", "R"}, P::Arpabet), dt({"b", "ir"}));
    EXPECT_EQ(word({"B", "EH1", "R"}, P::Arpabet), dt({"b", "er"}));
    EXPECT_EQ(word({"B", "AA1", "R"}, P::Arpabet), dt({"b", "ar"}));
    EXPECT_EQ(word({"B", "AO1", "R"}, P::Arpabet), dt({"b", "or"}));
    EXPECT_EQ(word({"B", "OW1", "R", "D"}, P::Arpabet), dt({"b", "or", "d"}));
    EXPECT_EQ(word({"P", "UH1", "R"}, P::Arpabet), dt({"p", "ur"}));
    // R followed by a vowel stays r ("very" V EH R IY)
    EXPECT_EQ(word({"V", "EH1", "R", "IY0"}, P::Arpabet), dt({"v", "eh", "r", "iy"}));
    // other post-vocalic R -> rx ("fire" F AY R), post-vocalic L -> lx ("feel")
    EXPECT_EQ(word({"F", "AY1", "R"}, P::Arpabet), dt({"f", "ay", "rx"}));
    EXPECT_EQ(word({"F", "IY1", "L"}, P::Arpabet), dt({"f", "iy", "lx"}));
    EXPECT_EQ(word({"L", "EH1", "T"}, P::Arpabet), dt({"ll", "eh", "t"}));
    // word-final AH0 L / AH0 N -> el / en
    EXPECT_EQ(word({"B", "AA1", "T", "AH0", "L"}, P::Arpabet), dt({"b", "aa", "t", "el"}));
    EXPECT_EQ(word({"B", "AH1", "T", "AH0", "N"}, P::Arpabet), dt({"b", "ah", "t", "en"}));
    // D before TH -> dz ("width" W IH D TH)
    EXPECT_EQ(word({"W", "IH1", "D", "TH"}, P::Arpabet), dt({"w", "ih", "dz", "th"}));
    // ER is rr; unstressed AH is ax; IH0 is ix
    EXPECT_EQ(word({"B", "ER1", "D"}, P::Arpabet), dt({"b", "rr", "d"}));
    EXPECT_EQ(word({"AH0", "B", "AW1", "T"}, P::Arpabet), dt({"ax", "b", "aw", "t"}));
    EXPECT_EQ(word({"K", "IH1", "S", "IH0", "Z"}, P::Arpabet), dt({"k", "ih", "s", "ix", "z"}));
}

TEST(Phonemes, MergedPhonesCoverTheirInputs) {
    const std::vector<std::string> cute = {"K", "Y", "UW1", "T"};
    const auto m = map_word(cute, PhoneSet::Arpabet);
    ASSERT_EQ(m.size(), 3u);
    EXPECT_EQ(m[1].first, 1);
    EXPECT_EQ(m[1].last, 2);
    EXPECT_EQ(m[2].first, 3);
    const std::vector<std::string> bad = {"K", "QQ"};
    try {
        map_word(bad, PhoneSet::Arpabet);
        FAIL();
    } catch (const InvalidInput& e) {
        EXPECT_NE(std::string(e.what()).find("phone 2 \"QQ\""), std::string::npos);
    }
}

TEST(Phonemes, TimitExtras) {
    using P = PhoneSet;
    for (std::string_view s : {"dx", "q", "el", "en"})
        EXPECT_EQ(map_phone(s, P::Timit), code(s)) << s;
    EXPECT_EQ(map_phone("axr", P::Timit), code("rr"));
    EXPECT_EQ(map_phone("ux", P::Timit), code("uw"));
    EXPECT_EQ(map_phone("ax-h", P::Timit), code("ax"));
    EXPECT_EQ(map_phone("hv", P::Timit), code("hx"));
    EXPECT_EQ(map_phone("ng", P::Timit), code("nx"));
    EXPECT_EQ(map_phone("eng", P::Timit), code("nx"));
    EXPECT_EQ(map_phone("nx", P::Timit), code("n"));  // TIMIT nx is a nasal flap
    EXPECT_EQ(map_phone("h#", P::Timit), 0);
    EXPECT_EQ(map_phone("pau", P::Timit), 0);
    EXPECT_EQ(map_phone("em", P::Timit), code("m"));
    EXPECT_EQ(map_phone("bcl", P::Timit), code("b"));
    // em -> ax m; closures merge into the following stop; epi dropped
    const std::vector<std::string> s = {"h#", "bcl", "b", "aa", "tcl", "t", "epi", "em", "h#"};
    const auto m = map_word(s, P::Timit);
    EXPECT_EQ(codes_of(m), dt({"_", "b", "aa", "t", "ax", "m", "_"}));
    EXPECT_EQ(m[1].first, 1);  // b covers its closure
    EXPECT_EQ(m[1].last, 2);
    EXPECT_EQ(m[4].first, 7);  // em split in two, both from input 7
    EXPECT_EQ(m[5].first, 7);
    EXPECT_FALSE(map_phone("AA1", P::Timit));
}

TEST(Phonemes, EspeakNamesFromEspeakNgOutput) {
    // `espeak-ng -v en-us -q -x "brown fox cute bottle button water"` (espeak-ng 1.51):
    // br'aUn f'0ks kj'u:t b'0t#@L b'V?n- w'O:t#3
    EXPECT_EQ(espeak_to_dectalk("br'aUn"), dt({"b", "r", "aw", "n"}));
    EXPECT_EQ(espeak_to_dectalk("f'0ks"), dt({"f", "aa", "k", "s"}));
    EXPECT_EQ(espeak_to_dectalk("kj'u:t"), dt({"k", "y", "uw", "t"}));
    EXPECT_EQ(espeak_to_dectalk("b'0t#@L"), dt({"b", "aa", "dx", "el"}));
    EXPECT_EQ(espeak_to_dectalk("b'V?n-"), dt({"b", "ah", "q", "en"}));
    EXPECT_EQ(espeak_to_dectalk("w'O:t#3"), dt({"w", "ao", "dx", "rr"}));
    EXPECT_EQ(espeak_to_dectalk("m'EZ3"), dt({"m", "eh", "zh", "rr"}));
    EXPECT_EQ(espeak_to_dectalk("tS'3:tS"), dt({"ch", "rr", "ch"}));
    EXPECT_EQ(espeak_to_dectalk("b'i@3"), dt({"b", "ir"}));
    EXPECT_EQ(map_phone("aI", PhoneSet::Espeak), code("ay"));
    EXPECT_EQ(map_phone("'eI", PhoneSet::Espeak), code("ey"));
    EXPECT_EQ(map_phone("dZ", PhoneSet::Espeak), code("jh"));
    EXPECT_EQ(map_phone("_:", PhoneSet::Espeak), 0);
    EXPECT_FALSE(map_phone("Q!", PhoneSet::Espeak));
    EXPECT_THROW(espeak_to_dectalk("b'a$"), InvalidInput);
}

TEST(Phonemes, DectalkSetAcceptsEveryCode) {
    for (int i = 0; i < kVisemeCount; ++i)
        EXPECT_EQ(map_phone(kVisemeCodes[i], PhoneSet::Dectalk), i);
    EXPECT_EQ(map_phone("sil", PhoneSet::Dectalk), 0);
    EXPECT_FALSE(map_phone("zz", PhoneSet::Dectalk));
    EXPECT_EQ(parse_phone_set("CMU"), PhoneSet::Arpabet);
    EXPECT_THROW(parse_phone_set("ipa"), InvalidInput);
}

TEST(Phonemes, PerceptualClassesOfTable2) {
    // docs/model.md 12: replication codes 45 24 38 5 11 26 10 42 are classes a..h
    const int codes[8] = {45, 24, 38, 5, 11, 26, 10, 42};
    for (int k = 0; k < 8; ++k) EXPECT_EQ(perceptual_class(codes[k]), static_cast<char>('a' + k));
    EXPECT_EQ(perceptual_class(code("m")), 'a');
    EXPECT_EQ(perceptual_class(code("rx")), 'f');
    EXPECT_FALSE(perceptual_class(code("k")));
    EXPECT_FALSE(perceptual_class(0));
    std::set<char> seen;
    for (int i = 0; i < kVisemeCount; ++i)
        if (auto c = perceptual_class(i)) seen.insert(*c);
    EXPECT_EQ(seen.size(), 8u);
}

TEST(Phonemes, MetaVisemes) {
    auto meta = [](std::string_view c) { return kMetaVisemeNames[*meta_viseme(viseme_index(c))]; };
    EXPECT_EQ(meta("_"), "sil");
    EXPECT_EQ(meta("p"), "PP");
    EXPECT_EQ(meta("m"), "PP");
    EXPECT_EQ(meta("f"), "FF");
    EXPECT_EQ(meta("th"), "TH");
    EXPECT_EQ(meta("t"), "DD");
    EXPECT_EQ(meta("g"), "kk");
    EXPECT_EQ(meta("jh"), "CH");
    EXPECT_EQ(meta("z"), "SS");
    EXPECT_EQ(meta("n"), "nn");
    EXPECT_EQ(meta("r"), "RR");
    EXPECT_EQ(meta("aa"), "aa");
    EXPECT_EQ(meta("eh"), "E");
    EXPECT_EQ(meta("iy"), "ih");
    EXPECT_EQ(meta("ow"), "oh");
    EXPECT_EQ(meta("uw"), "ou");
    EXPECT_FALSE(meta_viseme(code("hx")));
    EXPECT_FALSE(meta_viseme(code("q")));
    int covered = 0;
    for (int i = 0; i < kVisemeCount; ++i) covered += meta_viseme(i).has_value();
    EXPECT_EQ(covered, kVisemeCount - 2);
    // hx copies the next vowel, q holds the previous posture
    const std::vector<int> seq = dt({"hx", "eh", "q", "t", "hx"});
    const auto m = meta_visemes(seq);
    EXPECT_EQ(kMetaVisemeNames[m[0]], "E");
    EXPECT_EQ(kMetaVisemeNames[m[2]], "E");
    EXPECT_EQ(kMetaVisemeNames[m[3]], "DD");
    EXPECT_EQ(kMetaVisemeNames[m[4]], "sil");
}

}  // namespace
}  // namespace oris::speech
