#pragma once
// Cells kept as they are (-keep: the prism and hex layers of a mesh whose tet core is dualled),
// and the kept cells as one part of a piecewise dual (see RegionDual.hpp): the part's own mesh
// with each face on the interface to the dual core split into its kites (point, the midpoints of
// its two sides there, face centre), the pieces the core's dual boundary faces on the interface
// are made of, and the interface edges' midpoints inserted into its other faces along them, so a
// kept cell on the interface becomes a polyhedron of its shape with more faces.
#include "dual/DualMesh.hpp"
#include "mesh/subsetRegion.hpp"

#include "core/Mask.hpp"
#include <cstdint>
#include <unordered_set>
#include <vector>

namespace pd
{

// Which primal shapes are kept.
struct KeepShapes
{
    bool prisms = false;
    bool hexes = false;
    bool pyramids = false;
    // With prisms and not pyramids: the pyramids on a kept prism's quad, a prism layer's own
    // (selectKeptCells); buildPartitionedDual tries without where cells still fail.
    bool layerPyramids = true;
    // (primal nCells or empty) cells kept whatever their shape: the last resort of
    // buildPartitionedDual, the primal cells round the points whose dual cells still fail.
    Mask cells{};
    bool any() const { return prisms || hexes || pyramids || !cells.empty(); }
};

// (primal nCells) 1 for the cells of a kept shape (recognised topologically, as
// recogniseCellShapes does); their counts by shape into report.
Mask selectKeptCells(const PolyMesh& primal, const KeepShapes& keep, DualReport& report);

// An edge as a key, a < b the primal points.
inline std::uint64_t edgeKey(label a, label b)
{
    if (a > b) std::swap(a, b);
    return static_cast<std::uint64_t>(a) << 32 | static_cast<std::uint32_t>(b);
}

struct KeptCellsMesh
{
    // (kept nCells, in the subset's order) points: the subset's, then the midpoints of the
    // interface edges, then the centres of the kite faces.
    PolyMesh mesh;
    // (mesh nPoints) what each point is the dual point of, in the subset's numbering, as
    // DualReport::pointOrigins: the join shares them with the core's by it, never by position.
    std::vector<DualPointOrigin> pointOrigins;
};

// sub: the kept part; kitePatch: (sub nPatches) 1 for an interface patch facing the dual core;
// interfaceEdges: the primal edges (edgeKey) of every face between a kept and a dualled cell.
KeptCellsMesh keptCellsMesh(const RegionSubset& sub, const Mask& kitePatch,
                            const std::unordered_set<std::uint64_t>& interfaceEdges);

} // namespace pd
