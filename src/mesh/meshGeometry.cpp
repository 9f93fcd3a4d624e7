#include "mesh/meshGeometry.hpp"

#include "core/Threads.hpp"
#include "geometry/Polygon.hpp"

#include <cmath>

namespace pd
{

void computeFaceGeometry(const labelCompactList& faces, const std::vector<Vec3>& points,
                         std::vector<Vec3>& faceCentres, std::vector<Vec3>& faceAreas)
{
    const label nFaces = faces.size();
    faceCentres.resize(nFaces);
    faceAreas.resize(nFaces);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nFaces))
    for (label f = 0; f < nFaces; ++f)
        faceCentreAndArea(faces[f], points, faceCentres[f], faceAreas[f]);
}

void cellCentreAndVolume(label c, const std::vector<label>& owner, std::span<const label> cf,
                         const std::vector<Vec3>& faceCentres, const std::vector<Vec3>& faceAreas,
                         Vec3& cellCentre, double& cellVolume)
{
    constexpr double VSMALL = 1e-300;
    Vec3 estimate;
    for (label f : cf) estimate += faceCentres[f];
    if (!cf.empty()) estimate /= static_cast<double>(cf.size());
    Vec3 centre;
    double volume = 0;
    for (std::size_t i = 0; i < cf.size(); ++i)
    {
        const label f = cf[i];
        // The owner's side, unless c is (also) the neighbour: a face listed twice in the
        // row (owner == neighbour, a broken mesh) counts once from each side, as OpenFOAM's.
        const bool ownSide = owner[f] == c && !(i > 0 && cf[i - 1] == f);
        const double pyr3Vol = ownSide ? dot(faceAreas[f], faceCentres[f] - estimate)
                                       : dot(faceAreas[f], estimate - faceCentres[f]);
        centre += pyr3Vol * (0.75 * faceCentres[f] + 0.25 * estimate);
        volume += pyr3Vol;
    }
    cellCentre = std::abs(volume) > VSMALL ? centre / volume : estimate;
    cellVolume = volume / 3.0;
}

void computeCellGeometry(const std::vector<label>& owner, const labelCompactList& cellFaces,
                         const std::vector<Vec3>& faceCentres, const std::vector<Vec3>& faceAreas,
                         std::vector<Vec3>& cellCentres, std::vector<double>& cellVolumes)
{
    // Cell by cell over its faces in ascending order: the same additions in the same order as
    // OpenFOAM's loop over faces (so the same bits), but independent per cell, so parallel.
    const label nCells = cellFaces.size();
    cellCentres.resize(nCells);
    cellVolumes.resize(nCells);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nCells))
    for (label c = 0; c < nCells; ++c)
        cellCentreAndVolume(c, owner, cellFaces[c], faceCentres, faceAreas, cellCentres[c],
                            cellVolumes[c]);
}

void computeBoundaryFaceGeometry(const labelCompactList& faces, label nInternalFaces,
                                 const std::vector<Vec3>& points, std::vector<Vec3>& centres,
                                 std::vector<Vec3>& areas)
{
    const label nBoundary = faces.size() - nInternalFaces;
    centres.resize(nBoundary);
    areas.resize(nBoundary);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nBoundary))
    for (label b = 0; b < nBoundary; ++b)
        faceCentreAndArea(faces[nInternalFaces + b], points, centres[b], areas[b]);
}

double volumeFromBoundary(const labelCompactList& faces, label nInternalFaces,
                          const std::vector<Vec3>& points)
{
    std::vector<Vec3> centres, areas;
    computeBoundaryFaceGeometry(faces, nInternalFaces, points, centres, areas);
    double volume = 0;
    for (std::size_t b = 0; b < centres.size(); ++b) volume += dot(areas[b], centres[b]);
    return volume / 3.0;
}

} // namespace pd
