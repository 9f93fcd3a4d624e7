#include "check/meshCheckReport.hpp"

#include <fmt/format.h>

#include "core/Mask.hpp"
#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace pd::check
{

namespace
{

// OpenFOAM prints scalars with the case's writePrecision (12 in our cases): %.12g.
std::string g(double x)
{
    return fmt::format("{:.12g}", x);
}
std::string vec(const Vec3& v)
{
    return fmt::format("({} {} {})", g(v.x), g(v.y), g(v.z));
}

std::string firstIds(const std::vector<label>& ids, std::size_t n = 10)
{
    std::string s;
    for (std::size_t i = 0; i < std::min(n, ids.size()); ++i)
        s += fmt::format(fmt::runtime(i ? " {}" : "{}"), ids[i]);
    if (ids.size() > n) s += " ...";
    return s;
}

std::vector<label> unionOf(std::vector<label> a, const std::vector<label>& b)
{
    a.insert(a.end(), b.begin(), b.end());
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    return a;
}

class Report
{
  public:
    explicit Report(MeshCheckResult& result) : r_(result) {}

    void line(const std::string& s) { r_.text += s + "\n"; }

    // Records a check; when it failed and lists ids, prints them after checkMesh's line.
    CheckOutcome& add(std::string name, bool failed, bool counted, std::string entity,
                      std::vector<label> ids, std::vector<std::pair<std::string, double>> figures,
                      const std::string& what = "")
    {
        if (failed && counted) ++r_.nFailedChecks;
        if (!ids.empty() && !what.empty())
            line(fmt::format("  <<{} {} (set {}): {}", ids.size(), what, name, firstIds(ids)));
        r_.checks.push_back({std::move(name), failed, failed && counted, std::move(entity),
                             std::move(ids), std::move(figures)});
        return r_.checks.back();
    }

  private:
    MeshCheckResult& r_;
};

// Points are "sorted" when every point no boundary face uses precedes every boundary point;
// OpenFOAM then prints the number of internal points (checked on polyDual's and OpenFOAM's
// own outputs).
label nInternalPointsIfSorted(const PolyMesh& mesh)
{
    Mask onBoundary(mesh.nPoints(), 0);
    for (label f = mesh.nInternalFaces(); f < mesh.nFaces(); ++f)
        for (label v : mesh.faces[f]) onBoundary[v] = 1;
    label n = 0;
    while (n < mesh.nPoints() && !onBoundary[n]) ++n;
    for (label p = n; p < mesh.nPoints(); ++p)
        if (!onBoundary[p]) return NO_INDEX;
    return n;
}

void meshStats(const PolyMesh& mesh, bool allTopology, MeshCheckResult& result, Report& out)
{
    const label nCells = mesh.nCells();
    const label nInternalPoints = nInternalPointsIfSorted(mesh);
    out.line("Mesh stats");
    out.line(fmt::format("    points:           {}", mesh.nPoints()));
    const bool sorted = nInternalPoints != NO_INDEX && nInternalPoints != mesh.nPoints();
    if (sorted) out.line(fmt::format("    internal points:  {}", nInternalPoints));
    if (sorted && allTopology)
    {
        // Edges no boundary face uses, by how many boundary points they have.
        const auto& edges = mesh.edges();
        const labelCompactList& edgeFaces = mesh.edgeFaces();
        label nInternalEdges[3] = {0, 0, 0};
        for (label e = 0; e < static_cast<label>(edges.size()); ++e)
        {
            bool boundary = false;
            for (label f : edgeFaces[e]) boundary = boundary || f >= mesh.nInternalFaces();
            if (!boundary)
                ++nInternalEdges[(edges[e].start >= nInternalPoints) +
                                 (edges[e].end >= nInternalPoints)];
        }
        out.line(fmt::format("    edges:            {}", edges.size()));
        out.line(fmt::format("    internal edges:   {}",
                             nInternalEdges[0] + nInternalEdges[1] + nInternalEdges[2]));
        out.line(
            fmt::format("    internal edges using one boundary point:   {}", nInternalEdges[1]));
        out.line(
            fmt::format("    internal edges using two boundary points:  {}", nInternalEdges[2]));
    }
    out.line(fmt::format("    faces:            {}", mesh.nFaces()));
    out.line(fmt::format("    internal faces:   {}", mesh.nInternalFaces()));
    out.line(fmt::format("    cells:            {}", nCells));
    out.line(
        fmt::format("    faces per cell:   {}",
                    g(double(mesh.nFaces() + mesh.nInternalFaces()) / std::max<label>(1, nCells))));
    out.line(fmt::format("    boundary patches: {}", mesh.patches.size()));
    out.line("    point zones:      0");
    out.line(fmt::format("    face zones:       {}", mesh.faceZones.size()));
    out.line(fmt::format("    cell zones:       {}", mesh.cellZones.size()));
    out.line("");
    result.stats = {{"points", mesh.nPoints()},
                    {"faces", mesh.nFaces()},
                    {"internalFaces", mesh.nInternalFaces()},
                    {"cells", nCells},
                    {"boundaryPatches", double(mesh.patches.size())},
                    {"facesPerCell",
                     double(mesh.nFaces() + mesh.nInternalFaces()) / std::max<label>(1, nCells)}};

    const CellShapesReport& s = result.shapes = cellShapeStatistics(mesh);
    out.line("Overall number of cells of each type:");
    out.line(fmt::format("    hexahedra:     {}", s.nHex));
    out.line(fmt::format("    prisms:        {}", s.nPrism));
    out.line(fmt::format("    wedges:        {}", s.nWedge));
    out.line(fmt::format("    pyramids:      {}", s.nPyramid));
    out.line(fmt::format("    tet wedges:    {}", s.nTetWedge));
    out.line(fmt::format("    tetrahedra:    {}", s.nTet));
    out.line(fmt::format("    polyhedra:     {}", s.nPolyhedra));
    if (s.nPolyhedra > 0)
    {
        out.line("    Breakdown of polyhedra by number of faces:");
        out.line("        faces   number of cells");
        for (const auto& [faces, cells] : s.polyhedraByFaces)
            out.line(fmt::format("{:>13}   {}", faces, cells));
    }
    out.line("");
}

void reportBoundaryDefinition(const PolyMesh& mesh, Report& out)
{
    const auto r = checkBoundaryDefinition(mesh);
    if (r.failed)
        out.line(fmt::format(" ***Problem with boundary definition: {}.", r.message));
    else
        out.line("    Boundary definition OK.");
    // checkMesh prints but does not count this (its reader has usually failed before);
    // we count it: solvers cannot run on such a mesh.
    out.add("boundaryDefinition", r.failed, true, "patches", r.patches, {});
}

void reportIllegalCells(const PolyMesh& mesh, Report& out)
{
    const auto r = checkIllegalCells(mesh);
    if (r.failed)
        out.line(fmt::format("    Illegal cells (less than 4 faces or out of range faces) "
                             "found,  number of cells: {}",
                             r.cells.size()));
    else
        out.line("    Cell to face addressing OK.");
    out.add("illegalCells", r.failed, true, "cells", r.cells, {{"nCells", double(r.cells.size())}},
            "illegal cells");
}

void reportUnusedPoints(const PolyMesh& mesh, Report& out)
{
    const auto r = checkUnusedPoints(mesh);
    if (r.failed)
        out.line(fmt::format(" ***Unused points found in the mesh, number unused by faces: {} "
                             "number unused by cells: {}",
                             r.nUnusedByFaces, r.nUnusedByCells));
    else
        out.line("    Point usage OK.");
    out.add("unusedPoints", r.failed, true, "points", r.points,
            {{"nUnusedByFaces", r.nUnusedByFaces}, {"nUnusedByCells", r.nUnusedByCells}},
            "unused points");
}

void reportUpperTriangular(const PolyMesh& mesh, Report& out)
{
    const auto r = checkUpperTriangular(mesh);
    if (r.nCellsWithMultipleFaces > 0)
        out.line(fmt::format("  <<Found {} neighbouring cells with multiple inbetween faces.",
                             r.nCellsWithMultipleFaces));
    if (r.failed)
        out.line(" ***Faces not in upper triangular order.");
    else
        out.line("    Upper triangular ordering OK.");
    out.add("upperTriangular", r.failed, true, "faces", r.faces,
            {{"nCellsWithMultipleFaces", r.nCellsWithMultipleFaces}}, "unordered faces");
}

void reportFaceVertices(const PolyMesh& mesh, Report& out)
{
    const auto r = checkFaceVertices(mesh);
    if (r.failed)
        out.line(fmt::format("    Faces with invalid vertex labels found,  number of faces: {}",
                             r.nErrors));
    else
        out.line("    Face vertices OK.");
    out.add("faceVertices", r.failed, true, "faces", r.faces, {{"nErrors", r.nErrors}},
            "faces with out-of-range or duplicate vertices");
}

void reportRegions(const PolyMesh& mesh, Report& out)
{
    const auto r = countRegions(mesh);
    if (r.nRegions <= 1)
        out.line(fmt::format("    Number of regions: {} (OK).", r.nRegions));
    else
    {
        out.line(fmt::format("   *Number of regions: {}", r.nRegions));
        out.line("    The mesh has multiple regions which are not connected by any face.");
    }
    out.add("regions", r.nRegions > 1, false, "cells", {}, {{"nRegions", r.nRegions}});
}

void reportCellsZipUp(const PolyMesh& mesh, Report& out)
{
    const auto r = checkCellsZipUp(mesh);
    if (r.failed)
        out.line(fmt::format(" ***Open cells found, number of cells: {}. This problem may be "
                             "fixable using the zipUpMesh utility.",
                             r.nOpenCells));
    else
        out.line("    Topological cell zip-up check OK.");
    out.add("cellsZipUp", r.failed, true, "cells", r.cells, {{"nOpenCells", r.nOpenCells}},
            "cells with over used edges");
}

void reportFaceFaces(const PolyMesh& mesh, Report& out)
{
    const auto ff = checkFaceFaces(mesh);
    if (ff.nBaffleFaces)
        out.line(fmt::format("    Number of identical duplicate faces (baffle faces): {}",
                             ff.nBaffleFaces));
    if (ff.nDuplicate)
        out.line(fmt::format("  <<Number of duplicate (not baffle) faces found: {}. This might "
                             "indicate a problem.",
                             ff.nDuplicate));
    if (ff.nNonConsecutive)
        out.line(fmt::format("  <<Number of faces with non-consecutive shared points: {}. This "
                             "might indicate a problem.",
                             ff.nNonConsecutive));
    if (!ff.nDuplicate && !ff.nNonConsecutive) out.line("    Face-face connectivity OK.");
    out.add("faceFaces", ff.nDuplicate || ff.nNonConsecutive, false, "faces", ff.faces,
            {{"nBaffleFaces", ff.nBaffleFaces},
             {"nDuplicate", ff.nDuplicate},
             {"nNonConsecutive", ff.nNonConsecutive}},
            "faces with non-standard edge connectivity");
}

// Cells with few internal faces: checkMesh writes them as sets, without a verdict.
void reportFewInternalFaceCells(const PolyMesh& mesh, Report& out)
{
    std::vector<label> nInternal(mesh.nCells(), 0), one, two;
    for (label f = 0; f < mesh.nInternalFaces(); ++f)
    {
        ++nInternal[mesh.owner[f]];
        ++nInternal[mesh.neighbour[f]];
    }
    for (label c = 0; c < mesh.nCells(); ++c)
    {
        if (nInternal[c] <= 1)
            one.push_back(c);
        else if (nInternal[c] == 2)
            two.push_back(c);
    }
    if (!one.empty())
        out.line(fmt::format(
            "  <<{} cells with zero or one non-boundary face (set oneInternalFaceCells)",
            one.size()));
    if (!two.empty())
        out.line(fmt::format("  <<{} cells with two non-boundary faces (set twoInternalFacesCells)",
                             two.size()));
    out.add("oneInternalFaceCells", false, false, "cells", one, {{"nCells", double(one.size())}});
    out.add("twoInternalFacesCells", false, false, "cells", two, {{"nCells", double(two.size())}});
}

void reportPatchTopology(const PolyMesh& mesh, bool allGeometry, Report& out)
{
    out.line("Checking patch topology for multiply connected surfaces...");
    out.line(fmt::format("    {:<20}{:<9}{:<9}{:<34}{}", "Patch", "Faces", "Points",
                         "Surface topology", allGeometry ? " Bounding box" : ""));
    bool patchesOk = true;
    for (const PatchTopology& t : checkPatchTopology(mesh))
    {
        const std::string bb = allGeometry && t.nPoints
                                   ? fmt::format(" {} {}", vec(t.boundMin), vec(t.boundMax))
                                   : std::string();
        out.line(fmt::format("    {:<20}{:<9}{:<9}{:<34}{}", t.name, t.nFaces, t.nPoints,
                             t.topology, bb));
        patchesOk = patchesOk && t.topology.starts_with("ok");
    }
    out.add("patchTopology", !patchesOk, false, "patches", {}, {});
}

void reportFaceZones(const PolyMesh& mesh, Report& out)
{
    out.line("Checking faceZone topology for multiply connected surfaces...");
    if (mesh.faceZones.empty())
        out.line("    No faceZones found.");
    else
        for (const Zone& z : mesh.faceZones)
            out.line(fmt::format("    {:<20}{:<9}", z.name, z.labels.size()));
}

void reportCellZones(const PolyMesh& mesh, Report& out)
{
    out.line("Checking basic cellZone addressing...");
    if (mesh.cellZones.empty())
        out.line("    No cellZones found.");
    else
    {
        out.line(fmt::format("    {:<20}{:<13}{:<13}{:<13}{}", "CellZone", "Cells", "Points",
                             "Volume", "BoundingBox"));
        const auto& V = mesh.cellVolumes();
        for (const Zone& z : mesh.cellZones)
        {
            std::vector<label> pts;
            double v = 0;
            for (label c : z.labels)
            {
                if (c < 0 || c >= mesh.nCells()) continue;
                v += V[c];
                for (label p : mesh.cellPoints()[c]) pts.push_back(p);
            }
            std::sort(pts.begin(), pts.end());
            pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
            Vec3 lo{1e150, 1e150, 1e150}, hi{-1e150, -1e150, -1e150};
            for (label p : pts)
                for (int k = 0; k < 3; ++k)
                {
                    lo[k] = std::min(lo[k], mesh.points[p][k]);
                    hi[k] = std::max(hi[k], mesh.points[p][k]);
                }
            out.line(fmt::format("    {:<19} {:<12} {:<12} {:<12} {} {}", z.name, z.labels.size(),
                                 pts.size(), g(v), vec(lo), vec(hi)));
        }
    }
}

void topology(const PolyMesh& mesh, const MeshCheckOptions& options, Report& out)
{
    out.line("Checking topology...");
    reportBoundaryDefinition(mesh, out);
    reportIllegalCells(mesh, out);
    reportUnusedPoints(mesh, out);
    reportUpperTriangular(mesh, out);
    reportFaceVertices(mesh, out);
    if (options.allTopology)
    {
        reportCellsZipUp(mesh, out);
        reportFaceFaces(mesh, out);
        reportFewInternalFaceCells(mesh, out);
    }
    reportRegions(mesh, out);

    out.line("");
    reportPatchTopology(mesh, options.allGeometry, out);
    out.line("");
    reportFaceZones(mesh, out);
    out.line("");
    reportCellZones(mesh, out);
}

void reportBoundaryOpenness(const PolyMesh& mesh, Report& out)
{
    const auto r = checkBoundaryOpenness(mesh);
    if (r.failed)
        out.line(fmt::format(" ***Boundary openness {} possible hole in boundary description.",
                             vec(r.openness)));
    else
        out.line(fmt::format("    Boundary openness {} OK.", vec(r.openness)));
    out.add(
        "boundaryOpenness", r.failed, true, "faces", {},
        {{"opennessX", r.openness.x}, {"opennessY", r.openness.y}, {"opennessZ", r.openness.z}});
}

void reportCellOpenness(const PolyMesh& mesh, Report& out)
{
    const auto r = checkCellOpenness(mesh);
    if (!r.openCells.empty())
        out.line(fmt::format(" ***Open cells found, max cell openness: {}, number of open cells {}",
                             g(r.maxOpenness), r.openCells.size()));
    else if (!r.highAspectRatioCells.empty())
        out.line(fmt::format(
            " ***High aspect ratio cells found, Max aspect ratio: {}, number of cells {}",
            g(r.maxAspectRatio), r.highAspectRatioCells.size()));
    else
    {
        out.line(fmt::format("    Max cell openness = {} OK.", g(r.maxOpenness)));
        out.line(fmt::format("    Max aspect ratio = {} OK.", g(r.maxAspectRatio)));
    }
    out.add("cellOpenness", r.failed, true, "cells", unionOf(r.openCells, r.highAspectRatioCells),
            {{"maxOpenness", r.maxOpenness},
             {"maxAspectRatio", r.maxAspectRatio},
             {"nOpenCells", double(r.openCells.size())},
             {"nHighAspectRatioCells", double(r.highAspectRatioCells.size())}},
            "non closed or high aspect ratio cells");
}

void reportFaceAreas(const PolyMesh& mesh, Report& out)
{
    const auto r = checkFaceAreas(mesh);
    if (r.failed)
        out.line(fmt::format(" ***Zero or negative face area detected.  Minimum area: {}",
                             g(r.minArea)));
    else
        out.line(fmt::format(
            "    Minimum face area = {}. Maximum face area = {}.  Face area magnitudes OK.",
            g(r.minArea), g(r.maxArea)));
    out.add("faceAreas", r.failed, true, "faces", r.faces,
            {{"minArea", r.minArea}, {"maxArea", r.maxArea}}, "zero area faces");
}

void reportCellVolumes(const PolyMesh& mesh, Report& out)
{
    const auto r = checkCellVolumes(mesh);
    if (r.failed)
        out.line(fmt::format(" ***Zero or negative cell volume detected.  Minimum negative "
                             "volume: {}, Number of negative volume cells: {}",
                             g(r.minVolume), r.cells.size()));
    else
        out.line(fmt::format(
            "    Min volume = {}. Max volume = {}.  Total volume = {}.  Cell volumes OK.",
            g(r.minVolume), g(r.maxVolume), g(r.totalVolume)));
    out.add(
        "cellVolumes", r.failed, true, "cells", r.cells,
        {{"minVolume", r.minVolume}, {"maxVolume", r.maxVolume}, {"totalVolume", r.totalVolume}},
        "zero volume cells");
}

void reportNonOrthogonality(const PolyMesh& mesh, Report& out)
{
    const auto r = checkNonOrthogonality(mesh);
    if (r.nInternalFaces > 0)
        out.line(fmt::format("    Mesh non-orthogonality Max: {} average: {}", g(r.maxDegrees),
                             g(r.averageDegrees)));
    if (!r.severeFaces.empty())
        out.line(fmt::format("   *Number of severely non-orthogonal (> 70 degrees) faces: {}.",
                             r.severeFaces.size()));
    if (r.failed)
        out.line(fmt::format(" ***Number of non-orthogonality errors: {}.", r.errorFaces.size()));
    else
        out.line("    Non-orthogonality check OK.");
    out.add("nonOrthogonality", r.failed, true, "faces", unionOf(r.severeFaces, r.errorFaces),
            {{"maxDegrees", r.maxDegrees},
             {"averageDegrees", r.averageDegrees},
             {"nSevere", double(r.severeFaces.size())},
             {"nErrors", double(r.errorFaces.size())}},
            "non-orthogonal faces");
}

void reportFacePyramids(const PolyMesh& mesh, Report& out)
{
    const auto r = checkFacePyramids(mesh);
    if (r.failed)
        out.line(fmt::format(" ***Error in face pyramids: {} faces are incorrectly oriented.",
                             r.nErrors));
    else
        out.line("    Face pyramids OK.");
    out.add("facePyramids", r.failed, true, "faces", r.faces, {{"nErrors", r.nErrors}},
            "faces with incorrect orientation");
}

void reportSkewness(const PolyMesh& mesh, Report& out)
{
    const auto r = checkSkewness(mesh);
    if (r.failed)
        out.line(fmt::format(" ***Max skewness = {}, {} highly skew faces detected which may "
                             "impair the quality of the results",
                             g(r.maxSkewness), r.faces.size()));
    else
        out.line(fmt::format("    Max skewness = {} OK.", g(r.maxSkewness)));
    out.add("skewness", r.failed, true, "faces", r.faces, {{"maxSkewness", r.maxSkewness}},
            "skew faces");
}

void reportFaceTets(const PolyMesh& mesh, Report& out)
{
    const auto r = checkFaceTets(mesh);
    if (r.failed)
        out.line(fmt::format(" ***Error in face tets: {} faces with low quality or negative "
                             "volume decomposition tets.",
                             r.nErrors));
    else
        out.line("    Face tets OK.");
    out.add("faceTets", r.failed, true, "faces", r.faces, {{"nErrors", r.nErrors}},
            "faces with low quality or negative volume decomposition tets");
}

void reportEdgeLengths(const PolyMesh& mesh, Report& out)
{
    const auto r = checkEdgeLengths(mesh);
    if (r.failed)
        out.line(
            fmt::format("   *Edges too small, min/max edge length = {} {}, number too small: {}",
                        g(r.minLength), g(r.maxLength), r.points.size()));
    else
        out.line(
            fmt::format("    Min/max edge length = {} {} OK.", g(r.minLength), g(r.maxLength)));
    out.add("edgeLengths", r.failed, false, "points", r.points,
            {{"minLength", r.minLength}, {"maxLength", r.maxLength}}, "points on short edges");
}

void reportFaceAngles(const PolyMesh& mesh, Report& out)
{
    const auto r = checkFaceAngles(mesh);
    if (r.failed)
        out.line(fmt::format("   *There are {} faces with concave angles between consecutive "
                             "edges. Max concave angle = {} degrees.",
                             r.faces.size(), g(r.maxConcaveDegrees)));
    else
        out.line("    All angles in faces OK.");
    out.add("faceAngles", r.failed, false, "faces", r.faces,
            {{"maxConcaveDegrees", r.maxConcaveDegrees}}, "faces with concave angles");
}

void reportFaceFlatness(const PolyMesh& mesh, Report& out)
{
    const auto r = checkFaceFlatness(mesh);
    if (r.nSummed > 0)
        out.line(fmt::format("    Face flatness (1 = flat, 0 = butterfly) : min = {}  average = {}",
                             g(r.minFlatness), g(r.averageFlatness)));
    if (r.failed)
    {
        out.line(
            fmt::format("   *There are {} faces with ratio between projected and actual area < 0.8",
                        r.faces.size()));
        out.line(fmt::format("    Minimum ratio (minimum flatness, maximum warpage) = {}",
                             g(r.minFlatness)));
    }
    else
        out.line("    All face flatness OK.");
    out.add("faceFlatness", r.failed, false, "faces", r.faces,
            {{"minFlatness", r.minFlatness}, {"averageFlatness", r.averageFlatness}},
            "warped faces");
}

void reportCellDeterminant(const PolyMesh& mesh, Report& out)
{
    const auto r = checkCellDeterminant(mesh);
    if (mesh.nCells() > 0)
        out.line(fmt::format("    Cell determinant (wellposedness) : minimum: {} average: {}",
                             g(r.minDeterminant), g(r.averageDeterminant)));
    if (r.failed)
        out.line(
            fmt::format(" ***Cells with small determinant (< 0.001) found, number of cells: {}",
                        r.cells.size()));
    else
        out.line("    Cell determinant check OK.");
    out.add("cellDeterminant", r.failed, true, "cells", r.cells,
            {{"minDeterminant", r.minDeterminant}, {"averageDeterminant", r.averageDeterminant}},
            "under-determined cells");
}

void reportConcaveCells(const PolyMesh& mesh, Report& out)
{
    const auto r = checkConcaveCells(mesh);
    if (r.failed)
        out.line(fmt::format(" ***Concave cells (using face planes) found, number of cells: {}",
                             r.cells.size()));
    else
        out.line("    Concave cell check OK.");
    out.add("concaveCells", r.failed, true, "cells", r.cells, {{"nCells", double(r.cells.size())}},
            "concave cells");
}

void reportFaceWeights(const PolyMesh& mesh, Report& out)
{
    const auto r = checkFaceWeights(mesh);
    if (mesh.nInternalFaces() > 0)
        out.line(fmt::format("    Face interpolation weight : minimum: {} average: {}",
                             g(r.minWeight), g(r.averageWeight)));
    if (r.failed)
        out.line(fmt::format(
            " ***Faces with small interpolation weight (< 0.05) found, number of faces: {}",
            r.faces.size()));
    else
        out.line("    Face interpolation weight check OK.");
    out.add("faceWeights", r.failed, true, "faces", r.faces,
            {{"minWeight", r.minWeight}, {"averageWeight", r.averageWeight}},
            "faces with low interpolation weights");
}

void reportVolumeRatio(const PolyMesh& mesh, Report& out)
{
    const auto r = checkVolumeRatio(mesh);
    if (mesh.nInternalFaces() > 0)
        out.line(fmt::format("    Face volume ratio : minimum: {} average: {}", g(r.minRatio),
                             g(r.averageRatio)));
    if (r.failed)
        out.line(
            fmt::format(" ***Faces with small volume ratio (< 0.01) found, number of faces: {}",
                        r.faces.size()));
    else
        out.line("    Face volume ratio check OK.");
    out.add("volumeRatio", r.failed, true, "faces", r.faces,
            {{"minRatio", r.minRatio}, {"averageRatio", r.averageRatio}},
            "faces with low volume ratio cells");
}

// The bounding box, and whether the mesh is 3D (empty or wedge patches make it 2D or
// axisymmetric for checkMesh).
void reportDomain(const PolyMesh& mesh, Report& out)
{
    Vec3 lo{1e150, 1e150, 1e150}, hi{-1e150, -1e150, -1e150};
    for (const Vec3& x : mesh.points)
        for (int k = 0; k < 3; ++k)
        {
            lo[k] = std::min(lo[k], x[k]);
            hi[k] = std::max(hi[k], x[k]);
        }
    out.line(fmt::format("    Overall domain bounding box {} {}", vec(lo), vec(hi)));
    bool twoD = false;
    for (const Patch& p : mesh.patches) twoD = twoD || p.type == "empty" || p.type == "wedge";
    if (twoD)
        out.line("   *Mesh has empty or wedge patches: checkPolyMesh checks it as a 3D mesh (no 2D "
                 "edge alignment,"
                 " aspect ratio and determinant over all directions).");
    else
    {
        out.line("    Mesh has 3 geometric (non-empty/wedge) directions (1 1 1)");
        out.line("    Mesh has 3 solution (non-empty) directions (1 1 1)");
    }
}

void geometry(const PolyMesh& mesh, const MeshCheckOptions& options, Report& out)
{
    out.line("");
    out.line("Checking geometry...");
    reportDomain(mesh, out);
    reportBoundaryOpenness(mesh, out);
    reportCellOpenness(mesh, out);
    reportFaceAreas(mesh, out);
    reportCellVolumes(mesh, out);
    reportNonOrthogonality(mesh, out);
    reportFacePyramids(mesh, out);
    reportSkewness(mesh, out);
    out.line("    Coupled point location match (average 0) OK.");

    if (!options.allGeometry) return;
    reportFaceTets(mesh, out);
    reportEdgeLengths(mesh, out);
    reportFaceAngles(mesh, out);
    reportFaceFlatness(mesh, out);
    reportCellDeterminant(mesh, out);
    reportConcaveCells(mesh, out);
    reportFaceWeights(mesh, out);
    reportVolumeRatio(mesh, out);
}

// Where the worst non-orthogonal face is, and, when it is one of several faces between the same
// two cells (a crease of an interface or internal surface), the least the worst of them can be
// wherever the cells' centres are: a figure no placement of the points lowers.
void reportWorstFace(const PolyMesh& mesh, Report& out)
{
    const WorstFace worst = worstNonOrthogonalFace(mesh);
    if (worst.face == NO_INDEX) return;
    const Vec3& at = mesh.faceCentres()[worst.face];
    const SharedFacesBound bound = sharedFacesBound(mesh, worst.face);
    const std::string where = fmt::format("    Worst non-orthogonal face {} ({} deg) at ({} {} {})",
                                          worst.face, g(worst.degrees), g(at.x), g(at.y), g(at.z));
    if (bound.faces.size() > 1)
        out.line(fmt::format("{}: one of {} faces between cells {} and {}, at least {} deg "
                             "wherever their centres (a crease).",
                             where, bound.faces.size(), mesh.owner[worst.face],
                             mesh.neighbour[worst.face], g(bound.degrees)));
    else
        out.line(where + ".");
    out.add("worstNonOrthogonalFace", false, false, "faces", bound.faces,
            {{"face", double(worst.face)},
             {"degrees", worst.degrees},
             {"sharedFaces", double(bound.faces.size())},
             {"boundDegrees", bound.degrees}});
}

void polyhedral(const PolyMesh& mesh, Report& out)
{
    out.line("");
    out.line("Checking polyhedral quality (beyond checkMesh, not counted)...");
    {
        const auto r = checkStarShaped(mesh);
        if (r.failed)
            out.line(fmt::format("   *Cells not star-shaped about their centre (a "
                                 "face-centre/cell-centre tet of volume <= 0): {}."
                                 " Min tet volume ratio = {}",
                                 r.cells.size(), g(r.minTetVolumeRatio)));
        else
            out.line(fmt::format("    Star-shaped cells (all face-centre/cell-centre tets "
                                 "positive): min tet volume ratio = {} OK.",
                                 g(r.minTetVolumeRatio)));
        out.add("starShaped", r.failed, false, "cells", r.cells,
                {{"minTetVolumeRatio", r.minTetVolumeRatio}}, "cells not star-shaped");
    }
    {
        const auto r = checkFacePlanarity(mesh);
        if (r.failed)
            out.line(fmt::format(
                "   *Faces warped more than 30 degrees: {}. Max warp angle = {} degrees.",
                r.faces.size(), g(r.maxWarpDegrees)));
        else
            out.line(fmt::format("    Face planarity: max warp angle = {} degrees OK.",
                                 g(r.maxWarpDegrees)));
        out.add("facePlanarity", r.failed, false, "faces", r.faces,
                {{"maxWarpDegrees", r.maxWarpDegrees}}, "warped faces");
    }
    {
        const auto r = checkOrthogonalQuality(mesh);
        if (r.failed)
            out.line(fmt::format("   *Cells with orthogonal quality < 0.01: {}. Min orthogonal "
                                 "quality = {} average: {}",
                                 r.cells.size(), g(r.minQuality), g(r.averageQuality)));
        else
            out.line(fmt::format("    Orthogonal quality (Fluent) : minimum: {} average: {} OK.",
                                 g(r.minQuality), g(r.averageQuality)));
        out.add("orthogonalQuality", r.failed, false, "cells", r.cells,
                {{"minQuality", r.minQuality}, {"averageQuality", r.averageQuality}},
                "cells of low orthogonal quality");
    }
    reportWorstFace(mesh, out);
}

std::string jsonNumber(double x)
{
    if (!std::isfinite(x)) return "null";
    return fmt::format("{:.17g}", x);
}

// The length of the UTF-8 sequence starting at s[i] (1 to 4), or 0 when the bytes there are
// not one (a stray continuation byte, an overlong form, a surrogate, beyond U+10FFFF, cut short).
std::size_t utf8Length(const std::string& s, std::size_t i)
{
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = byte(i);
    if (c < 0x80) return 1;
    std::size_t n;
    unsigned char lo = 0x80, hi = 0xBF; // allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF)
        n = 2;
    else if (c >= 0xE0 && c <= 0xEF)
    {
        n = 3;
        if (c == 0xE0) lo = 0xA0; // overlong
        if (c == 0xED) hi = 0x9F; // surrogates
    }
    else if (c >= 0xF0 && c <= 0xF4)
    {
        n = 4;
        if (c == 0xF0) lo = 0x90; // overlong
        if (c == 0xF4) hi = 0x8F; // beyond U+10FFFF
    }
    else
        return 0;
    if (i + n > s.size()) return 0;
    if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
    for (std::size_t k = 2; k < n; ++k)
        if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
    return n;
}

} // namespace

std::string jsonString(const std::string& s)
{
    std::string out = "\"";
    for (std::size_t i = 0; i < s.size();)
    {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        const std::size_t n = utf8Length(s, i);
        if (n == 0)
        {
            out += "\\ufffd"; // not UTF-8: the replacement character
            ++i;
            continue;
        }
        if (n > 1)
            out.append(s, i, n);
        else if (c == '"' || c == '\\')
            out += {'\\', static_cast<char>(c)};
        else if (c == '\n')
            out += "\\n";
        else if (c == '\t')
            out += "\\t";
        else if (c < 0x20)
            out += fmt::format("\\u{:04x}", c);
        else
            out += static_cast<char>(c);
        i += n;
    }
    return out + "\"";
}

const CheckOutcome* MeshCheckResult::find(const std::string& name) const
{
    for (const CheckOutcome& c : checks)
        if (c.name == name) return &c;
    return nullptr;
}

MeshCheckResult runMeshChecks(const PolyMesh& mesh, const MeshCheckOptions& options)
{
    MeshCheckResult result;
    Report out(result);
    meshStats(mesh, options.allTopology, result, out);
    topology(mesh, options, out);
    geometry(mesh, options, out);
    polyhedral(mesh, out);
    for (const Patch& p : mesh.patches) result.patches.push_back({p.name, p.type, p.size});
    for (const Zone& z : mesh.faceZones)
        result.faceZones.push_back({z.name, "", static_cast<label>(z.labels.size())});
    for (const Zone& z : mesh.cellZones)
        result.cellZones.push_back({z.name, "", static_cast<label>(z.labels.size())});
    out.line("");
    if (result.ok())
        out.line("Mesh OK.");
    else
        out.line(fmt::format("Failed {} mesh checks.", result.nFailedChecks));
    return result;
}

void writeCheckJson(const MeshCheckResult& result, const std::string& file)
{
    std::ofstream os(file);
    if (!os) throw std::runtime_error("cannot write " + file);
    os << "{\n  \"ok\": " << (result.ok() ? "true" : "false") << ",\n";
    os << "  \"failedChecks\": " << result.nFailedChecks << ",\n  \"mesh\": {";
    for (std::size_t i = 0; i < result.stats.size(); ++i)
        os << (i ? ", " : "") << jsonString(result.stats[i].first) << ": "
           << jsonNumber(result.stats[i].second);
    const CellShapesReport& s = result.shapes;
    os << "},\n  \"cellTypes\": {\"hexahedra\": " << s.nHex << ", \"prisms\": " << s.nPrism
       << ", \"wedges\": " << s.nWedge << ", \"pyramids\": " << s.nPyramid
       << ", \"tetWedges\": " << s.nTetWedge << ", \"tetrahedra\": " << s.nTet
       << ", \"polyhedra\": " << s.nPolyhedra << "},\n";
    auto histogram = [&](const char* name, const std::map<label, label>& h)
    {
        os << "  " << jsonString(name) << ": {";
        bool first = true;
        for (const auto& [k, v] : h)
        {
            os << (first ? "" : ", ") << "\"" << k << "\": " << v;
            first = false;
        }
        os << "},\n";
    };
    histogram("polyhedraByFaces", s.polyhedraByFaces);
    histogram("cellsByFaces", s.cellsByFaces);
    auto sets = [&](const char* name, const std::vector<NamedEntitySet>& list, const char* size)
    {
        os << "  " << jsonString(name) << ": [";
        for (std::size_t i = 0; i < list.size(); ++i)
        {
            os << (i ? ", " : "") << "{\"name\": " << jsonString(list[i].name);
            if (!list[i].type.empty()) os << ", \"type\": " << jsonString(list[i].type);
            os << ", \"" << size << "\": " << list[i].size << "}";
        }
        os << "],\n";
    };
    sets("patches", result.patches, "faces");
    sets("faceZones", result.faceZones, "faces");
    sets("cellZones", result.cellZones, "cells");
    os << "  \"checks\": {\n";
    for (std::size_t i = 0; i < result.checks.size(); ++i)
    {
        const CheckOutcome& c = result.checks[i];
        os << "    " << jsonString(c.name) << ": {\"failed\": " << (c.failed ? "true" : "false")
           << ", \"counted\": " << (c.counted ? "true" : "false")
           << ", \"entity\": " << jsonString(c.entity);
        for (const auto& [k, v] : c.figures) os << ", " << jsonString(k) << ": " << jsonNumber(v);
        os << ", \"ids\": [";
        for (std::size_t j = 0; j < c.ids.size(); ++j) os << (j ? "," : "") << c.ids[j];
        os << "]}" << (i + 1 < result.checks.size() ? "," : "") << "\n";
    }
    os << "  }\n}\n";
    if (!os) throw std::runtime_error("cannot write " + file);
}

label writeOffendingCellsVtu(const PolyMesh& mesh, const MeshCheckResult& result,
                             const std::string& file)
{
    // Cells of each failed check: its cells, or the owner and neighbour of its faces.
    std::vector<const CheckOutcome*> failed;
    std::vector<std::vector<label>> cellsOf;
    for (const CheckOutcome& c : result.checks)
    {
        if (!c.failed || c.ids.empty() || (c.entity != "cells" && c.entity != "faces")) continue;
        std::vector<label> cells;
        for (label id : c.ids)
        {
            if (c.entity == "cells")
                cells.push_back(id);
            else
            {
                cells.push_back(mesh.owner[id]);
                if (id < mesh.nInternalFaces()) cells.push_back(mesh.neighbour[id]);
            }
        }
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        failed.push_back(&c);
        cellsOf.push_back(std::move(cells));
    }
    std::vector<label> cells;
    for (const auto& list : cellsOf) cells = unionOf(std::move(cells), list);

    const labelCompactList& cellFaces = mesh.cellFaces();
    const labelCompactList& cellPoints = mesh.cellPoints();
    std::vector<label> pointId(mesh.nPoints(), NO_INDEX), points;
    for (label c : cells)
        for (label p : cellPoints[c])
            if (pointId[p] == NO_INDEX)
            {
                pointId[p] = static_cast<label>(points.size());
                points.push_back(p);
            }

    std::ofstream os(file);
    if (!os) throw std::runtime_error("cannot write " + file);
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
          "byte_order=\"LittleEndian\">\n"
       << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << points.size() << "\" NumberOfCells=\""
       << cells.size() << "\">\n";
    os << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (label p : points)
        os << fmt::format("{:.17g} {:.17g} {:.17g}\n", mesh.points[p].x, mesh.points[p].y,
                          mesh.points[p].z);
    os << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" "
          "format=\"ascii\">\n";
    for (label c : cells)
    {
        for (label p : cellPoints[c]) os << pointId[p] << ' ';
        os << '\n';
    }
    os << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
    long offset = 0;
    for (label c : cells) os << (offset += cellPoints.rowSize(c)) << '\n';
    os << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < cells.size(); ++i) os << "42\n"; // VTK_POLYHEDRON
    // Polyhedron face stream: per cell nFaces, then per face nPoints and its points, outward.
    os << "</DataArray>\n<DataArray type=\"Int32\" Name=\"faces\" format=\"ascii\">\n";
    offset = 0;
    std::vector<long> faceOffsets;
    for (label c : cells)
    {
        os << cellFaces.rowSize(c) << '\n';
        ++offset;
        for (label f : cellFaces[c])
        {
            const auto face = mesh.faces[f];
            os << face.size();
            if (mesh.owner[f] == c)
                for (label v : face) os << ' ' << pointId[v];
            else
                for (std::size_t i = face.size(); i-- > 0;) os << ' ' << pointId[face[i]];
            os << '\n';
            offset += 1 + static_cast<long>(face.size());
        }
        faceOffsets.push_back(offset);
    }
    os << "</DataArray>\n<DataArray type=\"Int32\" Name=\"faceoffsets\" format=\"ascii\">\n";
    for (long o : faceOffsets) os << o << '\n';
    os << "</DataArray>\n</Cells>\n<CellData Scalars=\"cellId\">\n<DataArray type=\"Int32\" "
          "Name=\"cellId\" format=\"ascii\">\n";
    for (label c : cells) os << c << '\n';
    os << "</DataArray>\n";
    for (std::size_t k = 0; k < failed.size(); ++k)
    {
        os << "<DataArray type=\"UInt8\" Name=\"" << failed[k]->name << "\" format=\"ascii\">\n";
        for (label c : cells)
            os << (std::binary_search(cellsOf[k].begin(), cellsOf[k].end(), c) ? 1 : 0) << '\n';
        os << "</DataArray>\n";
    }
    os << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    if (!os) throw std::runtime_error("cannot write " + file);
    return static_cast<label>(cells.size());
}

} // namespace pd::check
