#pragma once
//! \file The one phone table (docs/model.md 8.1, 8.2, 9): one row per DECtalk code with its
//! features, and the names of the ARPAbet, TIMIT and espeak-ng phone sets that map onto the rows.
//! Every other phone table of oris is derived from these: kVisemeCodes, kArpabetPhones, is_vowel,
//! perceptual_class, meta_viseme, the espeak-ng mappings to DECtalk and to ARPAbet, and every
//! phone-to-lip-shape rule (capture's key rule, the library's lip checks, the animator's dominance
//! groups, the Rhubarb mouth shapes) through the lip class.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace oris::speech {

inline constexpr int kVisemeCount = 56;

//! What the lips do for a phone: fine enough that each rule built on it (key_rule in
//! capture/key_postures.h, lip_requirement in library/lip_checks.h, the animator's strong and
//! weak codes, rhubarb_shape) is a function of the class alone.
enum class LipClass {
    Silence,          //!< _
    Bilabial,         //!< p b m: lips closed
    Labiodental,      //!< f v: lower lip on the upper teeth
    Protruded,        //!< w uw uh: narrow and pushed forward
    Rounded,          //!< ow: rounded, the jaw half open
    RoundedClosing,   //!< oy: rounded onset, spreading end
    RoundedOpen,      //!< ao: rounded with the jaw open
    RoundedCompound,  //!< yu or ur: rounding within a phone merged from two
    Open,             //!< aa ah ay aw: jaw wide open
    OpenFront,        //!< ae: open, lips spread
    OpenRColoured,    //!< ar: open onset of an r-coloured vowel
    MidFront,         //!< eh: half open, lips spread
    RColoured,        //!< rr er: r-coloured vowels
    Spread,           //!< iy y: lips spread, nearly closed
    SpreadMid,        //!< ih ey ir: lips spread, half open
    Schwa,            //!< ax: relaxed, takes its neighbours' shape
    Pursed,           //!< r rx sh zh ch jh: lips pushed forward, not rounded
    Lateral,          //!< ll lx el: tongue up, lips from the neighbours
    Tongue,           //!< other tongue and throat consonants (t d n k g s z th ...), weak vowels
                      //!< ix, glides hx q: lips from the neighbours
};

struct PhoneRow {
    std::string_view code;     //!< DECtalk code; the row index is the code number
    std::string_view example;  //!< example word (docs/model.md 8.1; * = chosen by oris)
    bool vowel;                //!< vowel (codes 1-23 and the syllabic el, en)
    LipClass lip;
    char table2;           //!< the paper's Table 2 perceptual class 'a'..'h'; 0 = none
    std::string_view meta;  //!< Meta/Oculus viseme name; "" = context-dependent (hx, q)
};

