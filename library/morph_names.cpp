#include "library/morph_names.h"

#include "library/morph_targets.h"  // kOculusTargetNames: the names oris export gives the targets

#include "rig/vocab/errors.h"
#include "speech/phonemes.h"

namespace oris::library {

int MorphTable::find(std::string_view name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<int>(i);
    return -1;
}

void MorphTable::weights(const EntryWeights& entries, std::vector<double>& out) const {
    out.resize(names.size());
    for (std::size_t i = 0; i < names.size(); ++i) {
        double w = 0;
        for (int e = 0; e < kEntryCount; ++e) w += rows[i][static_cast<std::size_t>(e)] * entries[static_cast<std::size_t>(e)];
        out[i] = w;
    }
}

MorphTable dectalk_morphs() {
    MorphTable t;
    t.id = "dectalk";
    for (int e = 0; e < kEntryCount; ++e) {
        t.names.emplace_back(e < kVisemeCount ? kVisemeCodes[static_cast<std::size_t>(e)]
                                              : kEmotionNames[static_cast<std::size_t>(e - kVisemeCount)]);
        EntryWeights row{};
        row[static_cast<std::size_t>(e)] = 1;
        t.rows.push_back(row);
    }
    return t;
}

MorphTable oculus_morphs() {
    MorphTable t;
    t.id = "oculus";
    for (const auto name : kOculusTargetNames) t.names.emplace_back(name);
    t.rows.assign(t.names.size(), EntryWeights{});
    for (int code = 0; code < kVisemeCount; ++code) {
        const int cls = speech::meta_viseme(code).value_or(0);  // hx, q: silence
        t.rows[static_cast<std::size_t>(cls)][static_cast<std::size_t>(code)] = 1;
    }
    return t;
}

MorphTable morph_table(std::string_view id) {
    if (id == "dectalk") return dectalk_morphs();
    if (id == "oculus") return oculus_morphs();
    throw InvalidInput("morph names '" + std::string(id) + "': expected dectalk or oculus");
}

Activations morph_shape(const MorphTable& table, std::size_t name, const VisemeLibrary& lib) {
    ORIS_CHECK(name < table.rows.size(), "morph_shape: name index out of range");
    const auto& row = table.rows[name];
    Activations a;
    double sum = 0;
    for (int e = 0; e < kEntryCount; ++e) {
        const double w = row[static_cast<std::size_t>(e)];
        if (w == 0) continue;
        const auto& c = e < kVisemeCount ? lib.visemes[static_cast<std::size_t>(e)].contractions
                                         : lib.emotions[static_cast<std::size_t>(e - kVisemeCount)].contractions;
        for (int p = 0; p < kActuatorCount; ++p) a[p] += w * c[p];
        sum += w;
    }
    if (sum > 0)
        for (int p = 0; p < kActuatorCount; ++p) a[p] /= sum;
    return a;
}

}  // namespace oris::library
