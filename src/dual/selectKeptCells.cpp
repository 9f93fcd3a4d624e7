// selectKeptCells: the primal cells of the kept shapes.   (nCells, or empty if none) 1 = kept
#include "dual/KeptCells.hpp"

#include "core/Profile.hpp"
#include "mesh/cellShapes.hpp"

#include "core/Mask.hpp"
#include <algorithm>

namespace pd
{

namespace
{

// The pyramids of a prism layer, kept with its prisms: a pyramid on a kept prism's quad. A
// prism layer meets the tets with its triangles, so a pyramid on one of its quads stands beside
// the prism, within the layer's height: NETGEN's BoundaryLayer puts them where the layer meets
// an edge of the wall and a point stays. Gmsh's transitions from a hex layer's top quads to the
// tets stand on hexes and are dualled with the core, as measured on test_layers' hexes_flat.
// Dualled, the layer's pyramids make its thin cells part of the core's dual: on NETGEN's layers
// round a cylinder through a box, 7 of 22 meshes kept cells failing (up to 129 cells, 89 deg),
// which pass with them kept. Not always: round a sphere cut by the box's face, 2 of 4 sizes
// pass only with them dualled, so where cells still fail buildPartitionedDual tries that too.
void keepLayerPyramids(const PolyMesh& primal, const CellShapes& shapes, Mask& kept,
                       DualReport& report)
{
    const label nInternal = primal.nInternalFaces();
    for (label f = 0; f < nInternal; ++f)
    {
        if (primal.faces.rowSize(f) != 4) continue;
        const label own = primal.owner[f], nei = primal.neighbour[f];
        for (const auto& [pyramid, other] : {std::pair{own, nei}, std::pair{nei, own}})
            if (shapes.shape[pyramid] == CellType::pyramid && !kept[pyramid] &&
                shapes.shape[other] == CellType::prism && kept[other])
            {
                kept[pyramid] = 1;
                ++report.keptPyramids;
            }
    }
}

} // namespace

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
    if (keep.cells.empty() &&
        std::none_of(nFaces.begin(), nFaces.end(), [](std::uint8_t n) { return n == 5 || n == 6; }))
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
    if (keep.prisms && !keep.pyramids && keep.layerPyramids)
        keepLayerPyramids(primal, shapes, kept, report);
    for (label c = 0; c < static_cast<label>(keep.cells.size()); ++c)
        if (keep.cells[c] && !kept[c])
        {
            kept[c] = 1;
            ++report.keptOtherCells;
        }
    if (std::find(kept.begin(), kept.end(), 1) == kept.end()) return {};
    return kept;
}

} // namespace pd