//! The 56 DECtalk US-English phoneme codes (docs/model.md 8.1), code 0 "_" is silence / pause.
inline constexpr std::array<PhoneRow, kVisemeCount> kPhoneTable = {{
    {"_", "silence", false, LipClass::Silence, 0, "sil"},
    {"iy", "beat", true, LipClass::Spread, 0, "ih"},
    {"ih", "bit", true, LipClass::SpreadMid, 'd', "ih"},
    {"ey", "bake", true, LipClass::SpreadMid, 0, "E"},
    {"eh", "bet", true, LipClass::MidFront, 'd', "E"},
    {"ae", "bat", true, LipClass::OpenFront, 'd', "aa"},
    {"aa", "Bob", true, LipClass::Open, 0, "aa"},
    {"ay", "bite", true, LipClass::Open, 0, "aa"},
    {"aw", "bout", true, LipClass::Open, 0, "aa"},
    {"ah", "but", true, LipClass::Open, 0, "aa"},
    {"ao", "bought", true, LipClass::RoundedOpen, 'g', "oh"},
    {"ow", "boat", true, LipClass::Rounded, 'e', "oh"},
    {"oy", "boy", true, LipClass::RoundedClosing, 0, "oh"},
    {"uh", "book", true, LipClass::Protruded, 0, "ou"},
    {"uw", "lute", true, LipClass::Protruded, 0, "ou"},
    {"rr", "bird", true, LipClass::RColoured, 0, "RR"},
    {"yu", "cute", true, LipClass::RoundedCompound, 0, "ou"},
    {"ax", "about", true, LipClass::Schwa, 0, "aa"},
    {"ix", "kisses", true, LipClass::Tongue, 0, "ih"},
    {"ir", "beer", true, LipClass::SpreadMid, 0, "ih"},
    {"er", "bear", true, LipClass::RColoured, 0, "E"},
    {"ar", "bar", true, LipClass::OpenRColoured, 0, "aa"},
    {"or", "boar", true, LipClass::RoundedCompound, 0, "oh"},
    {"ur", "poor*", true, LipClass::RoundedCompound, 0, "ou"},
    {"w", "wet", false, LipClass::Protruded, 'b', "ou"},
    {"y", "yet", false, LipClass::Spread, 0, "ih"},
    {"r", "red", false, LipClass::Pursed, 'f', "RR"},
    {"ll", "let", false, LipClass::Lateral, 0, "nn"},
    {"hx", "head", false, LipClass::Tongue, 0, ""},
    {"rx", "oration", false, LipClass::Pursed, 'f', "RR"},
    {"lx", "electric", false, LipClass::Lateral, 0, "nn"},
    {"m", "met", false, LipClass::Bilabial, 'a', "PP"},
    {"n", "net", false, LipClass::Tongue, 0, "nn"},
    {"nx", "sing", false, LipClass::Tongue, 0, "kk"},
    {"el", "bottle", true, LipClass::Lateral, 0, "nn"},
    {"dz", "width*", false, LipClass::Tongue, 0, "DD"},
    {"en", "button", true, LipClass::Tongue, 0, "nn"},
    {"f", "fin", false, LipClass::Labiodental, 'c', "FF"},
    {"v", "vest", false, LipClass::Labiodental, 'c', "FF"},
    {"th", "thin", false, LipClass::Tongue, 0, "TH"},
    {"dh", "this", false, LipClass::Tongue, 0, "TH"},
    {"s", "sit", false, LipClass::Tongue, 0, "SS"},
    {"z", "zoo", false, LipClass::Tongue, 'h', "SS"},
    {"sh", "shin", false, LipClass::Pursed, 'h', "CH"},
    {"zh", "measure", false, LipClass::Pursed, 'h', "CH"},
    {"p", "pet", false, LipClass::Bilabial, 'a', "PP"},
    {"b", "bet", false, LipClass::Bilabial, 'a', "PP"},
    {"t", "test", false, LipClass::Tongue, 0, "DD"},
    {"d", "debt", false, LipClass::Tongue, 0, "DD"},
    {"k", "Ken", false, LipClass::Tongue, 0, "kk"},
    {"g", "guess", false, LipClass::Tongue, 0, "kk"},
    {"dx", "rider", false, LipClass::Tongue, 0, "DD"},
    {"tx", "Latin", false, LipClass::Tongue, 0, "DD"},
    {"q", "we eat", false, LipClass::Tongue, 0, ""},
    {"ch", "chin", false, LipClass::Pursed, 0, "CH"},
    {"jh", "gin", false, LipClass::Pursed, 0, "CH"},
}};

//! The DECtalk codes in code order (derived from kPhoneTable).
inline constexpr std::array<std::string_view, kVisemeCount> kVisemeCodes = [] {
    std::array<std::string_view, kVisemeCount> a{};
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = kPhoneTable[i].code;
    return a;
}();

//! Index of a DECtalk code ("aa") or -1.
constexpr int viseme_index(std::string_view code) {
    for (int i = 0; i < kVisemeCount; ++i)
        if (kVisemeCodes[static_cast<std::size_t>(i)] == code) return i;
    return -1;
}

