#pragma once
//! \file Morph-target name tables: the names an exported face (`oris export`) gives its blend
//! shapes, and how a frame's blend of library entries maps onto them.
//!
//! Every animation frame is a blend of library entries (EntryWeights: the 56 visemes in DECtalk
//! code order, then the six emotions). A table is a set of target names, each a row of weights
//! over those entries: a name's weight is its row times the entry weights (output), and a name
//! driven with weight w puts w times its row, normalised, on the entries (input: OVRLipSync-style
//! weight frames). `dectalk` is the identity (one name per entry, the library's own names);
//! `oculus` sums each Meta/Oculus class (speech/phone_table.h). A further table (ARKit's shapes,
//! whose rows would come from fitting each shape with library entries) is one more function
//! returning a MorphTable: the animator and `oris stream` take any table.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "library/viseme_library.h"
#include "rig/vocab/muscles.h"

namespace oris::library {

inline constexpr int kEntryCount = kVisemeCount + kEmotionCount;
//! Weight of each library entry: visemes 0..55 (DECtalk codes), then emotions (kEmotionNames).
using EntryWeights = std::array<double, kEntryCount>;

struct MorphTable {
    std::string id;                  //!< "dectalk", "oculus"
    std::vector<std::string> names;  //!< target names, as `oris export` names them
    std::vector<EntryWeights> rows;  //!< per name: its weight per entry weight
    //! Index of a name, or -1.
    int find(std::string_view name) const;
    //! Weights of the names for a frame's entry weights (out resized to names.size()).
    void weights(const EntryWeights& entries, std::vector<double>& out) const;
};

//! The 56 DECtalk codes and the six emotions, as the library names them.
MorphTable dectalk_morphs();
//! The 15 Meta/Oculus visemes, `viseme_sil` ... `viseme_U` (hx and q, context-dependent codes
//! that the animator resolves to other entries, count as silence); emotions have no target.
MorphTable oculus_morphs();
//! "dectalk" | "oculus". \throw oris::InvalidInput naming the table and the known ones.
MorphTable morph_table(std::string_view id);

//! The contractions of a name's target: its row, normalised, over the library's entries.
Activations morph_shape(const MorphTable& table, std::size_t name, const VisemeLibrary& lib);

}  // namespace oris::library
