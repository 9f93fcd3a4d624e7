#include "dual/DualMesh.hpp"

#include "geometry/Polygon.hpp"

#include <algorithm>

namespace pd
{

void computeCentralPoints(const PolyMesh& primal, CentreRule rule, std::vector<Vec3>& cellCentres,
                          std::vector<Vec3>& boundaryFaceCentres)
{
    const label nCells = primal.nCells();
    const auto& cellPoints = primal.cellPoints();
    const auto& points = primal.points;
    const auto& faces = primal.faces;
    cellCentres.resize(nCells);
    // Tets (the cells on four points) directly from their vertices; other cells take
    // OpenFOAM's centroid, whose mesh-wide computation is only paid for when there are such
    // cells. The vertex order does not matter to the centre rules.
    std::vector<char> isTet(nCells);
    label nOther = 0;
#pragma omp parallel for schedule(static) reduction(+ : nOther)
    for (label c = 0; c < nCells; ++c)
    {
        const auto v = cellPoints[c];
        const bool tet = v.size() == 4;
        isTet[c] = tet;
        nOther += tet ? 0 : 1;
        if (tet) cellCentres[c] = tetCentre(points[v[0]], points[v[1]], points[v[2]], points[v[3]], rule);
    }
    if (nOther > 0)
    {
        const auto& centroid = primal.cellCentres();
        for (label c = 0; c < nCells; ++c)
            if (!isTet[c]) cellCentres[c] = centroid[c];
    }

    const label nInternal = primal.nInternalFaces();
    const label nBoundary = primal.nBoundaryFaces();
    boundaryFaceCentres.resize(nBoundary);
#pragma omp parallel for schedule(static)
    for (label b = 0; b < nBoundary; ++b)
    {
        const auto face = faces[nInternal + b];
        if (face.size() == 3)
            boundaryFaceCentres[b] = triangleCentre(points[face[0]], points[face[1]], points[face[2]], rule);
        else
        {
            Vec3 area;
            faceCentreAndArea(face, points, boundaryFaceCentres[b], area);
        }
    }
}

} // namespace pd
