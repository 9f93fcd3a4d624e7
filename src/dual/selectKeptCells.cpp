// selectKeptCells: the primal cells of the kept shapes.   (nCells, or empty if none) 1 = kept
#include "dual/KeptCells.hpp"

#include "core/Profile.hpp"
#include "mesh/cellShapes.hpp"

#include "core/Mask.hpp"
#include <algorithm>

namespace pd
{

Mask selectKeptCells(const PolyMesh& primal, const KeepShapes& keep, DualReport& report)
{
    if (!keep.any()) return {};
    // A mesh of tets only (the usual input) is told by its face counts, without recognising
    // shapes.
    Mask nFaces(primal.nCells(), 0);
    for (label f = 0; f < primal.nFaces(); ++f)
    {
        nFaces[primal.owner[f]] += nFaces[primal.owner[f]] < 255;
        if (f < primal.nInternalFaces())
            nFaces[primal.neighbour[f]] += nFaces[primal.neighbour[f]] < 255;
    }
    if (std::none_of(nFaces.begin(), nFaces.end(), [](std::uint8_t n) { return n == 5 || n == 6; }))
        return {};
    PD_PROFILE("select kept cells");
    Mask kept(primal.nCells(), 0);
    const CellShapes shapes = recogniseCellShapes(primal);
    for (label c = 0; c < primal.nCells(); ++c)
    {
        const CellType t = shapes.shape[c];
        const bool k = (t == CellType::prism && keep.prisms) ||
                       (t == CellType::hex && keep.hexes) ||
                       (t == CellType::pyramid && keep.pyramids);
        kept[c] = k;
        if (!k) continue;
        (t == CellType::prism ? report.keptPrisms
         : t == CellType::hex ? report.keptHexes
                              : report.keptPyramids) += 1;
    }
    if (std::find(kept.begin(), kept.end(), 1) == kept.end()) return {};
    return kept;
}

} // namespace pd
