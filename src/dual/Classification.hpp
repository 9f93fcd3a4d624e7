#pragma once
// Boundary classification of a primal mesh (thesis 2.4.3-2.4.4): feature edges and feature
// points (corners), and which boundary edges split dual boundary faces.
// "thesis N.N": a section of G. Balafas, Polyhedral Mesh Generation for CFD-Analysis of Complex
// Structures (Master's thesis, 2014; ../shared/reference/).
#include "mesh/PolyMesh.hpp"

#include "core/Mask.hpp"
#include <algorithm>
#include <cstdint>
#include <vector>

namespace pd
{

struct ClassificationOptions
{
    double featureAngle = 30;     // degrees between boundary face normals
    bool preserveBoundary = true; // split dual boundary faces at every non-coplanar edge
    // Points whose dual cell is split into several cells (multiCellPoints[p]): every boundary
    // edge at them splits and they are kept, so each boundary face around them is a dual face.
    const Mask* multiCellPoints = nullptr;
    // Boundary points kept as dual points whatever their edges (empty = none).
    const Mask* keepPoints = nullptr;
    // (nBoundaryFaces or empty) boundary faces whose every side splits: with their points kept
    // (keepPoints), the dual faces on them are their kites (point, side midpoints, centre).
    const Mask* kiteFaces = nullptr;
};

enum EdgeFlags : std::uint8_t
{
    boundaryEdge = 1, // has boundary faces
    featureEdge = 2,  // patch change, angle above featureAngle, or non-manifold
    splitEdge = 4     // contributes its midpoint; dual boundary faces end at it
};

struct Classification
{
    std::vector<std::uint8_t> edgeFlags; // (nEdges) EdgeFlags bits
    // Bytes, not Mask: the loops filling them run in parallel.
    Mask featurePoint; // (nPoints) corners: feature lines end, branch, turn or 3+ patches
    Mask keepPoint;    // (nPoints) the primal point itself is a dual point
    Mask concaveEdge;  // (nEdges) feature edges where the boundary is re-entrant
    // The boundary addressing the classification reads and the dual's boundary faces reuse.
    labelCompactList pointBoundaryFaces; // (nPoints) boundary faces (mesh face ids) at each point
    labelCompactList boundaryFaceEdges; // (nBoundaryFaces) the edge of side i of each boundary face
    label nFeatureEdges = 0;
    label nFeaturePoints = 0;
    label nSplitEdges = 0;
};

Classification classifyBoundary(const PolyMesh& mesh, const ClassificationOptions& options);

// The edges of the two sides of boundary face f (a mesh face id) at its point p, in the loop's
// order: the side leaving p and the side arriving at p.
struct SidesAtPoint
{
    label leaving;
    label arriving;
};
inline SidesAtPoint boundarySidesAt(const Classification& cls, const PolyMesh& mesh, label f,
                                    label p)
{
    const auto loop = mesh.faces[f];
    const auto sideEdges = cls.boundaryFaceEdges[f - mesh.nInternalFaces()];
    const std::size_t k = loop.size();
    const auto at = static_cast<std::size_t>(std::find(loop.begin(), loop.end(), p) - loop.begin());
    return {sideEdges[at], sideEdges[(at + k - 1) % k]};
}

} // namespace pd