//! The row of a code. \pre 0 <= code < kVisemeCount.
constexpr const PhoneRow& phone_row(int code) { return kPhoneTable[static_cast<std::size_t>(code)]; }

//! Lip class of a code; Silence for a code outside the table.
constexpr LipClass lip_class(int code) {
    return code >= 0 && code < kVisemeCount ? phone_row(code).lip : LipClass::Silence;
}

//! An ARPAbet phone (lower case, no stress) and the DECtalk code it names out of context
//! (docs/model.md 8.2: same name, or ER -> rr, HH -> hx, L -> ll, NG -> nx).
struct ArpabetName {
    std::string_view name;
    std::string_view code;
};
//! The 39 ARPAbet phones of the CMU dictionary (and of pocketsphinx's US-English model).
inline constexpr std::array<ArpabetName, 39> kArpabetNames = {{
    {"aa", "aa"}, {"ae", "ae"}, {"ah", "ah"}, {"ao", "ao"}, {"aw", "aw"}, {"ay", "ay"},
    {"b", "b"},   {"ch", "ch"}, {"d", "d"},   {"dh", "dh"}, {"eh", "eh"}, {"er", "rr"},
    {"ey", "ey"}, {"f", "f"},   {"g", "g"},   {"hh", "hx"}, {"ih", "ih"}, {"iy", "iy"},
    {"jh", "jh"}, {"k", "k"},   {"l", "ll"},  {"m", "m"},   {"n", "n"},   {"ng", "nx"},
    {"ow", "ow"}, {"oy", "oy"}, {"p", "p"},   {"r", "r"},   {"s", "s"},   {"sh", "sh"},
    {"t", "t"},   {"th", "th"}, {"uh", "uh"}, {"uw", "uw"}, {"v", "v"},   {"w", "w"},
    {"y", "y"},   {"z", "z"},   {"zh", "zh"},
}};

//! The 39 ARPAbet phone names, lower case, without stress (derived from kArpabetNames).
inline constexpr std::array<std::string_view, 39> kArpabetPhones = [] {
    std::array<std::string_view, 39> a{};
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = kArpabetNames[i].name;
    return a;
}();

//! DECtalk code of a lower-case ARPAbet phone without stress ("er" -> rr), or nullopt.
constexpr std::optional<int> arpabet_code(std::string_view plain) {
    for (const auto& a : kArpabetNames)
        if (a.name == plain) return viseme_index(a.code);
    return std::nullopt;
}

//! True for the ARPAbet vowels (AA AE AH AO AW AY EH ER EY IH IY OW OY UH UW): the phones whose
//! DECtalk row is a vowel. `plain`: lower case without stress.
constexpr bool is_arpabet_vowel(std::string_view plain) {
    const auto c = arpabet_code(plain);
    return c && phone_row(*c).vowel;
}

//! A TIMIT label that is not an ARPAbet phone of the same meaning, and the tokens it reads as:
//! ARPAbet names (upper case) or the extras AX IX EL EN DX Q, space separated; "SIL" a pause;
//! "CL:<stop>" a closure (merged into the following release of the stop); "" dropped (epi).
struct TimitName {
    std::string_view name;
    std::string_view tokens;
};
inline constexpr TimitName kTimitNames[] = {
    {"epi", ""},        {"bcl", "CL:B"}, {"dcl", "CL:D"}, {"gcl", "CL:G"}, {"pcl", "CL:P"},
    {"tcl", "CL:T"},    {"kcl", "CL:K"}, {"ax", "AX"},    {"ax-h", "AX"},  {"ix", "IX"},
    {"el", "EL"},       {"en", "EN"},    {"dx", "DX"},    {"q", "Q"},      {"axr", "ER"},
    {"er", "ER"},       {"ux", "UW"},    {"hv", "HH"},    {"hh", "HH"},    {"ng", "NG"},
    {"eng", "NG"},      {"nx", "N"},     {"em", "AX M"},
};

