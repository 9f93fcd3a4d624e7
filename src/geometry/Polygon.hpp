#pragma once
// Polygon geometry on a vertex loop given as point ids into a point array.
// "thesis N.N": a section of G. Balafas, Polyhedral Mesh Generation for CFD-Analysis of Complex
// Structures (Master's thesis, 2014; ../shared/reference/).
#include "core/Label.hpp"
#include "core/Vec3.hpp"

#include <span>
#include <utility>
#include <vector>

namespace pd
{

// Newell normal of a loop (thesis eq. A.2): twice the vector area, for any planarity.
Vec3 newellNormal(std::span<const label> loop, const std::vector<Vec3>& points);

// Face centre and area vector exactly as OpenFOAM's primitiveMeshFaceCentresAndAreas:
// triangles directly; otherwise a fan about the vertex average, centre weighted by |n_i|.
void faceCentreAndArea(std::span<const label> loop, const std::vector<Vec3>& points, Vec3& centre,
                       Vec3& areaVector);

// The vertices before and after point p in a loop ({NO_INDEX, NO_INDEX} if p is not in it).
std::pair<label, label> neighboursInLoop(std::span<const label> loop, label p);

// Vertex average of a loop (thesis eq. A.1).
Vec3 vertexAverage(std::span<const label> loop, const std::vector<Vec3>& points);

} // namespace pd
