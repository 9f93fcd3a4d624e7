#include "mesh/subsetRegion.hpp"

#include "mesh/orderFaces.hpp"

#include <algorithm>
#include <map>

namespace pd
{

RegionSubset subsetRegion(const PolyMesh& mesh, const std::vector<label>& cellRegion, label region,
                          const std::vector<std::string>& regionNames)
{
    RegionSubset sub;
    const label nCells = mesh.nCells();
    const label nInternal = mesh.nInternalFaces();
    std::vector<label> localCell(nCells, NO_INDEX);
    for (label c = 0; c < nCells; ++c)
        if (cellRegion[c] == region)
        {
            localCell[c] = static_cast<label>(sub.cellMap.size());
            sub.cellMap.push_back(c);
        }

    // The regions this one touches, in region order: one interface patch each.
    std::map<label, label> interfacePatch;
    for (label f = 0; f < nInternal; ++f)
    {
        const label ro = cellRegion[mesh.owner[f]], rn = cellRegion[mesh.neighbour[f]];
        if (ro != rn && (ro == region || rn == region))
            interfacePatch.try_emplace(ro == region ? rn : ro, 0);
    }
    std::vector<Patch> patches = emptyPatches(mesh.patches);
    sub.interfaceRegion.assign(patches.size(), NO_INDEX);
    for (auto& [other, patch] : interfacePatch)
    {
        patch = static_cast<label>(patches.size());
        patches.push_back(
            {regionNames[region] + "_to_" + regionNames[other], "wall", 0, 0, {}, {}});
        sub.interfaceRegion.push_back(other);
    }

    std::vector<label> localPoint(mesh.nPoints(), NO_INDEX);
    FaceSet set;
    std::vector<label> loop;
    auto add = [&](label f, bool reversed, label back, label front, label patch)
    {
        const auto v = mesh.faces[f];
        loop.assign(v.begin(), v.end());
        if (reversed) std::reverse(loop.begin() + 1, loop.end()); // same first point, other sense
        for (label& p : loop)
        {
            if (localPoint[p] == NO_INDEX)
            {
                localPoint[p] = static_cast<label>(sub.pointMap.size());
                sub.pointMap.push_back(p);
            }
            p = localPoint[p];
        }
        set.faces.appendRow(loop.begin(), loop.end());
        set.backCell.push_back(back);
        set.frontCell.push_back(front);
        set.patch.push_back(patch);
    };
    const std::vector<label> facePatch = mesh.boundaryFacePatch();
    for (label f = 0; f < mesh.nFaces(); ++f)
    {
        const label o = localCell[mesh.owner[f]];
        if (f >= nInternal)
        {
            if (o != NO_INDEX) add(f, false, o, NO_INDEX, facePatch[f - nInternal]);
            continue;
        }
        const label n = localCell[mesh.neighbour[f]];
        if (o != NO_INDEX && n != NO_INDEX)
            add(f, false, o, n, NO_INDEX);
        else if (o != NO_INDEX)
            add(f, false, o, NO_INDEX, interfacePatch[cellRegion[mesh.neighbour[f]]]);
        else if (n != NO_INDEX)
            add(f, true, n, NO_INDEX, interfacePatch[cellRegion[mesh.owner[f]]]);
    }
    std::vector<Vec3> points(sub.pointMap.size());
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = mesh.points[sub.pointMap[i]];
    sub.mesh = orderFaces(std::move(points), std::move(set), std::move(patches));
    return sub;
}

} // namespace pd
