#include "dual/RegionDual.hpp"

#include "core/Assert.hpp"
#include "dual/KeptCells.hpp"
#include "mesh/orderFaces.hpp"
#include "mesh/subsetRegion.hpp"

#include "core/Mask.hpp"
#include <algorithm>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace pd
{

std::vector<label> cellRegions(const PolyMesh& primal, std::vector<std::string>& names)
{
    const label nCells = primal.nCells();
    std::vector<label> region(nCells, NO_INDEX);
    names.clear();
    for (const Zone& zone : primal.cellZones)
    {
        const label r = static_cast<label>(names.size());
        names.push_back(zone.name);
        for (label c : zone.labels)
            if (c >= 0 && c < nCells && region[c] == NO_INDEX) region[c] = r;
    }
    if (std::find(region.begin(), region.end(), NO_INDEX) != region.end())
    {
        const label r = static_cast<label>(names.size());
        names.push_back("unzoned");
        for (label& x : region)
            if (x == NO_INDEX) x = r;
    }
    return region;
}

namespace
{

// A dual point shared by the regions on both sides of an interface, keyed by what it is the
// dual point of: a primal point, edge or face (never by its coordinates).
struct SharedPoints
{
    std::vector<label> ofPoint;                      // (primal nPoints)
    std::unordered_map<std::uint64_t, label> ofEdge; // (a << 32 | b), a < b
    std::map<std::vector<label>, label> ofFace;      // sorted primal vertices
};

// The interface face waiting for its other side.
struct PendingFace
{
    std::vector<label> loop; // merged points, outward from `cell`
    label cell;
};

void addReport(DualReport& total, const DualReport& r, const std::vector<label>& pointMap)
{
    total.featureEdges += r.featureEdges;
    total.featurePoints += r.featurePoints;
    total.splitEdges += r.splitEdges;
    total.keptPoints += r.keptPoints;
    total.liftedCapTets += r.liftedCapTets;
    total.nonManifoldEdges += r.nonManifoldEdges;
    total.badCellsBeforeRepair += r.badCellsBeforeRepair;
    total.badCellsAfterRepair += r.badCellsAfterRepair;
    total.repairedCells += r.repairedCells;
    total.splitCells += r.splitCells;
    total.splitPieces += r.splitPieces;
    total.insertedFaceCentres += r.insertedFaceCentres;
    total.surfacePoints += r.surfacePoints;
    total.cornerSplitCells += r.cornerSplitCells;
    total.cornerPieces += r.cornerPieces;
    total.unsplitCutPoints += r.unsplitCutPoints;
    total.repairRounds = std::max(total.repairRounds, r.repairRounds);
    total.repairDiverged = total.repairDiverged || r.repairDiverged;
    for (DualReport::RepairSite site : r.repairSites)
    {
        site.point = pointMap[site.point];
        total.repairSites.push_back(site);
    }
    total.maxNonOrthogonality = std::max(total.maxNonOrthogonality, r.maxNonOrthogonality);
    total.maxSkewness = std::max(total.maxSkewness, r.maxSkewness);
}

} // namespace

namespace
{

// Points on an interface are never split (their interface faces must be the same from both
// sides); where an interface meets another surface (a patch, another interface) they are kept
// in every region, as the sides may see different numbers of patches there. On an interface to
// kept cells every point is kept: the kept faces' kites meet at it.
struct InterfacePoints
{
    Mask onInterface; // (primal nPoints)
    Mask keep;        // (primal nPoints)
};

InterfacePoints interfacePoints(const PolyMesh& primal, const std::vector<label>& cellRegion,
                                label nRegions, const Mask& keptRegions)
{
    const label nPrimalPoints = primal.nPoints();
    const label nInternal = primal.nInternalFaces();
    InterfacePoints out;
    Mask& onInterface = out.onInterface;
    Mask& keep = out.keep;
    onInterface.assign(nPrimalPoints, 0);
    keep.assign(nPrimalPoints, 0);
    std::vector<label> firstPair(nPrimalPoints, NO_INDEX);
    for (label f = 0; f < nInternal; ++f)
    {
        const label ro = cellRegion[primal.owner[f]], rn = cellRegion[primal.neighbour[f]];
        if (ro == rn) continue;
        const label pair = std::min(ro, rn) * nRegions + std::max(ro, rn);
        const bool toKept = !keptRegions.empty() && keptRegions[ro] != keptRegions[rn];
        for (label p : primal.faces[f])
        {
            onInterface[p] = 1;
            if (toKept) keep[p] = 1;
            if (firstPair[p] == NO_INDEX)
                firstPair[p] = pair;
            else if (firstPair[p] != pair)
                keep[p] = 1;
        }
    }
    for (label f = nInternal; f < primal.nFaces(); ++f)
        for (label p : primal.faces[f])
            if (onInterface[p]) keep[p] = 1;
    return out;
}

// The region's dual options: its interface points kept / never split alone, the forced ones
// split, its interface faces' dual points on their centroids.
DualOptions regionDualOptions(const DualOptions& options, const RegionSubset& sub,
                              const InterfacePoints& iface, const Mask& forceSplit,
                              const Mask& keptRegions)
{
    DualOptions regionOptions = options;
    const label nSubPoints = sub.mesh.nPoints();
    regionOptions.keepPoints.assign(nSubPoints, 0);
    regionOptions.noSplitPoints.assign(nSubPoints, 0);
    regionOptions.centroidBoundaryFaces.assign(sub.mesh.nBoundaryFaces(), 0);
    for (label b = 0; b < sub.mesh.nBoundaryFaces(); ++b)
        regionOptions.centroidBoundaryFaces[b] =
            sub.interfaceRegion[sub.mesh.patchOfFace(sub.mesh.nInternalFaces() + b)] != NO_INDEX;
    if (!keptRegions.empty())
    {
        regionOptions.kiteBoundaryFaces.assign(sub.mesh.nBoundaryFaces(), 0);
        for (label b = 0; b < sub.mesh.nBoundaryFaces(); ++b)
        {
            const label other =
                sub.interfaceRegion[sub.mesh.patchOfFace(sub.mesh.nInternalFaces() + b)];
            regionOptions.kiteBoundaryFaces[b] = other != NO_INDEX && keptRegions[other];
        }
    }
    regionOptions.forceSplitPoints.assign(nSubPoints, 0);
    for (label p = 0; p < nSubPoints; ++p)
    {
        regionOptions.keepPoints[p] = iface.keep[sub.pointMap[p]];
        regionOptions.noSplitPoints[p] = iface.onInterface[sub.pointMap[p]];
        regionOptions.forceSplitPoints[p] = forceSplit[sub.pointMap[p]];
    }
    regionOptions.recordPointOrigins = true;
    return regionOptions;
}

// The merged index of each of a region dual's points: the shared ones (by what they are the dual
// point of) once, the others appended to `points` as they are.
std::vector<label> mergeRegionPoints(const PolyMesh& dual, const DualReport& regionReport,
                                     const RegionSubset& sub, SharedPoints& shared,
                                     std::vector<Vec3>& points)
{
    // Points: the shared ones once, the others as they are.
    const auto& origins = regionReport.pointOrigins;
    PD_ASSERT(origins.size() == dual.points.size());
    const label subInternal = sub.mesh.nInternalFaces();
    std::vector<label> mergedPoint(dual.points.size());
    std::vector<label> key;
    for (std::size_t i = 0; i < origins.size(); ++i)
    {
        const DualPointOrigin& o = origins[i];
        label* slot = nullptr;
        switch (o.kind)
        {
        case DualPointKind::cellCentre:
            break;
        case DualPointKind::faceCentre:
            if (o.a >= subInternal && sub.interfaceRegion[sub.mesh.patchOfFace(o.a)] != NO_INDEX)
            {
                key.clear();
                for (label v : sub.mesh.faces[o.a]) key.push_back(sub.pointMap[v]);
                std::sort(key.begin(), key.end());
                slot = &shared.ofFace.try_emplace(key, NO_INDEX).first->second;
            }
            break;
        case DualPointKind::edgeMidpoint:
        {
            label a = sub.pointMap[o.a], b = sub.pointMap[o.b];
            if (a > b) std::swap(a, b);
            slot = &shared.ofEdge
                        .try_emplace(static_cast<std::uint64_t>(a) << 32 |
                                         static_cast<std::uint32_t>(b),
                                     NO_INDEX)
                        .first->second;
            break;
        }
        case DualPointKind::primalPoint:
            slot = &shared.ofPoint[sub.pointMap[o.a]];
            break;
        }
        if (slot && *slot != NO_INDEX)
        {
            mergedPoint[i] = *slot;
            continue;
        }
        mergedPoint[i] = static_cast<label>(points.size());
        points.push_back(dual.points[i]);
        if (slot) *slot = mergedPoint[i];
    }
    return mergedPoint;
}

// The region dual's faces into the joined set (cells offset by `offset`): internal and patch
// faces as they are, interface faces paired with the other side's (`pending` until it comes).
void appendRegionFaces(const PolyMesh& dual, const RegionSubset& sub,
                       const std::vector<label>& mergedPoint, label offset, FaceSet& set,
                       std::map<std::vector<label>, PendingFace>& pending)
{
    // Faces: internal and patch faces as they are; interface faces paired with the other
    // side's.
    const label nDualInternal = dual.nInternalFaces();
    const std::vector<label> dualPatch = dual.boundaryFacePatch();
    std::vector<label> loop;
    for (label f = 0; f < dual.nFaces(); ++f)
    {
        loop.clear();
        for (label v : dual.faces[f]) loop.push_back(mergedPoint[v]);
        const label back = dual.owner[f] + offset;
        if (f < nDualInternal)
        {
            set.faces.appendRow(loop.begin(), loop.end());
            set.backCell.push_back(back);
            set.frontCell.push_back(dual.neighbour[f] + offset);
            set.patch.push_back(NO_INDEX);
            continue;
        }
        const label patch = dualPatch[f - nDualInternal];
        if (sub.interfaceRegion[patch] == NO_INDEX)
        {
            set.faces.appendRow(loop.begin(), loop.end());
            set.backCell.push_back(back);
            set.frontCell.push_back(NO_INDEX);
            set.patch.push_back(patch); // the primal's patches come first in every region
            continue;
        }
        std::vector<label> sorted = loop;
        std::sort(sorted.begin(), sorted.end());
        auto it = pending.find(sorted);
        if (it == pending.end())
        {
            pending.emplace(std::move(sorted), PendingFace{loop, back});
            continue;
        }
        set.faces.appendRow(it->second.loop.begin(), it->second.loop.end());
        set.backCell.push_back(it->second.cell);
        set.frontCell.push_back(back);
        set.patch.push_back(NO_INDEX);
        pending.erase(it);
    }
}

// Region r's mesh on its own: only the patches it has faces on. Interfaces become mappedWall
// patch pairs, each naming its partner, as OpenFOAM's splitMeshRegions writes them for
// multi-region solvers.
PolyMesh regionMeshOnItsOwn(PolyMesh dual, const RegionSubset& sub,
                            const std::vector<std::string>& names, label r)
{
    std::vector<Patch> kept;
    for (std::size_t i = 0; i < dual.patches.size(); ++i)
    {
        Patch p = dual.patches[i];
        if (p.size == 0) continue;
        if (const label other = sub.interfaceRegion[i]; other != NO_INDEX)
        {
            p.type = "mappedWall";
            p.inGroups = {"wall"};
            p.entries = {{"sampleMode", "nearestPatchFace"},
                         {"sampleRegion", names[other]},
                         {"samplePatch", names[other] + "_to_" + names[r]}};
        }
        kept.push_back(std::move(p));
    }
    dual.patches = std::move(kept);
    return dual;
}

// The joined mesh's zones: the regions' cells (cellStart: the first cell of each region), and
// the faces between cells of different regions.
void addRegionZones(PolyMesh& m, const std::vector<label>& cellStart,
                    const std::vector<std::string>& names)
{
    const label nRegions = static_cast<label>(names.size());
    std::vector<label> regionOfCell(cellStart.back());
    for (label r = 0; r < nRegions; ++r)
    {
        if (cellStart[r + 1] == cellStart[r]) continue;
        Zone z{names[r], {}, {}};
        for (label c = cellStart[r]; c < cellStart[r + 1]; ++c)
        {
            z.labels.push_back(c);
            regionOfCell[c] = r;
        }
        m.cellZones.push_back(std::move(z));
    }
    std::map<std::pair<label, label>, Zone> faceZones;
    for (label f = 0; f < m.nInternalFaces(); ++f)
    {
        const label ro = regionOfCell[m.owner[f]], rn = regionOfCell[m.neighbour[f]];
        if (ro == rn) continue;
        const auto pair = std::minmax(ro, rn);
        Zone& z = faceZones[{pair.first, pair.second}];
        if (z.name.empty()) z.name = names[pair.first] + "_to_" + names[pair.second];
        z.labels.push_back(f);
        z.flipMap.push_back(ro != pair.first);
    }
    for (auto& [pair, z] : faceZones) m.faceZones.push_back(std::move(z));
}

// The primal edges of the faces between kept and dualled regions (empty without kept ones):
// the kept side inserts their midpoints, as the core's dual has them.
std::unordered_set<std::uint64_t> keptInterfaceEdges(const PolyMesh& primal,
                                                     const std::vector<label>& cellRegion,
                                                     const Mask& keptRegions)
{
    std::unordered_set<std::uint64_t> edges;
    if (keptRegions.empty()) return edges;
    for (label f = 0; f < primal.nInternalFaces(); ++f)
    {
        if (keptRegions[cellRegion[primal.owner[f]]] ==
            keptRegions[cellRegion[primal.neighbour[f]]])
            continue;
        const auto v = primal.faces[f];
        for (std::size_t i = 0; i < v.size(); ++i)
            edges.insert(edgeKey(v[i], v[(i + 1) % v.size()]));
    }
    return edges;
}

// (sub nPatches) the kept region's patches facing a dualled region.
Mask kitePatches(const RegionSubset& sub, const Mask& keptRegions)
{
    Mask kite(sub.interfaceRegion.size(), 0);
    for (std::size_t i = 0; i < kite.size(); ++i)
        kite[i] = sub.interfaceRegion[i] != NO_INDEX && !keptRegions[sub.interfaceRegion[i]];
    return kite;
}

// One pass over the regions: each region's dual (the points in forceSplit split into corner
// pieces on every side), joined. cellPoint: (merged nCells) the primal point of each cell;
// unsplitBad: primal points a region could not repair alone.
RegionDual joinRegionDuals(const PolyMesh& primal, const std::vector<label>& cellRegion,
                           const std::vector<std::string>& names, const DualOptions& options,
                           const Mask& forceSplit, const Mask& keptRegions, DualReport& report,
                           bool keepRegionMeshes, std::vector<label>& cellPoint,
                           std::vector<label>& unsplitBad)
{
    const label nRegions = static_cast<label>(names.size());
    RegionDual out;
    out.names = names;
    const InterfacePoints iface = interfacePoints(primal, cellRegion, nRegions, keptRegions);
    const std::unordered_set<std::uint64_t> keptEdges =
        keptInterfaceEdges(primal, cellRegion, keptRegions);

    SharedPoints shared;
    shared.ofPoint.assign(primal.nPoints(), NO_INDEX);
    std::vector<Vec3> points;
    FaceSet set;
    std::map<std::vector<label>, PendingFace> pending;
    std::vector<label> cellStart{0};
    out.regions.resize(keepRegionMeshes ? nRegions : 0);
    out.mergedPoints.resize(out.regions.size());

    for (label r = 0; r < nRegions; ++r)
    {
        RegionSubset sub = subsetRegion(primal, cellRegion, r, names);
        if (sub.cellMap.empty())
        {
            cellStart.push_back(cellStart.back());
            continue;
        }
        DualReport regionReport;
        PolyMesh dual;
        if (!keptRegions.empty() && keptRegions[r])
        {
            // A kept cell is no primal point's dual cell: NO_INDEX, never forced to split.
            KeptCellsMesh kept = keptCellsMesh(sub, kitePatches(sub, keptRegions), keptEdges);
            dual = std::move(kept.mesh);
            regionReport.pointOrigins = std::move(kept.pointOrigins);
            cellPoint.insert(cellPoint.end(), dual.nCells(), NO_INDEX);
        }
        else
        {
            const DualOptions regionOptions =
                regionDualOptions(options, sub, iface, forceSplit, keptRegions);
            dual = buildDualMesh(sub.mesh, regionOptions, regionReport);
            addReport(report, regionReport, sub.pointMap);
            for (label p : regionReport.unsplitBadPoints) unsplitBad.push_back(sub.pointMap[p]);
            for (label p = 0; p < sub.mesh.nPoints(); ++p)
                for (label d = regionReport.cellStart[p]; d < regionReport.cellStart[p + 1]; ++d)
                    cellPoint.push_back(sub.pointMap[p]);
        }

        const std::vector<label> mergedPoint =
            mergeRegionPoints(dual, regionReport, sub, shared, points);
        const label offset = cellStart.back();
        appendRegionFaces(dual, sub, mergedPoint, offset, set, pending);
        cellStart.push_back(offset + dual.nCells());
        if (keepRegionMeshes)
        {
            out.regions[r] = regionMeshOnItsOwn(std::move(dual), sub, names, r);
            out.mergedPoints[r] = mergedPoint;
        }
    }
    if (!pending.empty())
        throw std::logic_error("region dual: " + std::to_string(pending.size()) +
                               " interface faces have no partner on the other side (the two "
                               "regions' duals differ there)");

    std::vector<Patch> patches = emptyPatches(primal.patches);
    out.merged = orderFaces(std::move(points), std::move(set), std::move(patches));
    addRegionZones(out.merged, cellStart, names);
    return out;
}

} // namespace

RegionDual buildRegionDual(const PolyMesh& primal, const std::vector<label>& cellRegion,
                           const std::vector<std::string>& names, const DualOptions& options,
                           DualReport& report, bool keepRegionMeshes, const Mask& keptRegions)
{
    // A point on an interface is repaired on every side at once or not at all (its interface
    // faces must match): the points a region could not repair alone, and those of the joined
    // mesh's failing cells (a shared dual point placed by one side moves the other's cells), are
    // split into corner pieces in every region, and the regions built again.
    const DualReport before = report;
    Mask forceSplit = options.forceSplitPoints;
    forceSplit.resize(primal.nPoints(), 0);
    label failingAsItCame = 0;
    for (int pass = 0;; ++pass)
    {
        report = before;
        std::vector<label> cellPoint, unsplitBad;
        RegionDual out =
            joinRegionDuals(primal, cellRegion, names, options, forceSplit, keptRegions, report,
                            keepRegionMeshes, cellPoint, unsplitBad);
        if (!options.repair) return out;
        // The cells that failed are those of the first pass's first assemblies: the second
        // pass starts from the forced splits.
        if (pass == 0) failingAsItCame = report.badCellsBeforeRepair;
        report.badCellsBeforeRepair = failingAsItCame;
        // The joined mesh's figures are the honest ones (its shared points are placed once).
        PD_ASSERT(static_cast<label>(cellPoint.size()) == out.merged.nCells());
        const CellQuality quality = assessCells(out.merged, options.limits);
        report.setFigures(quality);
        if (pass == 1 || report.repairDiverged) return out;
        bool more = false;
        auto force = [&](label p)
        {
            if (!forceSplit[p]) forceSplit[p] = 1, more = true;
        };
        for (label p : unsplitBad) force(p);
        for (label c = 0; c < out.merged.nCells(); ++c)
            if (quality.bad[c] && cellPoint[c] != NO_INDEX) force(cellPoint[c]);
        if (!more) return out;
    }
}

} // namespace pd
