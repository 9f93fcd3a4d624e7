#pragma once
// The dual as polyDual makes it: of the whole mesh, or (when the mesh has several regions or
// internal surfaces) of its parts, joined (see RegionDual.hpp). Parts are the regions
// (cellZones), further cut by internal surfaces (the primal's faceZones of internal faces
// between cells of one region, e.g. Gmsh physical surfaces inside a volume) that separate
// their region. An internal surface with a free edge inside the volume cannot be cut along
// (its rim's dual cells wrap around it) and is left out, with a note.
//   mesh           the dual: cellZones = regions, faceZones = region interfaces "<a>_to_<b>"
//                  and internal surfaces (by name), or with `baffles` each internal surface
//                  as a pair of wall patches "<name>_master" / "<name>_slave"
//   regionMeshes   with `split`: each region's own dual (interfaces as mappedWall pairs)
#include "dual/DualMesh.hpp"

#include <string>
#include <vector>

namespace pd
{

struct PartitionOptions
{
    bool regions = true;  // false: the whole mesh is one region
    bool split = false;   // also each region as its own mesh
    bool baffles = false; // internal surfaces become wall patch pairs
};

struct PartitionedDual
{
    PolyMesh mesh;
    std::vector<PolyMesh> regionMeshes;
    std::vector<std::string> regionNames;
    std::vector<std::string> notes;
};

PartitionedDual buildPartitionedDual(const PolyMesh& primal, const DualOptions& options,
                                     DualReport& report, const PartitionOptions& partition);

} // namespace pd
