#pragma once
//! \file Phoneme sets and their mappings (docs/model.md 8.1, 8.2, 9): ARPAbet/CMU, TIMIT and
//! espeak-ng phoneme names to the 56 DECtalk codes of the viseme library, and DECtalk codes to the
//! paper's eight Table 2 perceptual classes and to the 15 Meta/Oculus visemes, all read from the
//! one phone table (speech/phone_table.h).
//!
//! DECtalk codes are indices into kVisemeCodes (0 = "_", silence / pause).

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "speech/phone_table.h"

namespace oris::speech {

enum class PhoneSet {
    Arpabet,  //!< CMU dictionary / ARPAbet ("AA1", "HH"); case-insensitive, stress digits ignored
              //!< except AH0 -> ax (docs/model.md 8.2)
    Timit,    //!< TIMIT labels ("h#", "bcl", "ax-h", "dx")
    Espeak,   //!< espeak-ng en-us phoneme mnemonics as printed by `espeak-ng -x` ("aI", "t#", "@L")
    Dectalk,  //!< DECtalk codes themselves ("aa", "_"); also accepts "sil"/"pau"/"sp"
};

//! The pause labels of every phone set and transcript tool, lower case: the one silence set
//! (docs/model.md 8.2). "" and "_" (DECtalk), sil sp spn (CMU/Sphinx/MFA), pau h# (TIMIT), #,
//! <sil> sil> <eps> <unk> (decoders' fillers).
inline constexpr std::array<std::string_view, 12> kPauseLabels = {
    "", "_", "sil", "sp", "spn", "pau", "h#", "#", "<sil>", "sil>", "<eps>", "<unk>"};
//! True for a pause label (case-insensitive): it maps to code 0.
bool is_pause_label(std::string_view label);

//! Parses "arpabet" / "cmu", "timit", "espeak", "dectalk". \throw oris::InvalidInput otherwise.
PhoneSet parse_phone_set(std::string_view name);

//! Maps one label, without context, to a DECtalk code. Pauses (pau, sp, sil, h#, "", "_", espeak
//! "_:") give 0. Labels that expand to two DECtalk phones (TIMIT em = ax m) give the visually
//! dominant one (m); TIMIT closures give their stop (bcl -> b) and epi gives 0.
//! \return nullopt for a label the set does not know.
std::optional<int> map_phone(std::string_view label, PhoneSet set);

//! One DECtalk phone produced by sequence mapping, with the input phones it covers:
//! [first, last] (inclusive). Merges (IH R -> ir) cover two inputs; splits (em -> ax m) give two
//! outputs with the same input; dropped inputs (epi, ';') are covered by no output.
struct MappedPhone {
    int code = 0;
    int first = 0;
    int last = 0;
};

//! Maps the phones of one word (or one utterance for TIMIT) with the context rules of
//! docs/model.md 8.2: AH0 -> ax, IH0 -> ix, ER -> rr, Y UW -> yu, vowel + R with no vowel after ->
//! ir/er/ar/or/ur, other post-vocalic R -> rx, post-vocalic L -> lx, word-final AH0 L / AH0 N ->
//! el/en, D before TH/DH -> dz; TIMIT closures merge into the following stop, epi is dropped.
//! Context rules apply to Arpabet and Timit; Espeak and Dectalk map label by label.
//! `whole_word` false: the phones are a stretch of speech whose word boundaries are unknown, so
//! the word-final rules (el, en) are not applied.
//! \throw oris::InvalidInput naming the label and its position for an unknown label.
std::vector<MappedPhone> map_word(std::span<const std::string> phones,
                                  PhoneSet set,
                                  bool whole_word = true);

//! Splits an espeak-ng phoneme string (`espeak-ng -x` output for one word, e.g. "b'aUn") into
//! DECtalk codes: stress and syllable marks (' , % = ;) are skipped, names matched longest first.
//! \throw oris::InvalidInput naming the offending character position.
std::vector<int> espeak_to_dectalk(std::string_view phoneme_string);

//! True for DECtalk vowel codes (1-23 and the syllabic el, en).
bool is_vowel(int code);

//! The paper's Table 2 perceptual classes, 'a'..'h': a /p b m/, b /w/, c /f v/, d /ae eh ih/,
//! e /ow/, f /r rx/, g /ao/, h /sh zh z/. nullopt for codes outside the eight classes.
std::optional<char> perceptual_class(int code);
//! Example word of each Table 2 class ("pat", "won", ...), index 0 = 'a'.
inline constexpr std::array<std::string_view, 8> kPerceptualClassWords = {
    "pat", "won", "vet", "bat", "boat", "red", "bought", "zoo"};

//! The 15 Meta/Oculus (OVRLipSync) visemes.
inline constexpr int kMetaVisemeCount = 15;
inline constexpr std::array<std::string_view, kMetaVisemeCount> kMetaVisemeNames = {
    "sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS", "nn", "RR", "aa", "E", "ih", "oh", "ou"};

//! Meta viseme of a DECtalk code (docs/model.md 8.1 Meta column). hx ("next vowel") and q ("hold the
//! previous posture") depend on context: nullopt here, resolved by meta_visemes().
std::optional<int> meta_viseme(int code);
//! Meta visemes of a code sequence: hx copies the next vowel's viseme (or sil if none follows),
//! q holds the previous one (sil at the start).
std::vector<int> meta_visemes(std::span<const int> codes);

}  // namespace oris::speech
