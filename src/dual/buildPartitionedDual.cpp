#include "dual/PartitionedDual.hpp"

#include "check/checks.hpp"
#include "core/Assert.hpp"

#include "core/Profile.hpp"
#include "core/UnionFind.hpp"
#include "dual/RegionDual.hpp"
#include "geometry/Polygon.hpp"
#include "mesh/orderFaces.hpp"

#include "core/Mask.hpp"
#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <numbers>
#include <numeric>
#include <omp.h>
#include <optional>

namespace pd
{

namespace
{

Zone zoneOfAllCells(const std::string& name, label nCells)
{
    Zone all{name, std::vector<label>(nCells), {}};
    std::iota(all.labels.begin(), all.labels.end(), 0);
    return all;
}

// What a dual face between two parts is: nothing (same part), a region interface, or an
// internal surface.
struct FaceKind
{
    enum
    {
        none,
        interface,
        surface
    } kind = none;
    std::string zone;
    bool flip = false;
    bool masterSideIsOwner = true; // internal surface: the owner is on the surface's back side
};

// The zones of a joined or split dual: cellZones as given, faceZones from kindOf (region
// interfaces and internal surfaces); with `baffles` each internal-surface face first becomes a
// pair of wall faces, "<surface>_master" on the side the surface's normal points away from.
template <class KindOf>
PolyMesh finishZones(PolyMesh dual, KindOf&& kindOf, std::vector<Zone> cellZones, bool baffles)
{
    if (baffles)
    {
        // Each internal-surface face becomes two wall faces, one per side (OpenFOAM's baffles).
        std::vector<Patch> patches = emptyPatches(dual.patches);
        std::map<std::string, label> masterPatch;
        FaceSet set;
        std::vector<label> loop;
        for (label f = 0; f < dual.nFaces(); ++f)
        {
            const auto v = dual.faces[f];
            loop.assign(v.begin(), v.end());
            const bool internal = f < dual.nInternalFaces();
            const FaceKind k = internal ? kindOf(dual, f) : FaceKind{};
            if (k.kind != FaceKind::surface)
            {
                set.faces.appendRow(loop.begin(), loop.end());
                set.backCell.push_back(dual.owner[f]);
                set.frontCell.push_back(internal ? dual.neighbour[f] : NO_INDEX);
                set.patch.push_back(internal ? NO_INDEX : dual.patchOfFace(f));
                continue;
            }
            auto [it, inserted] =
                masterPatch.try_emplace(k.zone, static_cast<label>(patches.size()));
            if (inserted)
            {
                patches.push_back({k.zone + "_master", "wall", 0, 0, {"wall"}, {}});
                patches.push_back({k.zone + "_slave", "wall", 0, 0, {"wall"}, {}});
            }
            const label master = it->second;
            set.faces.appendRow(loop.begin(), loop.end());
            set.backCell.push_back(dual.owner[f]);
            set.frontCell.push_back(NO_INDEX);
            set.patch.push_back(k.masterSideIsOwner ? master : master + 1);
            std::reverse(loop.begin() + 1, loop.end());
            set.faces.appendRow(loop.begin(), loop.end());
            set.backCell.push_back(dual.neighbour[f]);
            set.frontCell.push_back(NO_INDEX);
            set.patch.push_back(k.masterSideIsOwner ? master + 1 : master);
        }
        std::vector<Vec3> points = std::move(dual.points);
        dual = orderFaces(std::move(points), std::move(set), std::move(patches));
    }
    dual.cellZones = std::move(cellZones);
    std::map<std::string, Zone> faceZones;
    for (label f = 0; f < dual.nInternalFaces(); ++f)
    {
        const FaceKind k = kindOf(dual, f);
        if (k.kind == FaceKind::none) continue;
        Zone& z = faceZones[k.zone];
        z.name = k.zone;
        z.labels.push_back(f);
        z.flipMap.push_back(k.flip);
    }
    dual.faceZones.clear();
    for (auto& [name, z] : faceZones) dual.faceZones.push_back(std::move(z));
    return dual;
}

} // namespace

namespace
{

// Threads for the dual of a mesh of nCells, for as long as it lives: a parallel loop's start
// and its barriers cost more than a few thousand cells of work gain, and far more on a busy
// machine, where a waiting thread spins against the one doing the work (bench/MEASUREMENTS.md;
// measured with libgomp's spinning waits, which the start-up now turns passive). One of the rules
// of core/Threads.hpp. The output does not depend on the thread count.
class ThreadsForCells
{
  public:
    explicit ThreadsForCells(label nCells) : saved_(omp_get_max_threads())
    {
        constexpr label cellsPerThread = 50000;
        omp_set_num_threads(std::clamp<int>(static_cast<int>(nCells / cellsPerThread), 1, saved_));
    }
    ~ThreadsForCells() { omp_set_num_threads(saved_); }
    ThreadsForCells(const ThreadsForCells&) = delete;
    ThreadsForCells& operator=(const ThreadsForCells&) = delete;

