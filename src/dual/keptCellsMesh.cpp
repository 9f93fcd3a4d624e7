// keptCellsMesh: the kept cells' own mesh, interface faces split into kites.
//   mesh (kept nCells), pointOrigins (mesh nPoints) in the subset's numbering
#include "dual/KeptCells.hpp"

#include "core/Profile.hpp"
#include "geometry/Polygon.hpp"
#include "mesh/orderFaces.hpp"

#include "core/Mask.hpp"
#include <unordered_map>

namespace pd
{

namespace
{

// The kept mesh's points beyond the subset's: interface edge midpoints and kite face centres,
// numbered as they are first needed, with their origins.
struct KeptPoints
{
    const RegionSubset& sub;
    const std::unordered_set<std::uint64_t>& interfaceEdges;
    std::vector<Vec3> points;
    std::vector<DualPointOrigin> origins;
    std::unordered_map<std::uint64_t, label> midpointOfEdge; // subset edgeKey -> point

    bool onInterface(label a, label b) const
    {
        return interfaceEdges.count(edgeKey(sub.pointMap[a], sub.pointMap[b])) != 0;
    }

    label midpoint(label a, label b)
    {
        auto [it, inserted] =
            midpointOfEdge.try_emplace(edgeKey(a, b), static_cast<label>(points.size()));
        if (inserted)
        {
            points.push_back(0.5 * (points[a] + points[b]));
            origins.push_back({DualPointKind::edgeMidpoint, std::min(a, b), std::max(a, b)});
        }
        return it->second;
    }
};

void appendFace(FaceSet& set, const std::vector<label>& loop, label back, label front, label patch)
{
    set.faces.appendRow(loop.begin(), loop.end());
    set.backCell.push_back(back);
    set.frontCell.push_back(front);
    set.patch.push_back(patch);
}

} // namespace

KeptCellsMesh keptCellsMesh(const RegionSubset& sub, const Mask& kitePatch,
                            const std::unordered_set<std::uint64_t>& interfaceEdges)
{
    PD_PROFILE("kept cells' mesh");
    const PolyMesh& m = sub.mesh;
    KeptPoints kp{sub, interfaceEdges, m.points, {}, {}};
    kp.origins.reserve(m.points.size());
    for (label p = 0; p < m.nPoints(); ++p)
        kp.origins.push_back({DualPointKind::primalPoint, p, NO_INDEX});
    const std::vector<label> facePatch = m.boundaryFacePatch();
    FaceSet set;
    std::vector<label> loop;
    for (label f = 0; f < m.nFaces(); ++f)
    {
        const auto v = m.faces[f];
        const std::size_t n = v.size();
        const bool internal = f < m.nInternalFaces();
        const label patch = internal ? NO_INDEX : facePatch[f - m.nInternalFaces()];
        const label front = internal ? m.neighbour[f] : NO_INDEX;
        if (!internal && kitePatch[patch])
        {
            // One kite per vertex, in the face's sense: the vertex, its leaving side's midpoint,
            // the centre, its arriving side's midpoint.
            Vec3 centre, area;
            faceCentreAndArea(v, m.points, centre, area);
            const label c = static_cast<label>(kp.points.size());
            kp.points.push_back(centre);
            kp.origins.push_back({DualPointKind::faceCentre, f, NO_INDEX});
            for (std::size_t i = 0; i < n; ++i)
            {
                const label p = v[i], next = v[(i + 1) % n], prev = v[(i + n - 1) % n];
                loop = {p, kp.midpoint(p, next), c, kp.midpoint(prev, p)};
                appendFace(set, loop, m.owner[f], NO_INDEX, patch);
            }
            continue;
        }
        loop.clear();
        for (std::size_t i = 0; i < n; ++i)
        {
            const label p = v[i], next = v[(i + 1) % n];
            loop.push_back(p);
            if (kp.onInterface(p, next)) loop.push_back(kp.midpoint(p, next));
        }
        appendFace(set, loop, m.owner[f], front, patch);
    }
    KeptCellsMesh out;
    out.mesh = orderFaces(std::move(kp.points), std::move(set), emptyPatches(m.patches));
    out.pointOrigins = std::move(kp.origins);
    return out;
}

} // namespace pd
