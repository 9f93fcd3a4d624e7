#pragma once
// ShapeMesh: a mesh as element generators write it (cells by shape and vertex list, boundary
// elements by vertex loop and patch), before conversion to face addressing.
//   points             (nPoints)
//   cellShape          (nCells)          tet, pyramid, prism or hex, Gmsh vertex order
//   cellVertices       (nCells) CSR      corner vertices
//   cellTag            (nCells or 0)     the element's number in the file, for messages
//                                        (when empty: firstCellTag + c)
//   cellRegion         (nCells)          index into regionNames, NO_INDEX when none
//   boundaryFaces      (nElements) CSR   triangle / quad loops of the surface elements
//   boundaryPatch      (nElements)       index into patchNames
#include "core/CompactList.hpp"
#include "core/Vec3.hpp"
#include "mesh/PolyMesh.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pd
{

enum class CellShape : std::uint8_t
{
    tet,
    pyramid,
    prism,
    hex
};

struct ShapeMesh
{
    std::vector<Vec3> points;
    std::vector<CellShape> cellShape;
    labelCompactList cellVertices;
    std::vector<std::uint64_t> cellTag;
    std::uint64_t firstCellTag = 1;
    std::vector<label> cellRegion;
    std::vector<std::string> regionNames;
    labelCompactList boundaryFaces;
    std::vector<label> boundaryPatch;
    std::vector<std::string> patchNames;
};

// What the conversion did, for the tool's summary.
struct ConversionReport
{
    label unusedPointsDropped = 0;
    label invertedCellsFixed = 0;
    label defaultFaces = 0;              // boundary faces no surface element tagged
    label unmatchedBoundaryElements = 0; // surface elements on no boundary face (ignored)
    label internalBoundaryElements = 0;  // surface elements on internal faces (ignored)
};

// How the conversion numbers points and cells. input: as the file lists them (unused points
// dropped). spatial: points along a Z-order curve, cells by their lowest point (in input
// order for the same lowest point); the file order is unrelated to space, and the passes
// that follow (faces, edges, the dual, its quality) run up to twice as fast in this one.
enum class MeshOrder
{
    input,
    spatial
};

// Converts to OpenFOAM face addressing: faces found by sorting the cells' faces (bucketed by
// lowest vertex), boundary faces matched to surface elements the same way; unused points
// dropped; patch "defaultFaces" appended when needed; empty patches dropped; one cellZone per
// region. Throws InputError(fileName) for non-conforming meshes.
PolyMesh polyMeshFromShapes(ShapeMesh&& shapes, const std::string& fileName,
                            ConversionReport& report, MeshOrder order = MeshOrder::input);

// Outward-oriented local faces of each shape, in Gmsh vertex numbering.
struct ShapeFaces
{
    int nFaces;
    int nVertices[6];
    int vertex[6][4];
};
const ShapeFaces& shapeFaces(CellShape shape);
int shapeVertexCount(CellShape shape);

} // namespace pd