  private:
    int saved_;
};

} // namespace

namespace
{

// How the primal's cells fall into parts: the regions, further cut by the internal surfaces
// that separate their region.
struct Parts
{
    std::vector<std::string> regionNames; // (nRegions) "" for one region without a name
    std::vector<label> region;            // (nCells) region of each cell
    // (nInternalFaces) the faceZone of a surface that cuts its region at the face, or NO_INDEX
    std::vector<label> cutZone;
    // (nInternalFaces) the faceZone of a surface with a free edge (left uncut), or NO_INDEX
    std::vector<label> leakyZoneOfFace;
    std::vector<label> cellPart;   // (nCells) part of each cell
    std::vector<label> partRegion; // (nParts) region of each part
    Mask partKept;                 // (nParts, or empty when none is) parts of kept cells
    bool anyCut = false, anyLeaky = false;
};

// Internal surfaces that cut their region: faces of the primal's faceZones between cells of
// one region. A surface that does not separate the cells on its two sides (it has a free edge
// inside the volume) is dropped, and the parts found again without it. Leaves in `sets` the
// cells connected without crossing a region interface or a cut.
void findCuttingSurfaces(const PolyMesh& primal, bool splitRegions, Parts& parts, UnionFind& sets)
{
    const label nInternal = primal.nInternalFaces();
    const std::vector<label>& region = parts.region;
    std::vector<label>& cutZone = parts.cutZone;
    cutZone.assign(nInternal, NO_INDEX);
    if (!splitRegions)
        for (std::size_t z = 0; z < primal.faceZones.size(); ++z)
            for (label f : primal.faceZones[z].labels)
                if (f >= 0 && f < nInternal &&
                    region[primal.owner[f]] == region[primal.neighbour[f]] &&
                    cutZone[f] == NO_INDEX)
                    cutZone[f] = static_cast<label>(z);
    parts.leakyZoneOfFace.assign(nInternal, NO_INDEX);
    for (;;)
    {
        sets.reset();
        for (label f = 0; f < nInternal; ++f)
        {
            const label o = primal.owner[f], n = primal.neighbour[f];
            if (region[o] == region[n] && cutZone[f] == NO_INDEX) sets.unite(o, n);
        }
        Mask leaky(primal.faceZones.size(), false);
        for (label f = 0; f < nInternal; ++f)
            if (cutZone[f] != NO_INDEX &&
                sets.find(primal.owner[f]) == sets.find(primal.neighbour[f]))
                leaky[cutZone[f]] = true;
        if (std::find(leaky.begin(), leaky.end(), true) == leaky.end()) break;
        for (label f = 0; f < nInternal; ++f)
            if (cutZone[f] != NO_INDEX && leaky[cutZone[f]])
            {
                parts.leakyZoneOfFace[f] = cutZone[f];
                cutZone[f] = NO_INDEX;
            }
    }
    auto any = [](const std::vector<label>& zoneOfFace)
    {
        return std::find_if(zoneOfFace.begin(), zoneOfFace.end(),
                            [](label z) { return z != NO_INDEX; }) != zoneOfFace.end();
    };
    parts.anyCut = any(cutZone);
    parts.anyLeaky = any(parts.leakyZoneOfFace);
}

// The parts: the regions, or (with cuts) the pieces the cuts leave of them (sets' components,
// numbered in cell order).
void numberParts(UnionFind& sets, Parts& parts)
{
    const label nCells = static_cast<label>(parts.region.size());
    parts.cellPart.resize(nCells);
    if (!parts.anyCut)
    {
        parts.cellPart = parts.region;
        for (label r = 0; r < static_cast<label>(parts.regionNames.size()); ++r)
            parts.partRegion.push_back(r);
        return;
    }
    std::vector<label> partOfRoot(nCells, NO_INDEX);
    for (label c = 0; c < nCells; ++c)
    {
        const label root = sets.find(c);
        if (partOfRoot[root] == NO_INDEX)
        {
            partOfRoot[root] = static_cast<label>(parts.partRegion.size());
            parts.partRegion.push_back(parts.region[c]);
        }
        parts.cellPart[c] = partOfRoot[root];
    }
}

// Each region's kept cells (kept: (nCells)) as a part of their own, after the others.
void addKeptParts(const Mask& kept, Parts& parts)
{
    std::vector<label> keptPartOfRegion(parts.regionNames.size(), NO_INDEX);
    parts.partKept.assign(parts.partRegion.size(), 0);
    for (label c = 0; c < static_cast<label>(kept.size()); ++c)
    {
        if (!kept[c]) continue;
        label& part = keptPartOfRegion[parts.region[c]];
        if (part == NO_INDEX)
        {
            part = static_cast<label>(parts.partRegion.size());
            parts.partRegion.push_back(parts.region[c]);
            parts.partKept.push_back(1);
        }
        parts.cellPart[c] = part;
    }
}

Parts partsOf(const PolyMesh& primal, const PartitionOptions& partition)
{
    Parts parts;
    parts.region = partition.regions ? cellRegions(primal, parts.regionNames)
                                     : std::vector<label>(primal.nCells(), 0);
    if (parts.regionNames.empty()) parts.regionNames = {""}; // one region without a name
    UnionFind sets(primal.nCells());
    findCuttingSurfaces(primal, partition.split, parts, sets);
    numberParts(sets, parts);
    return parts;
}

// The dual of a mesh that is one piece: surfaces with free edges are followed by splitting
// the dual cells of their points into the two sides (DualOptions::cutFaces). A surface face is
// a face between two cells of one primal point (its sides) through the centre of a surface
// face; its sense against the primal surface's gives flipMap.
PartitionedDual dualOfOnePiece(const PolyMesh& primal, const DualOptions& options,
                               DualReport& report, const PartitionOptions& partition,
                               const Parts& parts)
{
    const label nInternal = primal.nInternalFaces();
    const std::vector<label>& leakyZoneOfFace = parts.leakyZoneOfFace;
    PartitionedDual out;
    DualOptions cutOptions = options;
    if (parts.anyLeaky)
    {
        cutOptions.cutFaces.assign(primal.nFaces(), 0);
        for (label f = 0; f < nInternal; ++f)
            cutOptions.cutFaces[f] = leakyZoneOfFace[f] != NO_INDEX;
        cutOptions.recordPointOrigins = true;
    }
    PolyMesh dual = buildDualMesh(primal, cutOptions, report);
    if (report.unsplitCutPoints > 0)
        out.notes.push_back(std::to_string(report.unsplitCutPoints) +
                            " points of internal surfaces (where the surface branches, or a free "
                            "edge meets the wall but not along the surface's edge in it) "
                            "keep one dual cell: the surface is open there");
    std::vector<Zone> cellZones;
    if (!parts.regionNames[0].empty())
    {
        cellZones.push_back(zoneOfAllCells(parts.regionNames[0], dual.nCells()));
    }
    if (!parts.anyLeaky)
    {
        dual.cellZones = std::move(cellZones);
        out.mesh = std::move(dual);
        return out;
    }
    std::vector<label> pointOfCell(dual.nCells());
    for (label p = 0; p + 1 < static_cast<label>(report.cellStart.size()); ++p)
        for (label c = report.cellStart[p]; c < report.cellStart[p + 1]; ++c) pointOfCell[c] = p;
    const std::vector<DualPointOrigin> origins = std::move(report.pointOrigins);
    std::vector<Vec3> zoneNormal(nInternal);
    for (label f = 0; f < nInternal; ++f)
        if (leakyZoneOfFace[f] != NO_INDEX)
        {
            Vec3 c;
            faceCentreAndArea(primal.faces[f], primal.points, c, zoneNormal[f]);
            const Zone& z = primal.faceZones[leakyZoneOfFace[f]];
            const std::size_t i = static_cast<std::size_t>(
                std::find(z.labels.begin(), z.labels.end(), f) - z.labels.begin());
            if (i < z.flipMap.size() && z.flipMap[i]) zoneNormal[f] = -1.0 * zoneNormal[f];
        }
    auto kindOf = [&](const PolyMesh& m, label f)
    {
        FaceKind k;
        if (pointOfCell[m.owner[f]] != pointOfCell[m.neighbour[f]]) return k;
        for (label v : m.faces[f])
        {
            const DualPointOrigin& o = origins[v];
            if (o.kind != DualPointKind::faceCentre || o.a >= nInternal ||
                leakyZoneOfFace[o.a] == NO_INDEX)
                continue;
            Vec3 c, area;
            faceCentreAndArea(m.faces[f], m.points, c, area);
            k.kind = FaceKind::surface;
            k.zone = primal.faceZones[leakyZoneOfFace[o.a]].name;
            k.masterSideIsOwner = dot(area, zoneNormal[o.a]) >= 0;
            k.flip = !k.masterSideIsOwner;
            return k;
        }
        return k;
    };
    out.mesh = finishZones(std::move(dual), kindOf, std::move(cellZones), partition.baffles);
    return out;
}

// The names of the parts: their region's ("part" for one without a name), numbered "_1",
// "_2", ... when cut surfaces split the regions.
std::vector<std::string> partNamesOf(const Parts& parts)
{
    const label nParts = static_cast<label>(parts.partRegion.size());
    std::vector<std::string> partNames(nParts);
    std::vector<int> seen(parts.regionNames.size(), 0);
    for (label p = 0; p < nParts; ++p)
    {
        const label r = parts.partRegion[p];
        const std::string base = parts.regionNames[r].empty() ? "part" : parts.regionNames[r];
        if (!parts.partKept.empty() && parts.partKept[p])
            partNames[p] = base + "_kept";
        else
            partNames[p] = parts.anyCut ? base + "_" + std::to_string(++seen[r]) : base;
    }
    return partNames;
}

// Each internal surface's sides: the part its normal (flipMap applied) points away from.
// (part, part) -> (zone, back part)
std::map<std::pair<label, label>, std::pair<label, label>> surfaceSides(const PolyMesh& primal,
                                                                        const Parts& parts)
{
    std::map<std::pair<label, label>, std::pair<label, label>> surfaceOfPair;
    for (label f = 0; f < primal.nInternalFaces(); ++f)
    {
        const label zone = parts.cutZone[f];
        if (zone == NO_INDEX) continue;
        const label a = parts.cellPart[primal.owner[f]], b = parts.cellPart[primal.neighbour[f]];
        // A surface between kept cells and the core is not followed: the pair is the interface.
        if (!parts.partKept.empty() && (parts.partKept[a] || parts.partKept[b])) continue;
        const Zone& z = primal.faceZones[zone];
        const std::size_t i = static_cast<std::size_t>(
            std::find(z.labels.begin(), z.labels.end(), f) - z.labels.begin());
        const bool flip = i < z.flipMap.size() && z.flipMap[i];
        surfaceOfPair.try_emplace(std::minmax(a, b), zone, flip ? b : a);
    }
    return surfaceOfPair;
}

// The dual of a mesh in several parts: each part dualled on its own and joined
// (buildRegionDual); the faces between parts are region interfaces or internal surfaces.
PartitionedDual dualOfSeveralParts(const PolyMesh& primal, const DualOptions& options,
                                   DualReport& report, const PartitionOptions& partition,
                                   const Parts& parts)
{
    PartitionedDual out;
    for (std::size_t z = 0; z < primal.faceZones.size(); ++z)
        if (std::find(parts.leakyZoneOfFace.begin(), parts.leakyZoneOfFace.end(),
                      static_cast<label>(z)) != parts.leakyZoneOfFace.end())
            out.notes.push_back("internal surface " + primal.faceZones[z].name +
                                " has a free edge inside the volume of a mesh with several regions "
                                "or cut surfaces: "
                                "the dual does not follow it there (left out)");
    const std::vector<std::string> partNames = partNamesOf(parts);
    const auto surfaceOfPair = surfaceSides(primal, parts);

    RegionDual joined = buildRegionDual(primal, parts.cellPart, partNames, options, report,
                                        partition.split, parts.partKept);
    PolyMesh& dual = joined.merged;
    if (partition.split)
    {
        out.regionMeshes = std::move(joined.regions);
        out.regionMeshPoints = std::move(joined.mergedPoints);
        out.regionNames = partNames;
    }

    // The dual's cells by part (its cellZones are the parts, empty ones left out), then the
    // zones by region.
    std::vector<label> dualPart(dual.nCells(), NO_INDEX);
    for (const Zone& z : dual.cellZones)
    {
        const label p = static_cast<label>(std::find(partNames.begin(), partNames.end(), z.name) -
                                           partNames.begin());
        for (label c : z.labels) dualPart[c] = p;
    }
    const std::vector<label>& partRegion = parts.partRegion;
    const std::vector<std::string>& regionNames = parts.regionNames;
    std::vector<Zone> cellZones;
    for (label r = 0; r < static_cast<label>(regionNames.size()); ++r)
    {
        Zone z{regionNames[r].empty() ? "part" : regionNames[r], {}, {}};
        for (label c = 0; c < dual.nCells(); ++c)
            if (partRegion[dualPart[c]] == r) z.labels.push_back(c);
        if (!z.labels.empty() && !regionNames[r].empty()) cellZones.push_back(std::move(z));
    }
    auto kindOf = [&](const PolyMesh& m, label f)
    {
        FaceKind k;
        const label a = dualPart[m.owner[f]], b = dualPart[m.neighbour[f]];
        if (a == b) return k;
        const label ra = partRegion[a], rb = partRegion[b];
        if (ra != rb)
        {
            k.kind = FaceKind::interface;
            k.zone = regionNames[std::min(ra, rb)] + "_to_" + regionNames[std::max(ra, rb)];
            k.flip = ra > rb;
            return k;
        }
        const auto it = surfaceOfPair.find(std::minmax(a, b));
        if (it == surfaceOfPair.end()) return k; // pieces of one region that only touch at edges
        k.kind = FaceKind::surface;
        k.zone = primal.faceZones[it->second.first].name;
        k.masterSideIsOwner = a == it->second.second;
        k.flip = !k.masterSideIsOwner;
        return k;
    };
    if (!parts.partKept.empty())
        for (label c = 0; c < dual.nCells(); ++c)
            if (parts.partKept[dualPart[c]]) out.keptCells.push_back(c);
    out.mesh = finishZones(std::move(dual), kindOf, std::move(cellZones),
                           partition.baffles && parts.anyCut);
    return out;
}

// The dual of the mesh or of its parts, joined, as the repair leaves it.
PartitionedDual dualOfParts(const PolyMesh& primal, const DualOptions& options, DualReport& report,
                            const PartitionOptions& partition)
{
    const ThreadsForCells threads(primal.nCells());
    // The usual case, one region and no internal surfaces: no per-cell or per-face work (and
    // memory) beyond the dual's own.
    const bool oneRegion =
        !partition.regions || primal.cellZones.empty() ||
        (primal.cellZones.size() == 1 &&
         static_cast<label>(primal.cellZones[0].labels.size()) == primal.nCells());
    const Mask kept = partition.split ? Mask{} : selectKeptCells(primal, partition.keep, report);
    if (primal.faceZones.empty() && oneRegion && kept.empty())
    {
        PartitionedDual out;
        out.mesh = buildDualMesh(primal, options, report);
        if (partition.regions && primal.cellZones.size() == 1)
        {
            out.mesh.cellZones.push_back(
                zoneOfAllCells(primal.cellZones[0].name, out.mesh.nCells()));
        }
        return out;
    }
    Parts parts = partsOf(primal, partition);
    if (!kept.empty())
    {
        // A mesh without cellZones stays without: its one region has no name.
        if (primal.cellZones.empty()) parts.regionNames = {""};
        addKeptParts(kept, parts);
    }
    if (parts.partRegion.size() < 2)
        return dualOfOnePiece(primal, options, report, partition, parts);
    return dualOfSeveralParts(primal, options, report, partition, parts);
}

// How relaxPoints moves points: toward `relaxTo`'s limits, for at most maxSweeps sweeps.
struct RelaxRun
{
    const QualityLimits& relaxTo;
    int maxSweeps = 8;
    bool surfacePointsToo = true; // else the boundary's and faceZones' points stay
    bool regionMeshesToo = true;  // the regions' own meshes, where some of their cells fail
    bool keepFacesSound = false;  // no new face-tet failures or warped faces (relaxFailingCells)
    // The search takes the first better direction (fewer trials); where that leaves cells
    // failing, the points go back and the search that takes the best direction runs too, and
    // the one that leaves fewer failing is kept (seed 19's swept_8_s0: 2 cells left inverted
    // by the first, none by the best).
    bool bestWhereCellsStillFail = true;
    // The finished mesh's first look at the faces kept there, and the faces the moves changed
    // (relaxFailingCells), for the assessment after them (without bestWhereCellsStillFail).
    FaceWatch* watch = nullptr;
    // The quality stage's bound on shortening cells, for the finished mesh's (its cells).
    CellShrinkGuard* shrinkGuard = nullptr;
};

// What relaxPoints did: the points moved in the finished mesh and the regions' meshes, and,
// with bestWhereCellsStillFail, the finished mesh's cells assessed against `relaxTo` as it
// leaves them (the assessment that chose between the two searches, not made again).
struct RelaxedPoints
{
    RelaxReport moved;
    std::optional<CellQuality> finishedMesh;
};

// Relaxes the points of the cells that fail `run.relaxTo` on `mesh`, whose `keptCells` keep
// their points (the cells are the primal's); `after`, with bestWhereCellsStillFail, the cells
// as it leaves them.
RelaxReport relaxMesh(PolyMesh& mesh, const std::vector<label>& keptCells, const RelaxRun& run,
                      std::optional<CellQuality>& after)
{
    PointFreedoms freedom =
        run.surfacePointsToo ? pointFreedoms(mesh) : interiorPointFreedoms(mesh);
    for (label c : keptCells)
        for (label p : mesh.cellPoints()[c]) freedom.fix(p);
    std::vector<Vec3> start = run.bestWhereCellsStillFail ? mesh.points : std::vector<Vec3>{};
    const RelaxReport first = relaxFailingCells(
        mesh, freedom, run.relaxTo, run.maxSweeps, run.keepFacesSound, CompassStep::firstBetter,
        run.bestWhereCellsStillFail ? nullptr : run.watch, run.shrinkGuard);
    if (!run.bestWhereCellsStillFail) return first;
    after = assessCells(mesh, run.relaxTo);
    if (after->nBad == 0) return first;
    std::swap(mesh.points, start); // start: where the first search left them
    mesh.clearDerived();
    const RelaxReport best =
        relaxFailingCells(mesh, freedom, run.relaxTo, run.maxSweeps, run.keepFacesSound,
                          CompassStep::best, nullptr, run.shrinkGuard);
    CellQuality afterBest = assessCells(mesh, run.relaxTo);
    if (afterBest.nBad <= after->nBad)
    {
        after = std::move(afterBest);
        return best;
    }
    mesh.points = std::move(start);
    mesh.clearDerived();
    return first;
}

// The regions' own meshes (-regions split) given the finished mesh's points: where the repair
// or the quality stage moved points of the mesh, interface points within the interface too,
// the regions take the same moves, so their cells are the mesh's and the two sides of each
// interface still match.
void followFinishedMesh(PartitionedDual& out)
{
    for (std::size_t r = 0; r < out.regionMeshes.size(); ++r)
    {
        PolyMesh& region = out.regionMeshes[r];
        const std::vector<label>& meshPoint = out.regionMeshPoints[r];
        PD_ASSERT(static_cast<label>(meshPoint.size()) == region.nPoints());
        bool changed = false;
        for (label p = 0; p < region.nPoints(); ++p)
        {
            PD_ASSERT(meshPoint[p] >= 0 && meshPoint[p] < out.mesh.nPoints());
            const Vec3& x = out.mesh.points[meshPoint[p]];
            if (region.points[p] == x) continue;
            region.points[p] = x;
            changed = true;
        }
        if (changed) region.clearDerived();
    }
}

// Relaxes the points of the cells that fail `run.relaxTo` on the finished mesh (where the
// faces between regions are faces like any other) and, with regionMeshesToo, on each region's
// own mesh where some fail. The kept cells' points stay where they are (the cells are the
// primal's).
RelaxedPoints relaxPoints(PartitionedDual& out, const RelaxRun& run)
{
    RelaxedPoints relaxed;
    const auto add = [&](const RelaxReport& moved)
    {
        relaxed.moved.movedPoints += moved.movedPoints;
        relaxed.moved.movedSurfacePoints += moved.movedSurfacePoints;
    };
    RelaxReport finished = relaxMesh(out.mesh, out.keptCells, run, relaxed.finishedMesh);
    add(finished);
    relaxed.moved.moved = std::move(finished.moved);
    // The regions take the mesh's moves first: their own relaxation holds the interfaces'
    // points, which the mesh's may move within the interface (sliced_9_s3's mesh mended by
    // moving 77 boundary and interface points; one region left at 131 deg on its own).
    followFinishedMesh(out);
    // The regions' own meshes are those of -regions split, which ignores -keep: no kept cells
    // to hold there.
    PD_ASSERT(out.regionMeshes.empty() || out.keptCells.empty());
    PD_ASSERT(!run.regionMeshesToo || !run.shrinkGuard); // the guard knows the mesh's cells
    if (run.regionMeshesToo)
        for (PolyMesh& region : out.regionMeshes)
            if (assessCells(region, run.relaxTo).nBad > 0)
            {
                std::optional<CellQuality> regionAfter;
                add(relaxMesh(region, {}, run, regionAfter));
            }
    return relaxed;
}

// The meshes a run writes: the regions' own with -regions split (each its interfaces as
// patches), else the finished mesh. What the quality stage improves and reports.
std::vector<PolyMesh*> writtenMeshes(PartitionedDual& out)
{
    std::vector<PolyMesh*> meshes;
    if (out.regionMeshes.empty()) meshes.push_back(&out.mesh);
    for (PolyMesh& region : out.regionMeshes) meshes.push_back(&region);
    return meshes;
}

// The report's figures of the written meshes, anew: their failing cells together, their worst
// non-orthogonality and skewness.
void assessInto(const std::vector<PolyMesh*>& meshes, const QualityLimits& limits,
                DualReport& report)
{
    CellQuality all;
    for (const PolyMesh* mesh : meshes)
    {
        const CellQuality quality = assessCells(*mesh, limits);
        all.nBad += quality.nBad;
        all.maxNonOrthogonality = std::max(all.maxNonOrthogonality, quality.maxNonOrthogonality);
        all.maxSkewness = std::max(all.maxSkewness, quality.maxSkewness);
    }
    report.setFigures(all);
}

// The repair's final stage on the cells that still fail (the caller knows some do), then the
// report's figures of the mesh it leaves.
void relaxAndAssess(PartitionedDual& out, const QualityLimits& limits, DualReport& report)
{
    RelaxedPoints relaxed = relaxPoints(out, RelaxRun{.relaxTo = limits});
    report.relaxedPoints += relaxed.moved.movedPoints;
    report.relaxedSurfacePoints += relaxed.moved.movedSurfacePoints;
    PD_ASSERT(relaxed.finishedMesh.has_value());
    report.setFigures(*relaxed.finishedMesh);
}

// Whether the quality stage has a target: above 0 and below the repair's limit.
bool qualityTargetOn(const DualOptions& options)
{
    return options.qualityTarget > 0 && options.qualityTarget < options.limits.maxNonOrthogonality;
}

// checkMesh's average non-orthogonality (degrees): the arc cosine of the mean cosine over the
// internal faces, nearer the root mean square of the angles than their mean; of several
// meshes, over all their internal faces.
double averageNonOrthogonality(const std::vector<PolyMesh*>& meshes)
{
    double sumOfCosines = 0;
    label nFaces = 0;
    for (const PolyMesh* mesh : meshes)
    {
        const check::NonOrthogonalityReport figures = check::checkNonOrthogonality(*mesh);
        for (label f = 0; f < figures.nInternalFaces; ++f) sumOfCosines += figures.cosine[f];
        nFaces += figures.nInternalFaces;
    }
    if (nFaces == 0) return 0;
    return std::acos(std::clamp(sumOfCosines / static_cast<double>(nFaces), -1.0, 1.0)) * 180 /
           std::numbers::pi;
}

// Where the quality stage's bound on shortening cells starts (qualityRungs). Down to it the
// stage moves points whatever they do to the cells' lengths: faces above 60 deg cost a
// solver more (non-orthogonal correctors, bounded schemes, stability) than a Courant number a
// few per cent higher. Below it, a move must not shorten a cell by more than qualityShrink
// (CellShrinkGuard): bounded from the start, 7 of test/cad's 360 meshes ended above 60 where
// none did, fragments_5_s3 at 66.7 deg (-qualityShrink 0.02).
constexpr double firstQualityTarget = 60;

// The limits the quality stage works to: the target, and skewness scaled as the repair scales
// it (its limit worth the angle limit), not to the target: the search lets a face rise to the
// worst score around it, which would otherwise let skewness rise past its limit beside a face
// between the target and the limit.
QualityLimits qualityStageLimits(const DualOptions& options)
{
    QualityLimits target = options.limits;
    if (!qualityTargetOn(options)) return target;
    target.maxNonOrthogonality = options.qualityTarget;
    target.maxSkewness =
        options.limits.maxSkewness * options.qualityTarget / options.limits.maxNonOrthogonality;
    return target;
}

// The quality stage's orthogonalisation (orthogonalisePoints) of `mesh`, whose `keptCells` keep
// their points; the points it moved.
label orthogonaliseMesh(PolyMesh& mesh, const std::vector<label>& keptCells,
                        const QualityLimits& target, int sweeps)
{
    PointFreedoms freedom = pointFreedoms(mesh);
    for (label c : keptCells)
        for (label p : mesh.cellPoints()[c]) freedom.fix(p);
    // A point where two patches meet in one plane would be free in it, and its moves would
    // shift the patches' border: it stays, so that every patch keeps its faces' area.
    std::vector<label> patchOfPoint(mesh.nPoints(), NO_INDEX);
    for (label patch = 0; patch < static_cast<label>(mesh.patches.size()); ++patch)
        for (label f = mesh.patches[patch].start;
             f < mesh.patches[patch].start + mesh.patches[patch].size; ++f)
            for (label p : mesh.faces[f])
            {
                if (patchOfPoint[p] != NO_INDEX && patchOfPoint[p] != patch) freedom.fix(p);
                patchOfPoint[p] = patch;
            }
    return orthogonalisePoints(mesh, freedom, target, sweeps).movedPoints;
}

// Every point of the finished mesh that may move, moved toward orthogonal faces; with
// -regions split the regions' meshes follow it. The average before and after is that of the
// written meshes.
void orthogonalise(PartitionedDual& out, const std::vector<PolyMesh*>& written,
                   const DualOptions& options, DualReport& report)
{
    PD_PROFILE("orthogonalise");
    // Its moves judged as at a target of 60 at least: what it takes back is a face above the
    // larger of half the limit and its own angle (plus 3 deg), and at the default's 40 half
    // the limit took back the moves the average needs (the corpus's median 5.14 -> 5.82 deg).
    DualOptions judgedAt = options;
    if (qualityTargetOn(options))
        judgedAt.qualityTarget = std::max(options.qualityTarget, firstQualityTarget);
    const QualityLimits target = qualityStageLimits(judgedAt);
    report.averageNonOrthogonalityBeforeQuality = averageNonOrthogonality(written);
    report.orthogonalisedPoints =
        orthogonaliseMesh(out.mesh, out.keptCells, target, options.orthogonalSweeps);
    followFinishedMesh(out);
    report.averageNonOrthogonality = averageNonOrthogonality(written);
    if (report.orthogonalisedPoints > 0) assessInto(written, options.limits, report);
}

} // namespace

// The repair as it was measured on test/cad first (faces centres inserted, cells split, corner
// pieces; then the points of the cells that still fail relaxed). Where cells still fail, the
// dual as it comes with only its failing cells' points relaxed: the splits and corner pieces
// can leave more and worse cells than relaxation alone would (sliced_9_s3: 18 cells at up to 78
// deg, where relaxation alone mends all 13 failing cells of the dual). The result with fewer
// failing cells is kept. Where the topological repair did not lower the count of failing
// cells, relaxation alone goes first, and the repaired dual is relaxed only if that does not
// mend them all: relaxing both cost sliced_9_s3 twice the time. And where a repair round
// leaves more failing cells than the dual had as it came, the repair stops there and
// relaxation alone is tried before the rounds go on: sliced_9_s3's region went 13, 13, 65,
// 95, ... 106 failing cells over 7 rounds and a second region pass (60 % of its time), all
// thrown away; a NETGEN prism shell dualled whole goes 152, 152, 520, 124, 0, and relaxation
// alone cannot mend it.
namespace
{

// One attempt at the dual: `primal`'s by `options`, its report begun from `fresh` (the
// caller's before any attempt).
PartitionedDual attemptDual(const PolyMesh& primal, const DualOptions& options,
                            const PartitionOptions& partition, bool keepIgnored,
                            const DualReport& fresh, DualReport& report)
{
    report = fresh;
    PartitionedDual out = dualOfParts(primal, options, report, partition);
    out.keepIgnored = keepIgnored;
    return out;
}

// The dual as it comes, its failing cells' points relaxed (relaxationAlone when that mends
// them all).
struct RelaxedAsItComes
{
    PartitionedDual dual;
    DualReport report;
};

RelaxedAsItComes relaxedAsItComes(const PolyMesh& primal, const DualOptions& options,
                                  const PartitionOptions& partition, bool keepIgnored,
                                  const DualReport& fresh)
{
    DualOptions asItComes = options;
    asItComes.repair = false;
    RelaxedAsItComes plain;
    plain.dual = attemptDual(primal, asItComes, partition, keepIgnored, fresh, plain.report);
    PD_PROFILE("relax the dual as it comes");
    plain.report.badCellsBeforeRepair = assessCells(plain.dual.mesh, options.limits).nBad;
    // Not 0: a dual as it comes that passes is what the repair returns unchanged.
    relaxAndAssess(plain.dual, options.limits, plain.report);
    plain.report.relaxationAlone = true;
    return plain;
}

PartitionedDual validPartitionedDual(const PolyMesh& primal, const DualOptions& options,
                                     DualReport& report, const PartitionOptions& partition)
{
    const DualReport fresh = report;
    DualReport shapes;
    const bool keepIgnored = partition.split && partition.keep.any() &&
                             !selectKeptCells(primal, partition.keep, shapes).empty();
    DualOptions firstTry = options;
    firstTry.stopWhenRepairDiverges = options.repair && options.relax;
    PartitionedDual out = attemptDual(primal, firstTry, partition, keepIgnored, fresh, report);
    if (!options.repair || !options.relax || report.badCellsAfterRepair == 0) return out;
    std::optional<RelaxedAsItComes> plain;
    const auto relaxPlain = [&]
    {
        if (!plain) plain = relaxedAsItComes(primal, options, partition, keepIgnored, fresh);
        return plain->report.badCellsAfterRepair;
    };
    const auto takePlain = [&]
    {
        report = std::move(plain->report);
        return std::move(plain->dual);
    };
    if (report.repairDiverged)
    {
        if (relaxPlain() == 0)
        {
            plain->report.repairDiverged = true;
            return takePlain();
        }
        out = attemptDual(primal, options, partition, keepIgnored, fresh, report);
        if (report.badCellsAfterRepair == 0) return out;
    }
    const auto relaxRepaired = [&]
    {
        PD_PROFILE("relax failing cells");
        relaxAndAssess(out, options.limits, report);
    };
    const bool repairDidNotHelp = report.badCellsAfterRepair >= report.badCellsBeforeRepair;
    if (!repairDidNotHelp)
    {
        relaxRepaired();
        if (report.badCellsAfterRepair == 0) return out;
    }
    relaxPlain();
    if (repairDidNotHelp && plain->report.badCellsAfterRepair > 0) relaxRepaired();
    if (plain->report.badCellsAfterRepair >= report.badCellsAfterRepair) return out;
    return takePlain();
}

} // namespace

namespace
{

// The primal point nearest each failing dual cell's centre (the point whose dual cell it is, or
// a piece of it: the pieces lie round their point), the kept cells' aside; empty where there
// are too many to search point by point (a last resort for a few cells).
std::vector<label> pointsOfFailingCells(const PolyMesh& primal, const PartitionedDual& dual,
                                        const QualityLimits& limits)
{
    const CellQuality quality = assessCells(dual.mesh, limits);
    Mask kept(dual.mesh.nCells(), 0);
    for (label c : dual.keptCells) kept[c] = 1;
    std::vector<label> failing;
    for (label c = 0; c < dual.mesh.nCells(); ++c)
        if (quality.bad[c] && !kept[c]) failing.push_back(c);
    constexpr double maxWork = 2e8; // point distances
    if (failing.empty() ||
        static_cast<double>(failing.size()) * static_cast<double>(primal.nPoints()) > maxWork)
        return {};
    std::vector<label> points;
    for (label c : failing)
    {
        const Vec3& x = dual.mesh.cellCentres()[c];
        label nearest = 0;
        double best = 1e300;
        for (label p = 0; p < primal.nPoints(); ++p)
            if (const double d = magSqr(primal.points[p] - x); d < best) best = d, nearest = p;
        points.push_back(nearest);
    }
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
    return points;
}

// `candidate` (its report `candidateReport`) into `out` and `report`, with `note` and the two
// counts, if it leaves fewer failing cells; true if it did.
bool takeIfFewerFail(PartitionedDual& candidate, DualReport& candidateReport, PartitionedDual& out,
                     DualReport& report, const std::string& note)
{
    if (!(candidateReport.badCellsAfterRepair < report.badCellsAfterRepair)) return false;
    const std::string counts = ": " + std::to_string(report.badCellsAfterRepair) +
                               " cells failing before, " +
                               std::to_string(candidateReport.badCellsAfterRepair) + " so";
    out = std::move(candidate);
    report = std::move(candidateReport);
    out.notes.push_back(note + counts);
    return true;
}

// The last resort (buildPartitionedDual): the primal cells round the failing cells' points
// kept as they are, in up to three attempts, each growing them round the points of the cells its
// predecessor left failing; the dual with the fewest failing taken into `out`.
void keepPrimalCellsWhereTheDualFails(const PolyMesh& primal, const DualOptions& options,
                                      PartitionOptions chosen, const DualReport& fresh,
                                      PartitionedDual& out, DualReport& report)
{
    PartitionedDual last;
    const PartitionedDual* latest = &out;
    Mask keptAround(primal.nPoints(), 0);
    for (int attempt = 0; attempt < 3 && report.badCellsAfterRepair > 0; ++attempt)
    {
        const std::vector<label> points = pointsOfFailingCells(primal, *latest, options.limits);
        chosen.keep.cells.resize(primal.nCells(), 0);
        label added = 0;
        for (label p : points)
            for (label c : primal.pointCells()[p])
                if (!chosen.keep.cells[c]) chosen.keep.cells[c] = 1, ++added;
        if (added == 0) break;
        for (label p : points) keptAround[p] = 1;
        const label around =
            static_cast<label>(std::count(keptAround.begin(), keptAround.end(), 1));
        DualReport other = fresh;
        other.keptAroundPoints = around;
        last = validPartitionedDual(primal, options, other, chosen);
        latest = &last;
        if (takeIfFewerFail(last, other, out, report,
                            "the primal cells round " + std::to_string(around) +
                                " points of failing cells kept as they are"))
            latest = &out;
    }
}

} // namespace

// The dual with the prism layers' pyramids kept (selectKeptCells), and where cells still fail
// the dual with them dualled with the core: the one with fewer failing cells. Neither choice
// serves every mesh: on NETGEN's layers round a cylinder through a box keeping them mended 7
// of 22 meshes, round a sphere cut by the box's face it broke 2 of 4. Where cells fail still,
// the last resort: the primal cells round the points of the failing cells are kept as they are
// (valid where the input is), in up to three attempts, each growing them round the points of
// the cells its predecessor left failing, the dual with the fewest failing taken (NETGEN's
// layers over a cube-shaped hole, the layer's thin tets dualled: 8 and 3 cells failing at two
// sizes; none with the cells round 6 and 5 points kept, the second at the second attempt).
PartitionedDual buildValidPartitionedDual(const PolyMesh& primal, const DualOptions& options,
                                          DualReport& report, const PartitionOptions& partition)
{
    const DualReport fresh = report;
    PartitionedDual out = validPartitionedDual(primal, options, report, partition);
    PartitionOptions chosen = partition;
    const label layerPyramids = partition.keep.pyramids ? 0 : report.keptPyramids;
    if (report.badCellsAfterRepair > 0 && layerPyramids > 0 && options.repair)
    {
        PartitionOptions dualled = partition;
        dualled.keep.layerPyramids = false;
        DualReport other = fresh;
        PartitionedDual alternative = validPartitionedDual(primal, options, other, dualled);
        if (takeIfFewerFail(alternative, other, out, report,
                            "the " + std::to_string(layerPyramids) +
                                " pyramids on the kept prisms' quads dualled with the core"))
            chosen = dualled;
    }
    if (options.repair && !partition.split && partition.keep.any())
        keepPrimalCellsWhereTheDualFails(primal, options, chosen, fresh, out, report);
    return out;
}

namespace
{

// The labels in either of two ascending lists, ascending.
std::vector<label> unionOf(const std::vector<label>& a, const std::vector<label>& b)
{
    std::vector<label> both;
    std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
    return both;
}

// What the quality stage's passes share: the dual they move, the meshes written (the finished
// one, or the regions' that follow it), the report they bring up to date, and the bound on how
// much the passes below firstQualityTarget may shorten a cell, over all of them (the cells'
// lengths as the first of them found them; none with -qualityShrink 1).
struct QualityStage
{
    PartitionedDual& out;
    const std::vector<PolyMesh*>& written;
    DualReport& report;
    CellShrinkGuard* shrinkGuard;
};

// One pass of the quality stage toward its target: the points of the cells with a face above
// it moved, those inside the volume only, or with surfacePointsToo the boundary's and the
// interfaces' as well, within their surfaces (pointFreedoms; a move that folds a surface face
// is refused, so the boundary and the volume stay exact). The report's figures made those of
// the mesh as the pass leaves it, where it or an earlier pass (movedBefore) moved points; else
// the repair's stand. The points moved (ascending; the finished mesh's).
std::vector<label> passTowardTarget(QualityStage& stage, const DualOptions& options,
                                    bool surfacePointsToo, bool movedBefore)
{
    DualReport& report = stage.report;
    const QualityLimits target = qualityStageLimits(options);
    // The faces that may be the worst after the pass: those above its margin (10 below the
    // target), and for skewness those whose bound is above three quarters of the mesh's worst
    // or of the target's, the lower. The pass lowers the faces above the target and lifts
    // none above it.
    FaceWatch watch(options.limits, options.qualityTarget - 10,
                    0.75 * std::min(report.maxSkewness, target.maxSkewness));
    const RelaxRun run{.relaxTo = target,
                       .maxSweeps = options.qualitySweeps,
                       .surfacePointsToo = surfacePointsToo,
                       .regionMeshesToo = false,
                       .keepFacesSound = true,
                       .bestWhereCellsStillFail = false,
                       .watch = stage.out.regionMeshes.empty() ? &watch : nullptr,
                       .shrinkGuard = options.qualityTarget < firstQualityTarget ? stage.shrinkGuard
                                                                                 : nullptr};
    RelaxReport moved = relaxPoints(stage.out, run).moved;
    report.qualityMovedSurfacePoints += moved.movedSurfacePoints;
    if (moved.moved.empty() && !movedBefore) return {};
    const std::optional<CellQuality> after =
        run.watch ? assessAfterMoves(stage.out.mesh, watch) : std::nullopt;
    if (after)
        report.setFigures(*after);
    else
        assessInto(stage.written, options.limits, report);
    return std::move(moved.moved);
}

// The pass of the quality stage that moves the surfaces' points too (passTowardTarget). With
// -regions split the regions see the interfaces' faces, which the pass judges as faces between
// two cells, as boundary faces of each side: where their figures come out worse for it (a
// worse face, or a cell failing the limits), the pass is taken back. The points moved.
std::vector<label> passOnSurfacesToo(QualityStage& stage, const DualOptions& options,
                                     bool movedBefore)
{
    PartitionedDual& out = stage.out;
    DualReport& report = stage.report;
    const bool split = !out.regionMeshes.empty();
    const std::vector<Vec3> before = split ? out.mesh.points : std::vector<Vec3>{};
    const label badBefore = report.badCellsAfterRepair;
    const double maxNonOrthogonalityBefore = report.maxNonOrthogonality;
    const double maxSkewnessBefore = report.maxSkewness;
    const label surfacePointsBefore = report.qualityMovedSurfacePoints;
    // What the points inside alone left, for the summary: before the first surface pass that
    // moves any (a higher rung's may have moved some already).
    if (surfacePointsBefore == 0) report.maxNonOrthogonalityInsideOnly = maxNonOrthogonalityBefore;
    std::vector<label> moved = passTowardTarget(stage, options, true, movedBefore);
    if (!split || (report.badCellsAfterRepair <= badBefore &&
                   report.maxNonOrthogonality <= maxNonOrthogonalityBefore &&
                   report.maxSkewness <= maxSkewnessBefore))
        return moved;
    out.mesh.points = before;
    out.mesh.clearDerived();
    followFinishedMesh(out);
    report.badCellsAfterRepair = badBefore;
    report.maxNonOrthogonality = maxNonOrthogonalityBefore;
    report.maxSkewness = maxSkewnessBefore;
    report.qualityMovedSurfacePoints = surfacePointsBefore;
    return {};
}

// The targets the quality stage aims at in turn, ending at the target: 65 (halfway from the
// repair's limit), firstQualityTarget, then every qualityRungStep degrees (40: 65, 60, 50, 40;
// 35: 65, 60, 50, 40, 35). The search never lifts the worst face round a point, so a rung's worst
// face ends no higher than the rung before left it. Aimed at a low target from the start, the
// search trades the faces above it among themselves and may leave the worst higher: seed 23's
// fillet_chamfer_2_s0 was at 58.98 deg at a target of 60 and 64.05 at 40 before the pass to 60
// came first. Aimed at 40 from 60, it crept along the cells' bound: the cylinder's slab of 91k
// cells took 6.1 s to 56.3 deg, by 50 it takes 1.4 s to 56.0, and seed 17's corpus had 16 meshes
// above 50 deg, 7 so (its other figures the same). Rungs of 5 deg below 60 were as good, for
// twice the passes (the 2.2M-tet cube's stage 0.32 s against 0.18). The rung at 65 takes the
// tutorial's poly65k slab, whose dual comes from the repair at 70 deg, to 65.41 in 3.7 s, where
// aimed at 60 it reached 66.15 in 8.6 s.
constexpr double qualityRungStep = 10;
constexpr double topQualityRung = 65;
std::vector<double> qualityRungs(double target)
{
    std::vector<double> rungs;
    for (double rung : {topQualityRung, firstQualityTarget})
        if (rung > target) rungs.push_back(rung);
    for (double rung = firstQualityTarget - qualityRungStep; rung > target; rung -= qualityRungStep)
        rungs.push_back(rung);
    rungs.push_back(target);
    return rungs;
}

// The quality stage's passes, one rung at a time (qualityRungs): at each, the points inside the
// volume, then, where they leave a face above it, the boundary's and the interfaces' too, within
// their surfaces; the first rung missed ends the stage, and the searches below it would polish
// the faces beside the worst for several times the time (test-work's hex-layer sphere, which
// stays above 60: 3 s more). Where the points inside leave a face above 60, the surfaces' move
// too: left to the bounded passes, the hex-layer sphere ended at 66.90 deg against 66.49, in
// 10.0 s against 4.2. The points moved (ascending; those of the finished mesh).
std::vector<label> downTheRungs(QualityStage& stage, const DualOptions& options)
{
    std::vector<label> moved;
    for (double rung : qualityRungs(options.qualityTarget))
    {
        if (!(stage.report.maxNonOrthogonality > rung)) continue;
        DualOptions at = options;
        at.qualityTarget = rung;
        moved = unionOf(moved, passTowardTarget(stage, at, false, !moved.empty()));
        if (stage.report.maxNonOrthogonality > rung)
            moved = unionOf(moved, passOnSurfacesToo(stage, at, !moved.empty()));
        if (stage.report.maxNonOrthogonality > rung) break;
    }
    return moved;
}

} // namespace

// The quality stage, on a valid dual. With orthogonalSweeps, first every point that may move,
// toward orthogonal faces (orthogonalise): surface points too, within their plane or line,
// which pointFreedoms gives only where the surface faces through the point lie in it, so a
// boundary face's centre that leaves its primal triangle stays on the primal's flat surface.
// Then the points of the cells with a face above the target, moved as the repair's relaxation
// moves them (relaxFailingCells, which never lifts a face above the worst it found nor turns a
// pyramid), with the target as its limit, one rung at a time (downTheRungs: 65, 60, then 10 deg
// at a time), below 60 shortening no cell through any direction by more than qualityShrink
// (CellShrinkGuard). Valid cells stay valid. Only the points inside the volume move, unless they
// leave a face above the target: then the boundary's and the interfaces' too, within their surfaces
// (passTowardTarget). With -regions split the stage moves the finished mesh and the regions'
// meshes, which are what is written, follow it (followFinishedMesh); the report's figures are
// then theirs: the worst over the regions, the average over all their internal faces.
void improveQuality(PartitionedDual& out, const DualOptions& options, DualReport& report)
{
    const std::vector<PolyMesh*> written = writtenMeshes(out);
    if (!out.regionMeshes.empty()) assessInto(written, options.limits, report);
    report.maxNonOrthogonalityBeforeQuality = report.maxNonOrthogonality;
    report.maxSkewnessBeforeQuality = report.maxSkewness;
    // Validity first: on a dual whose cells still fail, the faces above the limit would
    // dominate the search (a NETGEN prism shell dualled whole went from 147 to 174 deg).
    if (report.badCellsAfterRepair > 0 || !options.relax) return;
    if (options.orthogonalSweeps > 0) orthogonalise(out, written, options, report);
    if (options.qualitySweeps < 1 || !qualityTargetOn(options) ||
        !(report.maxNonOrthogonality > options.qualityTarget))
        return;
    PD_PROFILE("quality");
    std::optional<CellShrinkGuard> guard;
    if (options.qualityShrink < 1) guard.emplace(out.mesh.nCells(), options.qualityShrink);
    QualityStage stage{out, written, report, guard ? &*guard : nullptr};
    const std::vector<label> moved = downTheRungs(stage, options);
    report.qualityTargetMissed = report.maxNonOrthogonality > options.qualityTarget;
    // Both moved the finished mesh's points (the regions' follow it).
    report.qualityMovedPoints = static_cast<label>(moved.size());
    if (!moved.empty() && options.orthogonalSweeps > 0)
        report.averageNonOrthogonality = averageNonOrthogonality(written);
}

PartitionedDual buildPartitionedDual(const PolyMesh& primal, const DualOptions& options,
                                     DualReport& report, const PartitionOptions& partition)
{
    PartitionedDual out = buildValidPartitionedDual(primal, options, report, partition);
    improveQuality(out, options, report);
    return out;
}

} // namespace pd
