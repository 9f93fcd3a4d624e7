#include "dual/DualMesh.hpp"

#include "geometry/Polygon.hpp"

#include <algorithm>

namespace pd
{

void computeCentralPoints(const PolyMesh& primal, CentreRule rule, std::vector<Vec3>& cellCentres,
                          std::vector<Vec3>& boundaryFaceCentres)
{
    const label nCells = primal.nCells();
    const auto& cellFaces = primal.cellFaces();
    const auto& faces = primal.faces;
    const auto& points = primal.points;
    cellCentres.resize(nCells);
    // Tets directly from their vertices; other cells take OpenFOAM's centroid, whose mesh-wide
    // computation is only paid for when there are such cells.
    std::vector<char> isTet(nCells);
    label nOther = 0;
#pragma omp parallel for schedule(static) reduction(+ : nOther)
    for (label c = 0; c < nCells; ++c)
    {
        const auto cf = cellFaces[c];
        bool tet = cf.size() == 4;
        for (label f : cf) tet = tet && faces.rowSize(f) == 3;
        label apex = NO_INDEX;
        if (tet)
            for (label v : faces[cf[1]])
                if (std::find(faces[cf[0]].begin(), faces[cf[0]].end(), v) == faces[cf[0]].end()) apex = v;
        tet = tet && apex != NO_INDEX; // four triangles on three points: not a tet (centroid)
        isTet[c] = tet;
        nOther += tet ? 0 : 1;
        if (!tet) continue;
        const auto base = faces[cf[0]];
        cellCentres[c] = tetCentre(points[base[0]], points[base[1]], points[base[2]], points[apex], rule);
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
