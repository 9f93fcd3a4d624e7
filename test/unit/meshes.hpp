#pragma once
// Tiny hand-made meshes shared by the unit tests: one tet, two tets, a cube of 6 tets and a
// structured n x n x n hex block, built through polyMeshFromShapes like a reader would.
#include "mesh/ShapeMesh.hpp"

#include <string>
#include <vector>

namespace pd::test
{

// Boundary elements: every boundary face of the cells, patch by the axis-aligned plane it lies
// on (x0, x1, y0, y1, z0, z1) or "other".
PolyMesh fromShapes(ShapeMesh shapes, bool tagBoundary = true);

PolyMesh oneTet();
PolyMesh twoTets();
PolyMesh cubeOfSixTets();
PolyMesh hexBlock(int n);

// Region of each cell of a mesh: 0 where its centre has x < 0.5, else 1.
std::vector<label> halvesInX(const PolyMesh& m);

} // namespace pd::test
