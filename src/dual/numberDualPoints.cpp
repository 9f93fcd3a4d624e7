// numberDualPoints: the dual points of one assembly and the primal entity each stands for.
//   points (nCells + nBoundaryFaces + split edges + kept points + inserted face centres)
#include "dual/DualAssembly.hpp"
#include "geometry/Polygon.hpp"

#include "core/Mask.hpp"
#include <numeric>

namespace pd::assembly
{

CellSplit unsplit(label nPoints)
{
    CellSplit split;
    split.cellStart.resize(nPoints + 1);
    std::iota(split.cellStart.begin(), split.cellStart.end(), 0);
    split.sector.offsets.assign(nPoints + 1, 0);
    return split;
}

void nonManifold(const std::string& what, label e, label a, label b)
{
    throw TopologyError(what + " around edge " + std::to_string(e) + " (points " +
                        std::to_string(a) + ", " + std::to_string(b) +
                        "): the mesh is not a valid manifold volume mesh");
}

// Numbered first, placed second: the numbers fix the dual points' order (cell centres,
// boundary face centres, split-edge midpoints, kept points, inserted face centres), which the
// output's point order follows.
DualPoints numberDualPoints(const PolyMesh& primal, DualInputs& in, const Mask& insertFaceCentre,
                            DualReport& report)
{
    const label nCells = primal.nCells();
    const label nPoints = primal.nPoints();
    const label nInternal = primal.nInternalFaces();
    const label nBoundary = primal.nBoundaryFaces();
    const auto& edges = primal.edges();
    const label nEdges = static_cast<label>(edges.size());
    const Classification& cls = in.cls;
    DualPoints out;
    out.boundaryFaceBase = nCells;
    const label midpointBase = out.boundaryFaceBase + nBoundary;
    out.edgeMidpoint.assign(nEdges, NO_INDEX);
    label nDualPoints = midpointBase;
    for (label e = 0; e < nEdges; ++e)
        if (cls.edgeFlags[e] & splitEdge) out.edgeMidpoint[e] = nDualPoints++;
    out.keptPoint.assign(nPoints, NO_INDEX);
    for (label p = 0; p < nPoints; ++p)
        if (cls.keepPoint[p]) out.keptPoint[p] = nDualPoints++;
    report.keptPoints = nDualPoints - midpointBase - cls.nSplitEdges;
    out.faceCentrePoint.assign(insertFaceCentre.empty() ? 0 : nInternal, NO_INDEX);
    for (label f = 0; f < static_cast<label>(out.faceCentrePoint.size()); ++f)
        if (insertFaceCentre[f]) out.faceCentrePoint[f] = nDualPoints++;

    PD_ASSERT(static_cast<label>(in.cellCentres.size()) == nCells);
    std::vector<Vec3>& dualPoints = out.points;
    dualPoints = std::move(in.cellCentres);
    in.cellCentres.clear();
    dualPoints.resize(nDualPoints);
    std::copy(in.boundaryCentres.begin(), in.boundaryCentres.end(),
              dualPoints.begin() + out.boundaryFaceBase);
    for (label e = 0; e < nEdges; ++e)
        if (out.edgeMidpoint[e] != NO_INDEX)
            dualPoints[out.edgeMidpoint[e]] =
                0.5 * (primal.points[edges[e].start] + primal.points[edges[e].end]);
    for (label p = 0; p < nPoints; ++p)
        if (out.keptPoint[p] != NO_INDEX) dualPoints[out.keptPoint[p]] = primal.points[p];
    for (label f = 0; f < static_cast<label>(out.faceCentrePoint.size()); ++f)
        if (out.faceCentrePoint[f] != NO_INDEX)
        {
            Vec3 area;
            faceCentreAndArea(primal.faces[f], primal.points, dualPoints[out.faceCentrePoint[f]],
                              area);
        }
    return out;
}

} // namespace pd::assembly
