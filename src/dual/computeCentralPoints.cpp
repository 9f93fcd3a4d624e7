#include "dual/DualMesh.hpp"

#include "core/Threads.hpp"
#include "geometry/Polygon.hpp"

#include "core/Mask.hpp"
#include <algorithm>
#include <utility>

namespace pd
{

namespace
{

// A flat tet lying on a curved wall (Gmsh leaves some on spheres: all four points on the
// surface, two faces on it, meeting at the ridge edge at a shallow angle) has its central point
// almost on the wall, wherever the rule puts it inside the tet. The dual face of the ridge edge
// (the edge's midpoint, the two boundary face centres, this one point) then lies in the wall
// instead of across the edge: a sliver whose normal is off by up to 90 deg, which no repair
// of the dual cells mends (sphere_material at size 0.07: a face pyramid inverted, non-orth. 70
// deg). Lifted along the walls' inward normal to the height a regular tet's centroid would
// have above its base (a quarter of the height, 0.2 edge lengths), the point gives that face
// its area across the edge. Only internal dual points move: the boundary and the volume stay.
constexpr double capCosine = 0.9;     // the boundary faces' normals within 26 deg
constexpr double liftPerEdge = 0.204; // sqrt(2/3) / 4: a regular tet's centroid height per edge

label liftCapTets(const PolyMesh& primal, const Mask& isTet, std::vector<Vec3>& cellCentres)
{
    const label nInternal = primal.nInternalFaces();
    const auto& points = primal.points;
    const auto& faces = primal.faces;
    // The boundary faces by their cell: a cap has exactly two. Only the boundary is scanned,
    // not every cell (a few percent of the faces).
    std::vector<std::pair<label, label>> cellFace; // (owner, boundary face)
    cellFace.reserve(static_cast<std::size_t>(primal.nFaces() - nInternal));
    for (label f = nInternal; f < primal.nFaces(); ++f) cellFace.emplace_back(primal.owner[f], f);
    std::sort(cellFace.begin(), cellFace.end());
    label nCaps = 0;
    for (std::size_t i = 0; i < cellFace.size();)
    {
        std::size_t end = i + 1;
        while (end < cellFace.size() && cellFace[end].first == cellFace[i].first) ++end;
        const label c = cellFace[i].first;
        const bool two = end - i == 2;
        const label face0 = cellFace[i].second, face1 = two ? cellFace[i + 1].second : NO_INDEX;
        i = end;
        if (!two || !isTet[c]) continue;
        const auto f0 = faces[face0], f1 = faces[face1];
        const Vec3 n0 = normalised(newellNormal(f0, points)),
                   n1 = normalised(newellNormal(f1, points));
        if (dot(n0, n1) < capCosine) continue;
        const Vec3 inward = -1.0 * normalised(n0 + n1);
        double edgeSum = 0;
        for (int k = 0; k < 3; ++k)
            edgeSum += mag(points[f0[(k + 1) % 3]] - points[f0[k]]) +
                       mag(points[f1[(k + 1) % 3]] - points[f1[k]]);
        // Height above the plane through a ridge point (a point both faces share).
        const Vec3& ridge =
            std::find(f1.begin(), f1.end(), f0[0]) != f1.end() ? points[f0[0]] : points[f0[1]];
        const double target = liftPerEdge * edgeSum / 6.0;
        const double height = dot(cellCentres[c] - ridge, inward);
        if (height < target) cellCentres[c] = cellCentres[c] + inward * (target - height);
        ++nCaps;
    }
    return nCaps;
}

} // namespace

Vec3 boundaryFaceCentre(const PolyMesh& primal, label f, CentreRule rule)
{
    const auto face = primal.faces[f];
    const auto& points = primal.points;
    if (face.size() == 3)
        return triangleCentre(points[face[0]], points[face[1]], points[face[2]], rule);
    Vec3 centre, area;
    faceCentreAndArea(face, points, centre, area);
    return centre;
}

label computeCentralPoints(const PolyMesh& primal, CentreRule rule, std::vector<Vec3>& cellCentres,
                           std::vector<Vec3>& boundaryFaceCentres)
{
    const label nCells = primal.nCells();
    const auto& cellPoints = primal.cellPoints();
    const auto& points = primal.points;
    cellCentres.resize(nCells);
    // Tets (the cells on four points) directly from their vertices; other cells take
    // OpenFOAM's centroid, whose mesh-wide computation is only paid for when there are such
    // cells. The vertex order does not matter to the centre rules.
    Mask isTet(nCells);
    label nOther = 0;
#pragma omp parallel for schedule(static) reduction(+ : nOther) if (pd::worthThreads(nCells))
    for (label c = 0; c < nCells; ++c)
    {
        const auto v = cellPoints[c];
        const bool tet = v.size() == 4;
        isTet[c] = tet;
        nOther += tet ? 0 : 1;
        if (tet)
            cellCentres[c] =
                tetCentre(points[v[0]], points[v[1]], points[v[2]], points[v[3]], rule);
    }
    if (nOther > 0)
    {
        const auto& centroid = primal.cellCentres();
        for (label c = 0; c < nCells; ++c)
            if (!isTet[c]) cellCentres[c] = centroid[c];
    }
    const label nCaps = liftCapTets(primal, isTet, cellCentres);

    const label nInternal = primal.nInternalFaces();
    const label nBoundary = primal.nBoundaryFaces();
    boundaryFaceCentres.resize(nBoundary);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nBoundary))
    for (label b = 0; b < nBoundary; ++b)
        boundaryFaceCentres[b] = boundaryFaceCentre(primal, nInternal + b, rule);
    return nCaps;
}

} // namespace pd
