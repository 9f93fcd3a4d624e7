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
// With kept cells (PartitionOptions::keep) each region's kept cells are a part of their own,
// joined to the dual as the regions are; they stay in their region's cellZone.
#include "dual/DualMesh.hpp"
#include "dual/KeptCells.hpp"

#include <string>
#include <vector>

namespace pd
{

struct PartitionOptions
{
    bool regions = true;  // false: the whole mesh is one region
    bool split = false;   // also each region as its own mesh
    bool baffles = false; // internal surfaces become wall patch pairs
    // Cells of these shapes are kept as they are (not with `split`); the rest is dualled with
    // the faces to them as its boundary, and joined to them through the faces' kites.
    KeepShapes keep;
};

struct PartitionedDual
{
    PolyMesh mesh;
    std::vector<PolyMesh> regionMeshes;
    // (regionMeshes) for each region mesh point, the mesh's point it is (followFinishedMesh)
    std::vector<std::vector<label>> regionMeshPoints;
    std::vector<std::string> regionNames;
    std::vector<std::string> notes;
    std::vector<label> keptCells; // (nKept) the mesh's cells kept from the primal, ascending
    bool keepIgnored = false;     // cells of the kept shapes dualled all the same (`split`)
};

// The dual polyDual writes: buildValidPartitionedDual, then improveQuality.
PartitionedDual buildPartitionedDual(const PolyMesh& primal, const DualOptions& options,
                                     DualReport& report, const PartitionOptions& partition);

// The valid dual, before the quality stage: for a caller that frees the primal before
// improveQuality (the primal's arrays are a fifth of the 2.2M-tet cube's peak memory, and the
// quality stage's work comes on top of what is left).
PartitionedDual buildValidPartitionedDual(const PolyMesh& primal, const DualOptions& options,
                                          DualReport& report, const PartitionOptions& partition);

// The quality stage (DualOptions::orthogonalSweeps, qualityTarget) on a valid dual's written
// meshes: the finished mesh, or with -regions split the regions' own; the report's figures
// become theirs.
void improveQuality(PartitionedDual& out, const DualOptions& options, DualReport& report);

} // namespace pd
