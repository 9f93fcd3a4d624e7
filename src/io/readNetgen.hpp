#pragma once
// NETGEN readers: the native mesh file (.vol: sections mesh3d, points, volumeelements,
// surfaceelements[gi|uv], materials, bcnames, ...) and the neutral format (.neu: points,
// volume elements, surface elements with boundary condition numbers). Tets, pyramids, prisms
// and hexes of first or second order (corner nodes kept) become cells; surface triangles and
// quads become boundary elements whose patch is the bc name (.vol `bcnames`, boundaries with
// equal names merged) or `bc_<bcnr>`; materials become regions (cellZones).
#include "mesh/ShapeMesh.hpp"

#include <optional>
#include <string>
#include <utility>

namespace pd
{

struct NetgenInfo
{
    label higherOrderElements = 0; // elements read by their corner nodes only
    label pointsRead = 0;
    label tetsReoriented = 0; // tets, prisms and pyramids: left-handed in Gmsh's numbering
};

// NETGEN numbers its tets, prisms and pyramids with the opposite handedness to Gmsh's (their
// signed volumes are negative): mirrored here in place (the corners of the first face, or the
// base, in the other order), silently, as NETGEN's own loader does; true if it did. Hexes are
// left to the generic re-orientation, which notes what it turns.
inline bool mirrorNetgenHandedness(CellShape shape, label* nodes)
{
    switch (shape)
    {
    case CellShape::tet:
        std::swap(nodes[1], nodes[2]);
        return true;
    case CellShape::prism:
        std::swap(nodes[1], nodes[2]);
        std::swap(nodes[4], nodes[5]);
        return true;
    case CellShape::pyramid:
        std::swap(nodes[1], nodes[3]);
        return true;
    default:
        return false;
    }
}

ShapeMesh readNetgenVol(const std::string& path, NetgenInfo& info);
ShapeMesh readNetgenNeutral(const std::string& path, NetgenInfo& info);

// The cell shape of a NETGEN volume element with `nodes` nodes (4 tet, 5 pyramid, 6 prism,
// 8 hex; 10, 13, 15, 20 their second-order forms), none for other counts.
inline std::optional<CellShape> netgenVolumeShape(int nodes)
{
    switch (nodes)
    {
    case 4:
    case 10:
        return CellShape::tet;
    case 5:
    case 13:
        return CellShape::pyramid;
    case 6:
    case 12:
    case 15:
        return CellShape::prism;
    case 8:
    case 20:
        return CellShape::hex;
    default:
        return {};
    }
}

// Corner count of a NETGEN surface element with `nodes` nodes (3, 6: triangle; 4, 8: quad).
inline int netgenSurfaceCorners(int nodes)
{
    switch (nodes)
    {
    case 3:
    case 6:
        return 3;
    case 4:
    case 8:
        return 4;
    default:
        return 0;
    }
}

} // namespace pd