//! An espeak-ng en-us phoneme mnemonic as `espeak-ng -x` prints it (checked against espeak-ng
//! 1.51), with the DECtalk code that shows it and the ARPAbet phones (space separated) the aligner
//! gives it. arpabet "": no ARPAbet phone (pauses).
struct EspeakName {
    std::string_view name;
    std::string_view code;
    std::string_view arpabet;
};
inline constexpr EspeakName kEspeakNames[] = {
    // vowels
    {"@", "ax", "ah"},
    {"@2", "ax", "ah"},
    {"@5", "ax", "ah"},
    {"@-", "ax", "ah"},
    {"@L", "el", "ah l"},
    {"@r", "rr", "er"},
    {"3", "rr", "er"},
    {"3:", "rr", "er"},
    {"a", "ae", "ae"},
    {"a#", "ax", "ah"},
    {"a2", "ax", "ah"},
    {"aa", "ae", "ae"},
    {"A:", "aa", "aa"},
    {"A@", "ar", "aa r"},
    {"A", "aa", "aa"},
    {"aI", "ay", "ay"},
    {"aI@", "ay", "ay er"},
    {"aI3", "ay", "ay er"},
    {"aU", "aw", "aw"},
    {"aU@", "aw", "aw er"},
    {"e", "eh", "eh"},
    {"e@", "er", "eh r"},
    {"eI", "ey", "ey"},
    {"E", "eh", "eh"},
    {"E2", "eh", "eh"},
    {"E@", "er", "eh r"},
    {"i", "iy", "iy"},
    {"i:", "iy", "iy"},
    {"i@", "ir", "ih r"},
    {"i@3", "ir", "ih r"},
    {"I", "ih", "ih"},
    {"I#", "ix", "ih"},
    {"I2", "ix", "ih"},
    {"0", "aa", "aa"},
    {"0@", "or", "aa r"},
    {"O", "ao", "ao"},
    {"O:", "ao", "ao"},
    {"O2", "ao", "ao"},
    {"O@", "or", "ao r"},
    {"o@", "or", "ao r"},
    {"OI", "oy", "oy"},
    {"o", "ow", "ow"},
    {"oU", "ow", "ow"},
    {"oU#", "ow", "ow"},
    {"u", "uw", "uw"},
    {"u:", "uw", "uw"},
    {"u@", "ur", "uh r"},
    {"U", "uh", "uh"},
    {"U@", "ur", "uh r"},
    {"V", "ah", "ah"},
    // consonants
    {"p", "p", "p"},
    {"b", "b", "b"},
    {"t", "t", "t"},
    {"d", "d", "d"},
    {"k", "k", "k"},
    {"g", "g", "g"},
    {"f", "f", "f"},
    {"v", "v", "v"},
    {"T", "th", "th"},
    {"D", "dh", "dh"},
    {"s", "s", "s"},
    {"z", "z", "z"},
    {"S", "sh", "sh"},
    {"Z", "zh", "zh"},
    {"h", "hx", "hh"},
    {"tS", "ch", "ch"},
    {"dZ", "jh", "jh"},
    {"m", "m", "m"},
    {"n", "n", "n"},
    {"N", "nx", "ng"},
    {"l", "ll", "l"},
    {"L", "el", "l"},
    {"r", "r", "r"},
    {"r-", "rx", "r"},
    {"j", "y", "y"},
    {"w", "w", "w"},
    {"W", "w", "w"},
    {"x", "k", "k"},
    {"?", "q", "t"},
    {"t#", "dx", "t"},
    {"d#", "dx", "d"},
    {"n-", "en", "ah n"},
    {"m-", "m", "ah m"},
    {"l-", "el", "ah l"},
    {"z#", "z", "z"},
    {"s2", "s", "s"},
    {"t2", "t", "t"},
    // pauses
    {"_", "_", ""},
    {"_:", "_", ""},
    {"_!", "_", ""},
};

}  // namespace oris::speech
