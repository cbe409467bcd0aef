#include "library/check.h"

#include "rig/deform.h"
#include "rig/measure.h"

namespace oris::library {

std::string_view requirement_name(LipRequirement requirement) {
    constexpr std::string_view kNames[] = {
        "none", "closed", "teeth tuck", "rounded", "rounded and protruded", "open"};
    return kNames[static_cast<int>(requirement)];
}

LibraryCheck check_library(const VisemeLibrary& lib, const rig::RiggedFace& face) {
    const rig::Deformer deformer(face.rig, face.mesh);
    const auto rest = rig::measure_lips(face.rig, face.mesh.positions, face.mesh.positions);
    std::vector<glm::dvec3> posed;
    LibraryCheck out;
    for (int v = 0; v < kVisemeCount; ++v) {
        deformer.pose(lib.visemes[static_cast<std::size_t>(v)].contractions, posed);
        VisemeCheck row;
        row.code = v;
        row.mm = rig::measure_lips(face.rig, posed, face.mesh.positions);
        row.requirement = lip_requirement(v);
        row.check = check_lips(row.requirement, row.mm, rest, face.rig.face_scale_mm);
        out.failures += row.check.pass ? 0 : 1;
        out.visemes.push_back(std::move(row));
    }
    return out;
}

}  // namespace oris::library
