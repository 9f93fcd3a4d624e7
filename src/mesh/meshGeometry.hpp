#pragma once
// Face and cell geometry of a polyMesh by OpenFOAM's formulas (primitiveMeshFaceCentresAndAreas,
// primitiveMeshCellCentresAndVols), so our figures match checkMesh's to round-off.
#include "core/CompactList.hpp"
#include "core/Vec3.hpp"

#include <span>
#include <vector>

namespace pd
{

// faceCentres, faceAreas: (nFaces).
void computeFaceGeometry(const labelCompactList& faces, const std::vector<Vec3>& points,
                         std::vector<Vec3>& faceCentres, std::vector<Vec3>& faceAreas);

// One cell's centre and volume from its faces' geometry (what computeCellGeometry does for
// every cell, bit for bit): for a caller that moves points and keeps its cells up to date.
void cellCentreAndVolume(label c, const std::vector<label>& owner, std::span<const label> cellFaces,
                         const std::vector<Vec3>& faceCentres, const std::vector<Vec3>& faceAreas,
                         Vec3& centre, double& volume);

// cellCentres, cellVolumes: (nCells), from the face geometry; cellFaces as buildCellFaces makes it.
void computeCellGeometry(const std::vector<label>& owner, const labelCompactList& cellFaces,
                         const std::vector<Vec3>& faceCentres, const std::vector<Vec3>& faceAreas,
                         std::vector<Vec3>& cellCentres, std::vector<double>& cellVolumes);

// Centres and area vectors of the boundary faces only (nBoundaryFaces, face f at
// f - nInternalFaces): what boundary classification needs, without the whole mesh's geometry.
void computeBoundaryFaceGeometry(const labelCompactList& faces, label nInternalFaces,
                                 const std::vector<Vec3>& points, std::vector<Vec3>& centres,
                                 std::vector<Vec3>& areas);

// Volume enclosed by the boundary faces, 1/3 sum S_f . x_f (divergence theorem): the sum of
// the cell volumes of a closed mesh, without computing them.
double volumeFromBoundary(const labelCompactList& faces, label nInternalFaces,
                          const std::vector<Vec3>& points);

} // namespace pd
