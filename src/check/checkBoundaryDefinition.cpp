#include "check/checks.hpp"

#include <fmt/format.h>

namespace pd::check
{

BoundaryDefinitionReport checkBoundaryDefinition(const PolyMesh& mesh)
{
    BoundaryDefinitionReport r;
    label nextStart = mesh.nInternalFaces();
    for (label p = 0; p < static_cast<label>(mesh.patches.size()); ++p)
    {
        const Patch& patch = mesh.patches[p];
        if (patch.start != nextStart)
        {
            if (!r.failed)
                r.message = fmt::format(
                    "patch {} named {} of type {} should start on face {} but starts on {}", p,
                    patch.name, patch.type, nextStart, patch.start);
            r.failed = true;
            r.patches.push_back(p);
        }
        nextStart = patch.start + patch.size;
    }
    if (!r.failed && nextStart != mesh.nFaces())
    {
        r.failed = true;
        r.message = fmt::format("patches end at face {} but the mesh has {} faces", nextStart,
                                mesh.nFaces());
    }
    return r;
}

} // namespace pd::check
