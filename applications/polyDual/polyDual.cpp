// polyDual: converts a tetrahedral (or mixed, or polyhedral) mesh into its polyhedral dual,
// one polyhedron around every primal vertex, and writes it as an OpenFOAM polyMesh.
#include "check/checks.hpp"
#include "check/meshCheckReport.hpp"
#include "common/help.hpp"
#include "common/startUp.hpp"
#include "core/Error.hpp"
#include "core/Profile.hpp"
#include "core/Stopwatch.hpp"
#include "decompose/decomposeRequest.hpp"
#include "decompose/writeDecomposedCase.hpp"
#include "dual/DualMesh.hpp"
#include "dual/PartitionedDual.hpp"
#include "io/caseSkeleton.hpp"
#include "io/decomposeParDict.hpp"
#include "io/foamMesh.hpp"
#include "io/readMesh.hpp"
#include "io/writeDolfyn.hpp"
#include "io/writeVtk.hpp"
#include "mesh/Addressing.hpp"
#include "mesh/meshGeometry.hpp"
#include "mesh/singleLayerAxis.hpp"

#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <numeric>
#include <omp.h>
#include <optional>

namespace po = boost::program_options;
using namespace pd;

namespace
{

struct Counts
{
    long vertices, edges, faces, solids;
};

// Thesis table 5.1 counts. Edges only when asked: the primal's come from the dual's build,
// the dual's mostly from Euler's formula (see the summary).
Counts countEntities(const PolyMesh& mesh, bool countTheEdges)
{
    const long nEdges = countTheEdges ? countEdges(mesh.faces, mesh.nPoints()) : 0;
    return {mesh.nPoints(), nEdges, mesh.nFaces(), mesh.nCells()};
}

// Reads `key value;` lines of <case>/system/polyDualDict into defaults the command line can
// override (a deliberately small subset of OpenFOAM dictionary syntax).
std::vector<std::string> dictionaryArguments(const std::string& caseDir)
{
    std::vector<std::string> args;
    const std::filesystem::path dict = std::filesystem::path(caseDir) / "system" / "polyDualDict";
    std::ifstream in(dict);
    if (!in) return args;
    std::string line;
    long lineNo = 0;
    while (std::getline(in, line))
    {
        ++lineNo;
        if (auto c = line.find("//"); c != std::string::npos) line.erase(c);
        std::istringstream words(line);
        std::string key, value;
        if (!(words >> key)) continue;
        if (key == "FoamFile" || key == "{" || key == "}" || key.rfind("version", 0) == 0 ||
            key == "format" || key == "class" || key == "object" || key == "location")
            continue;
        std::getline(words, value);
        while (!value.empty() && (value.back() == ';' || value.back() == ' ')) value.pop_back();
        while (!value.empty() && value.front() == ' ') value.erase(0, 1);
        if (value.empty()) throw InputError(dict.string(), lineNo, "expected 'key value;'");
        args.push_back("--" + key);
        args.push_back(value);
    }
    return args;
}

// The settings of one run, from the command line and <case>/system/polyDualDict.
struct Settings
{
    std::string input, caseDir, format, centre, boundary, regionsMode, numbering, keep;
    double featureAngle = 30;
    QualityLimits limits; // what the repair aims for, and what exit status 3 judges
    bool noDual = false, compress = false, quiet = false, noRepair = false, baffles = false;
    bool noRelax = false;
    double qualityTarget = DualOptions{}.qualityTarget;
    int qualitySweeps = DualOptions{}.qualitySweeps;
    double qualityShrink = DualOptions{}.qualityShrink;
    int orthogonalSweeps = DualOptions{}.orthogonalSweeps;
    std::string dolfynName, vtkFile;
    bool dolfynBinary = false;
    int decompose = -1; // -decompose N (0: N from system/decomposeParDict), -1: not asked
    std::string method;
    bool noSerial = false;
};

// What -help prints around the options (and the man page says: cmake/help2man.py).
HelpText helpText()
{
    return {"polyDual [OPTIONS] <input>",
            "Converts the mesh <input> (Gmsh .msh 2.2/4.1 ASCII or binary, NETGEN .vol or .neu, or "
            "an OpenFOAM case directory: any polyMesh, ASCII, binary or gzip) into its polyhedral "
            "dual, one polyhedron around every primal vertex, and writes it to "
            "<case>/constant/polyMesh.\n\nOptions may also be given as 'name value;' lines in "
            "<case>/system/polyDualDict; the command line wins.",
            {{"0", "success"},
             {"1", "bad input (the message names file and line) or another error, e.g. the case "
                   "cannot be written"},
             {"2", "bad usage"},
             {"3", "the mesh is written but some cells still fail the quality limits after repair "
                   "(named on stderr and written to "
                   "<case>/postProcessing/polyDual/failingCells.vtu)"}}};
}

// The visible options (what -help prints), bound to the settings.
po::options_description visibleOptions(Settings& s)
{
    po::options_description options;
    options.add_options()("help,h", "print this help and exit")(
        "version", "print the version and the git commit and exit")(
        "case", po::value(&s.caseDir)->default_value(".")->value_name("dir"),
        "case directory to write constant/polyMesh into")(
        "noDual", po::bool_switch(&s.noDual),
        "write the primal mesh as read (face-addressed), no dual")(
        "format", po::value(&s.format)->default_value("binary")->value_name("word"),
        "polyMesh write format: ascii | binary")("compress", po::bool_switch(&s.compress),
                                                 "gzip the polyMesh files (.gz)")(
        "featureAngle", po::value(&s.featureAngle)->default_value(30)->value_name("degrees"),
        "boundary edges whose faces' normals differ by more than this angle (degrees) are feature "
        "edges")(
        "centre", po::value(&s.centre)->default_value("hybrid")->value_name("word"),
        "central points of primal cells and boundary triangles: centroid | circumcentre | hybrid")(
        "boundary", po::value(&s.boundary)->default_value("preserve")->value_name("word"),
        "preserve: dual boundary lies exactly on the primal one; smooth: thesis' basic rule "
        "(face centres joined directly away from features)")(
        "regions", po::value(&s.regionsMode)->default_value("zones")->value_name("word"),
        "meshes with several regions (Gmsh physical volumes, NETGEN materials, cellZones): zones = "
        "one mesh, "
        "a dual cell per region at each interface point, regions as cellZones and interfaces as "
        "faceZones | "
        "split = each region its own mesh, constant/<region>/polyMesh, interfaces as mappedWall "
        "patch pairs | "
        "ignore = one region")(
        "keep", po::value(&s.keep)->default_value("prism,hex")->value_name("shapes"),
        "cells kept as they are (boundary layers): a comma-separated list of prism, hex, "
        "pyramid, or none (with prism, the pyramids on a kept prism's quad too: a prism layer's "
        "own); the other cells (tets, pyramids unless listed, polyhedra) become the dual, with "
        "the faces to the kept cells as its boundary, each kept face there split into "
        "the kites of its points (none: every cell dualled, as the dual of a dual needs; "
        "ignored with -regions split)")(
        "baffles", po::bool_switch(&s.baffles),
        "internal surfaces (Gmsh physical surfaces inside a volume) become pairs of wall patches "
        "<name>_master / <name>_slave, as OpenFOAM's createBaffles makes them (default: a faceZone "
        "<name>)")("numbering",
                   po::value(&s.numbering)->default_value("spatial")->value_name("word"),
                   "Gmsh/NETGEN input: spatial = nodes along a space-filling curve and elements by "
                   "their lowest node "
                   "(fast, and the dual's cells come out in a compact, solver-friendly order) | "
                   "input = dual cell i is "
                   "the i-th used node of the file")(
        "maxNonOrthogonality",
        po::value(&s.limits.maxNonOrthogonality)
            ->default_value(QualityLimits{}.maxNonOrthogonality)
            ->value_name("degrees"),
        "the repair's limit on non-orthogonality: cells above it are repaired, and exit "
        "status 3 if some still are")(
        "maxSkewness", po::value(&s.limits.maxSkewness)->default_value(QualityLimits{}.maxSkewness),
        "the repair's limit on skewness (checkMesh's)")(
        "noRepair", po::bool_switch(&s.noRepair),
        "do not repair dual cells that fail the quality limits (for studying the raw dual)")(
        "noRelax", po::bool_switch(&s.noRelax),
        "repair without moving dual points: only face centres inserted and cells split (for "
        "studying those; by default the points of cells that still fail are then relaxed)")(
        "qualityTarget",
        po::value(&s.qualityTarget)
            ->default_value(DualOptions{}.qualityTarget)
            ->value_name("degrees"),
        "the quality stage: the dual points of cells with a face above this non-orthogonality "
        "are moved to lower it, never lifting a face above the worst around it, folding or "
        "warping a face or turning a cell invalid; the boundary, interfaces and volume stay "
        "exact; toward 65, 60, then 10 deg at a time, stopping at the first missed "
        "(0: off; 60: the default until session 20)")(
        "qualityShrink",
        po::value(&s.qualityShrink)
            ->default_value(DualOptions{}.qualityShrink, "0.05")
            ->value_name("fraction"),
        "the quality stage's bound on shortening a cell: below 60 deg no move shortens a cell "
        "through any direction (13 of them) by more than this fraction of its length before, so "
        "no cell's Courant number at a given flow rises by more than 1 / (1 - fraction) and a "
        "transient run keeps its time step (1: no bound)")(
        "qualitySweeps",
        po::value(&s.qualitySweeps)->default_value(DualOptions{}.qualitySweeps)->value_name("N"),
        "the quality stage's bound on its work: at most N sweeps over the faces above the "
        "target (deterministic, unlike a time limit: the same output on any machine)")(
        "orthogonalSweeps",
        po::value(&s.orthogonalSweeps)
            ->default_value(DualOptions{}.orthogonalSweeps)
            ->value_name("N"),
        "the quality stage's orthogonalisation, for a lower average non-orthogonality: N steps, "
        "each moving every dual point that may move at once toward where the faces through it "
        "would be orthogonal, then taking back the moves round each face they made worse (0: "
        "off; 1 takes checkMesh's average on the 37k-tet cube from 6.9 to 3.8 deg, for about "
        "0.5 microseconds a tet per step)")(
        "dolfyn", po::value(&s.dolfynName)->value_name("name"),
        "also write DOLFYN files <name>.dge (and <name>.vrt/.cel/.bnd/.inp for "
        "tet/pyramid/prism/hex meshes)")(
        "dolfynBinary", po::bool_switch(&s.dolfynBinary),
        "write <name>.dge (-dolfyn) as gfortran-unformatted binary, not ASCII")(
        "vtk", po::value(&s.vtkFile)->value_name("file"),
        "also write <file>.vtu (VTK_POLYHEDRON cells) and <file>_boundary.vtp for ParaView")(
        "decompose", po::value(&s.decompose)->implicit_value(0)->value_name("N"),
        "also write the case decomposed for mpirun: <case>/processor0..N-1/constant/polyMesh "
        "with processor patches and decomposePar's *ProcAddressing files (reconstructPar works), "
        "<case>/constant/cellDecomposition and system/decomposeParDict (method manual, so "
        "decomposePar agrees); without N: numberOfSubdomains of <case>/system/decomposeParDict")(
        "method", po::value(&s.method)->value_name("name"),
        "-decompose's partition: metis = METIS graph partition, fewest processor faces "
        "(default) | morton = cells cut into N runs along a space-filling curve (cheaper, more "
        "processor faces); default: decomposeParDict's method if the case has one")(
        "noSerial", po::bool_switch(&s.noSerial),
        "with -decompose: do not write the undecomposed <case>/constant/polyMesh")(
        "quiet", po::bool_switch(&s.quiet), "print only errors and the final summary");
    return options;
}

// The shapes -keep names (UsageError for any other word).
KeepShapes keepShapes(const std::string& list)
{
    KeepShapes keep;
    if (list == "none") return keep;
    std::istringstream words(list);
    std::string word;
    while (std::getline(words, word, ','))
    {
        if (word == "prism")
            keep.prisms = true;
        else if (word == "hex")
            keep.hexes = true;
        else if (word == "pyramid")
            keep.pyramids = true;
        else
            throw UsageError("-keep must be none or a comma-separated list of prism, hex, "
                             "pyramid (not '" +
                             word + "')");
    }
    if (!keep.any()) throw UsageError("-keep must be none or a list of prism, hex, pyramid");
    return keep;
}

// Refuses values the run cannot use (UsageError).
void validateSettings(const Settings& s)
{
    if (s.input.empty()) throw UsageError("no <input> mesh given (see polyDual -help)");
    if (s.format != "ascii" && s.format != "binary")
        throw UsageError("-format must be ascii or binary");
    if (s.centre != "centroid" && s.centre != "circumcentre" && s.centre != "hybrid")
        throw UsageError("-centre must be centroid, circumcentre or hybrid");
    if (s.boundary != "preserve" && s.boundary != "smooth")
        throw UsageError("-boundary must be preserve or smooth");
    if (s.numbering != "spatial" && s.numbering != "input")
        throw UsageError("-numbering must be spatial or input");
    if (s.regionsMode != "zones" && s.regionsMode != "split" && s.regionsMode != "ignore")
        throw UsageError("-regions must be zones, split or ignore");
    if (s.regionsMode == "split" && s.noDual)
        throw UsageError("-regions split needs the dual (not -noDual)");
    keepShapes(s.keep);
    if (!(s.featureAngle >= 0 && s.featureAngle <= 180))
        throw UsageError("-featureAngle must be in [0, 180]");
    if (!(s.limits.maxNonOrthogonality > 0 && s.limits.maxNonOrthogonality < 90))
        throw UsageError("-maxNonOrthogonality must be in (0, 90)");
    if (!(s.limits.maxSkewness > 0)) throw UsageError("-maxSkewness must be positive");
    if (!(s.qualityShrink >= 0 && s.qualityShrink <= 1))
        throw UsageError("-qualityShrink must be in [0, 1]");
    if (s.decompose < 0 && (s.noSerial || !s.method.empty()))
        throw UsageError("-noSerial and -method go with -decompose");
}

// Fills the settings from the command line, then the case's polyDualDict (the command line
// winning: boost keeps the first value stored). Returns the exit status when the run ends
// here (-help, -version: 0, bad usage: 2, unreadable dictionary: 1).
std::optional<int> parseArguments(int argc, char** argv, Settings& s)
{
    const po::options_description options = visibleOptions(s);
    po::options_description hidden;
    hidden.add_options()("input", po::value(&s.input));
    po::options_description all;
    all.add(options).add(hidden);
    po::positional_options_description positional;
    positional.add("input", 1);

    po::variables_map vm;
    try
    {
        po::store(po::command_line_parser(argc, argv)
                      .options(all)
                      .positional(positional)
                      .style(commandLineStyle())
                      .run(),
                  vm);
        if (vm.count("help"))
        {
            printHelp(std::cout, helpText(), options);
            return 0;
        }
        if (vm.count("version"))
        {
            std::cout << versionLine("polyDual") << "\n";
            return 0;
        }
        const std::string caseForDict = vm.count("case") ? vm["case"].as<std::string>() : ".";
        const auto dictArgs = dictionaryArguments(caseForDict);
        if (!dictArgs.empty())
            po::store(po::command_line_parser(dictArgs).options(options).run(), vm);
        po::notify(vm);
        validateSettings(s);
        if (s.decompose >= 0) decomposeRequest(s.caseDir, s.decompose, s.method); // fail early
    }
    catch (const po::error& e)
    {
        std::cerr << "polyDual: " << e.what() << " (see polyDual -help)\n";
        return 2;
    }
    catch (const UsageError& e)
    {
        std::cerr << "polyDual: " << e.what() << "\n";
        return 2;
    }
    catch (const InputError& e)
    {
        std::cerr << "polyDual: error: " << e.what() << "\n";
        return 1;
    }
    return std::nullopt;
}

// What the reader and the conversion to face addressing did to the input.
void printInputNotes(const InputReport& inputReport)
{
    fmt::print("  input: {}\n", inputReport.format);
    if (inputReport.higherOrderElements > 0)
        fmt::print("  note: {} higher-order elements read by their corner nodes only\n",
                   inputReport.higherOrderElements);
    const auto& c = inputReport.conversion;
    if (c.unusedPointsDropped > 0)
        fmt::print("  note: {} nodes used by no volume element dropped\n", c.unusedPointsDropped);
    if (c.invertedCellsFixed > 0)
        fmt::print("  note: {} inverted elements re-oriented\n", c.invertedCellsFixed);
    if (c.defaultFaces > 0)
        fmt::print("  note: {} boundary faces without a surface element put in patch "
                   "defaultFaces\n",
                   c.defaultFaces);
    if (c.unmatchedBoundaryElements > 0)
        fmt::print("  note: {} surface elements on no boundary face ignored\n",
                   c.unmatchedBoundaryElements);
    if (c.internalBoundaryElements > 0)
        fmt::print("  note: {} surface elements on internal faces kept as faceZones "
                   "(internal surfaces)\n",
                   c.internalBoundaryElements);
}

// The mesh a run writes: the dual (or the primal with -noDual), and with -regions split the
// regions' own meshes.
struct RunResult
{
    PolyMesh mesh;
    DualReport dualReport;
    std::vector<PolyMesh> regionMeshes; // -regions split
    std::vector<std::string> regionMeshNames;
    std::vector<std::string> partitionNotes; // what the regions' partition could not do
};

// A note where the primal is one layer of cells between two planes with tets among them (a 2-D
// case's slab of split prisms): their dual keeps the angles of the prisms' diagonals, where the
// prisms left whole and dualled give an extruded polygon mesh (tutorials/cylinder: prismdual15k
// at 24.7 deg, poly15k at 52.8).
void noteSingleLayerOfTets(const PolyMesh& primal)
{
    const std::optional<int> axis = singleLayerAxis(primal.points);
    if (!axis) return;
    const auto& cellFaces = primal.cellFaces();
    bool tets = false;
    for (label c = 0; c < primal.nCells() && !tets; ++c) tets = cellFaces[c].size() == 4;
    if (!tets) return;
    fmt::print("  note: every point lies on one of two planes normal to {}: one layer of cells, an "
               "extruded 2-D mesh; its tets' dual keeps the split prisms' diagonals (the cylinder "
               "tutorial's poly15k: 52.8 deg), its prisms left whole and -keep none give an "
               "extruded polygon mesh (prismdual15k: 24.7 deg)\n",
               "xyz"[*axis]);
}

// The dual of the primal (which it empties), by region as the settings ask. Counts the
// primal's edges, which the dual builds anyway.
RunResult buildDual(PolyMesh& primal, const Settings& s, Counts& primalCounts)
{
    RunResult out;
    if (!s.quiet) noteSingleLayerOfTets(primal);
    DualOptions dualOptions;
    dualOptions.featureAngle = s.featureAngle;
    dualOptions.limits = s.limits;
    dualOptions.centre = s.centre == "centroid"       ? CentreRule::centroid
                         : s.centre == "circumcentre" ? CentreRule::circumcentre
                                                      : CentreRule::hybrid;
    dualOptions.preserveBoundary = s.boundary == "preserve";
    dualOptions.repair = !s.noRepair;
    dualOptions.relax = !s.noRelax;
    dualOptions.qualityTarget = s.qualityTarget;
    dualOptions.qualitySweeps = s.qualitySweeps;
    dualOptions.qualityShrink = s.qualityShrink;
    dualOptions.orthogonalSweeps = s.orthogonalSweeps;
    PartitionOptions partition;
    partition.regions = s.regionsMode != "ignore";
    partition.split = s.regionsMode == "split";
    partition.baffles = s.baffles;
    partition.keep = keepShapes(s.keep);
    PartitionedDual parts =
        buildValidPartitionedDual(primal, dualOptions, out.dualReport, partition);
    primalCounts.edges = out.dualReport.primalEdges > 0 ? out.dualReport.primalEdges
                                                        : static_cast<long>(primal.edges().size());
    // The quality stage's work comes on top of the dual's: the primal goes first.
    primal = PolyMesh{};
    improveQuality(parts, dualOptions, out.dualReport);
    out.mesh = std::move(parts.mesh);
    out.regionMeshes = std::move(parts.regionMeshes);
    out.regionMeshNames = std::move(parts.regionNames);
    out.partitionNotes = std::move(parts.notes);
    if (parts.keepIgnored && !s.quiet)
        fmt::print("  note: -regions split dualises every cell: the prisms and hexes are not "
                   "kept\n");
    return out;
}

// The polyMesh (or the regions' polyMeshes), the case's minimal system/ files, and the
// DOLFYN and VTK files when asked for.
void writeOutputs(const RunResult& result, const Settings& s)
{
    FoamWriteOptions writeOptions;
    writeOptions.format = s.format == "ascii" ? FoamFormat::ascii : FoamFormat::binary;
    writeOptions.compress = s.compress;
    if (s.noSerial)
    {
        // -decompose -noSerial: the processor directories only
    }
    else if (result.regionMeshes.empty())
    {
        PD_PROFILE("write polyMesh");
        writeFoamMesh(result.mesh, s.caseDir, writeOptions);
    }
    else
        for (std::size_t r = 0; r < result.regionMeshes.size(); ++r)
        {
            if (result.regionMeshes[r].nCells() == 0) continue;
            writeOptions.region = result.regionMeshNames[r];
            writeFoamMesh(result.regionMeshes[r], s.caseDir, writeOptions);
            if (!s.quiet)
                fmt::print("  region {}: {} cells -> {}/constant/{}/polyMesh\n",
                           result.regionMeshNames[r], result.regionMeshes[r].nCells(), s.caseDir,
                           result.regionMeshNames[r]);
        }
    if (writeCaseSkeleton(s.caseDir, result.regionMeshes.empty() ? std::vector<std::string>{}
                                                                 : result.regionMeshNames) > 0 &&
        !s.quiet)
        fmt::print("  note: wrote minimal system/ files so OpenFOAM tools can open the case\n");
    if (!s.dolfynName.empty())
    {
        DolfynOptions dolfynOptions;
        dolfynOptions.binary = s.dolfynBinary;
        DolfynReport dolfynReport;
        writeDolfyn(result.mesh, s.dolfynName, dolfynOptions, dolfynReport);
        const DolfynMessages messages = describeDolfyn(dolfynReport, dolfynOptions);
        if (!s.quiet)
            for (const auto& line : messages.notes) fmt::print("  note: {}\n", line);
        for (const auto& line : messages.warnings) fmt::print("  warning: {}\n", line);
    }
    if (!s.vtkFile.empty())
    {
        writeVtk(result.mesh, s.vtkFile);
        if (!s.quiet)
            fmt::print("  note: VTK: wrote {} and {}\n", s.vtkFile, vtkBoundaryPath(s.vtkFile));
    }
}

// -decompose: the processor directories (per region with -regions split), and a line each.
void writeDecomposition(const RunResult& result, const Settings& s)
{
    const DecomposeRequest request = decomposeRequest(s.caseDir, s.decompose, s.method);
    DecomposeOptions options;
    options.nProcs = request.nProcs;
    options.method = request.method;
    options.write.format = s.format == "ascii" ? FoamFormat::ascii : FoamFormat::binary;
    options.write.compress = s.compress;
    std::vector<std::pair<const PolyMesh*, std::string>> meshes;
    if (result.regionMeshes.empty()) meshes.emplace_back(&result.mesh, "");
    for (std::size_t r = 0; r < result.regionMeshes.size(); ++r)
        if (result.regionMeshes[r].nCells() > 0)
            meshes.emplace_back(&result.regionMeshes[r], result.regionMeshNames[r]);
    const auto reports = writeDecomposedCase(meshes, s.caseDir, options);
    if (request.writeDict)
        writeDecomposeParDict(s.caseDir, request.nProcs,
                              fmt::format("{} parts, method {}", request.nProcs,
                                          partitionMethodName(request.method)));
    for (const auto& report : reports)
    {
        const auto [least, most] =
            std::minmax_element(report.processorCells.begin(), report.processorCells.end());
        fmt::print("  decomposed{}{} into {} processors ({}): {} to {} cells each, {} processor "
                   "faces -> {}/processor*\n",
                   report.region.empty() ? "" : " region ", report.region, request.nProcs,
                   partitionMethodName(request.method), *least, *most, report.processorFaces,
                   s.caseDir);
    }
}

// Where the quality stage stopped short of its target: the worst face of the meshes written,
// and when it is one of several faces between the same two cells (a crease of an interface or
// internal surface), the least its angle can be, which no placement of the points lowers.
void printTargetMissed(const RunResult& result, const Settings& s)
{
    if (!result.dualReport.qualityTargetMissed) return;
    const PolyMesh* worstMesh = &result.mesh;
    std::string region;
    check::WorstFace worst = check::worstNonOrthogonalFace(result.mesh);
    for (std::size_t r = 0; r < result.regionMeshes.size(); ++r)
    {
        const check::WorstFace w = check::worstNonOrthogonalFace(result.regionMeshes[r]);
        if (r == 0 || w.degrees > worst.degrees)
            worst = w, worstMesh = &result.regionMeshes[r], region = result.regionMeshNames[r];
    }
    if (worst.face == NO_INDEX) return;
    const Vec3& at = worstMesh->faceCentres()[worst.face];
    fmt::print("  quality target {:g} deg not reached: worst face {}{}{} ({:.2f} deg) at ({:.6g} "
               "{:.6g} {:.6g})\n",
               s.qualityTarget, worst.face, region.empty() ? "" : " of region ", region,
               worst.degrees, at.x, at.y, at.z);
    const check::SharedFacesBound bound = check::sharedFacesBound(*worstMesh, worst.face);
    if (bound.faces.size() > 1 && bound.degrees > s.qualityTarget)
        fmt::print("    one of {} faces between cells {} and {}, on a crease of an interface or "
                   "internal surface: wherever the cells' centres, the worst of them is at "
                   "least {:.2f} deg\n",
                   bound.faces.size(), worstMesh->owner[worst.face],
                   worstMesh->neighbour[worst.face], bound.degrees);
}

// The dual's summary lines: its counts (table 5.1 of the reference thesis, G. Balafas,
// Polyhedral Mesh Generation for CFD-Analysis of Complex Structures, 2014), features, repairs
// and quality.
void printDualSummary(const RunResult& result, const Settings& s, const Counts& primalCounts)
{
    const DualReport& dualReport = result.dualReport;
    Counts d = countEntities(result.mesh, false);
    // The dual is a cell complex of the primal's domain, so both have the same Euler
    // characteristic V - E + F - C and the dual's edge count follows from the other counts
    // (counting edges outright costs as much as building them). Not when the dual changes the
    // domain's topology: baffles cut it open along surfaces, split regions are separate
    // meshes, non-manifold primal edges are pulled apart.
    const bool sameTopology =
        !s.baffles && result.regionMeshes.empty() && dualReport.nonManifoldEdges == 0;
    if (sameTopology)
    {
        const long euler =
            primalCounts.vertices - primalCounts.edges + primalCounts.faces - primalCounts.solids;
        d.edges = d.vertices + d.faces - d.solids - euler;
    }
    else
        d = countEntities(result.mesh, true);
    fmt::print("  {:<8s} {:>12d} {:>12d} {:>12d} {:>12d}\n", "dual", d.vertices, d.edges, d.faces,
               d.solids);
    fmt::print("  feature edges {}, feature points {}\n", dualReport.featureEdges,
               dualReport.featurePoints);
    if (const label kept = dualReport.keptPrisms + dualReport.keptHexes + dualReport.keptPyramids +
                           dualReport.keptOtherCells;
        kept > 0)
        fmt::print("  kept cells {} (prisms {}, hexes {}, pyramids {}{}), dual cells {}\n", kept,
                   dualReport.keptPrisms, dualReport.keptHexes, dualReport.keptPyramids,
                   dualReport.keptOtherCells > 0
                       ? fmt::format(", others {}", dualReport.keptOtherCells)
                       : std::string(),
                   result.mesh.nCells() - kept);
    if (dualReport.keptAroundPoints > 0)
        fmt::print("  last resort: the primal cells round {} points kept as they are ({}), "
                   "their dual cells having failed\n",
                   dualReport.keptAroundPoints, dualReport.keptOtherCells);
    if (dualReport.liftedCapTets > 0)
        fmt::print("  cap tets (flat, on a curved wall): {} central points lifted off the wall\n",
                   dualReport.liftedCapTets);
    if (dualReport.surfacePoints > 0)
        fmt::print("  internal surfaces: the cells of {} points split into the surfaces' "
                   "two sides\n",
                   dualReport.surfacePoints);
    if (dualReport.badCellsBeforeRepair > 0 && dualReport.relaxationAlone)
    {
        if (dualReport.badCellsAfterRepair == 0)
            fmt::print("  repaired {} cells that failed the quality limits by relaxation alone "
                       "(the cells stay one per primal point{}); 0 cells still fail\n",
                       dualReport.badCellsBeforeRepair,
                       dualReport.repairDiverged ? "; the topological repair stopped at a round "
                                                   "that left more cells failing than the dual "
                                                   "as it came"
                                                 : "");
        else
            fmt::print("  {} cells failed the quality limits: relaxed, and kept so (the cells "
                       "stay one per primal point; the topological repair left more failing); "
                       "{} cells still fail\n",
                       dualReport.badCellsBeforeRepair, dualReport.badCellsAfterRepair);
    }
    else if (dualReport.badCellsBeforeRepair > 0)
        fmt::print("  repaired {} cells ({} failed the quality limits; {} split at "
                   "re-entrant edges into {} cells, "
                   "{} primal face centres inserted, {} rounds); {} cells still fail\n",
                   dualReport.repairedCells, dualReport.badCellsBeforeRepair, dualReport.splitCells,
                   dualReport.splitPieces, dualReport.insertedFaceCentres, dualReport.repairRounds,
                   dualReport.badCellsAfterRepair);
    else
        fmt::print("  repaired 0 cells (all cells within the quality limits)\n");
    if (dualReport.cornerSplitCells > 0)
        fmt::print("  last resort: the cells of {} points split into {} corner pieces (one per "
                   "primal cell around the point)\n",
                   dualReport.cornerSplitCells, dualReport.cornerPieces);
    if (dualReport.relaxedPoints > 0)
        fmt::print("  relaxed: {} dual points of the failing cells moved to lower their worst "
                   "face ({} of them within the boundary or an interface, which stay exact)\n",
                   dualReport.relaxedPoints, dualReport.relaxedSurfacePoints);
    const std::size_t shown = std::min<std::size_t>(dualReport.repairSites.size(), 8);
    for (std::size_t i = 0; i < shown; ++i)
    {
        const auto& site = dualReport.repairSites[i];
        fmt::print("    {} the cell of point {} at ({:.6g} {:.6g} {:.6g})\n",
                   site.split ? "split" : "refined", site.point, site.location.x, site.location.y,
                   site.location.z);
    }
    if (dualReport.repairSites.size() > shown)
        fmt::print("    ... and {} more\n", dualReport.repairSites.size() - shown);
    // Not run on a dual whose cells still fail (the quality stage waits for validity).
    if (dualReport.averageNonOrthogonalityBeforeQuality > 0)
        fmt::print(
            "  orthogonalised: {} dual points moved in {} sweep{}: average "
            "non-orthogonality {:.2f} -> {:.2f} deg\n",
            dualReport.orthogonalisedPoints, s.orthogonalSweeps, s.orthogonalSweeps == 1 ? "" : "s",
            dualReport.averageNonOrthogonalityBeforeQuality, dualReport.averageNonOrthogonality);
    if (dualReport.qualityMovedPoints > 0)
        fmt::print("  quality: {} dual points moved toward non-orthogonality {:g} deg: max "
                   "non-orthogonality {:.2f} -> {:.2f} deg, max skewness {:.3f} -> {:.3f}\n",
                   dualReport.qualityMovedPoints, s.qualityTarget,
                   dualReport.maxNonOrthogonalityBeforeQuality, dualReport.maxNonOrthogonality,
                   dualReport.maxSkewnessBeforeQuality, dualReport.maxSkewness);
    if (dualReport.qualityMovedSurfacePoints > 0)
        fmt::print("    {} of them on the boundary or an interface, within it: the points "
                   "inside alone left {:.2f} deg\n",
                   dualReport.qualityMovedSurfacePoints, dualReport.maxNonOrthogonalityInsideOnly);
    printTargetMissed(result, s);
    fmt::print("  max non-orthogonality {:.2f} deg, max skewness {:.3f}\n",
               dualReport.maxNonOrthogonality, dualReport.maxSkewness);
}

// The summary: primal (and dual) counts, the mesh written, its regions, volume, time, memory.
void printSummary(const RunResult& result, const Settings& s, const Counts& primalCounts,
                  double primalVolume, const StageTimer& timer)
{
    const PolyMesh& mesh = result.mesh;
    const double volume = s.noDual ? primalVolume : mesh.totalVolume();
    fmt::print("\nSummary\n");
    fmt::print("  {:<8s} {:>12s} {:>12s} {:>12s} {:>12s}\n", "", "vertices", "edges", "faces",
               "solids");
    fmt::print("  {:<8s} {:>12d} {:>12d} {:>12d} {:>12d}\n", "primal", primalCounts.vertices,
               primalCounts.edges, primalCounts.faces, primalCounts.solids);
    if (!s.noDual) printDualSummary(result, s, primalCounts);
    fmt::print("  cells {}  faces {}  internal faces {}  points {}  patches {}\n", mesh.nCells(),
               mesh.nFaces(), mesh.nInternalFaces(), mesh.nPoints(), mesh.patches.size());
    if (!mesh.cellZones.empty() && !s.noDual)
    {
        fmt::print("  regions {}:", mesh.cellZones.size());
        for (const Zone& z : mesh.cellZones) fmt::print(" {} ({} cells)", z.name, z.labels.size());
        fmt::print("\n");
        for (const Zone& z : mesh.faceZones)
            fmt::print("  faceZone {}: {} faces\n", z.name, z.labels.size());
    }
    fmt::print("  volume {:.12g} (primal {:.12g}, relative change {:.6e})\n", volume, primalVolume,
               primalVolume != 0 ? (volume - primalVolume) / primalVolume : 0.0);
    fmt::print("  time {:.3f} s, peak memory {:.1f} MB, threads {}\n", timer.total(),
               peakResidentBytes() / 1048576.0, omp_get_max_threads());
}

// Cells that still fail the quality limits after repair: the mesh is written, but it is not a
// success. A loud line naming how many and where, the cells in a VTU next to the case (as
// checkPolyMesh -writeSets writes them), and exit status 3.
int reportFailingCells(const RunResult& result, const Settings& s)
{
    if (s.noDual || s.noRepair || result.dualReport.badCellsAfterRepair == 0) return 0;
    const PolyMesh& mesh = result.mesh;
    const CellQuality quality = assessCells(mesh, s.limits);
    check::CheckOutcome outcome;
    outcome.name = "qualityLimits";
    outcome.failed = outcome.counted = true;
    outcome.entity = "cells";
    for (label c = 0; c < mesh.nCells(); ++c)
        if (quality.bad[c]) outcome.ids.push_back(c);
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(s.caseDir) / "postProcessing" / "polyDual";
    fs::create_directories(dir);
    const std::string file = (dir / "failingCells.vtu").string();
    check::MeshCheckResult failing;
    failing.checks.push_back(outcome);
    check::writeOffendingCellsVtu(mesh, failing, file);
    fmt::print(stderr,
               "polyDual: warning: {} cells still fail the quality limits after repair "
               "(non-orthogonality {} deg, skewness {}, or a face pyramid not positive; worst "
               "non-orthogonality {:.1f}, skewness {:.2f}); the mesh is written but not fit to "
               "solve on; failing cells in {}\n",
               outcome.ids.size(), s.limits.maxNonOrthogonality, s.limits.maxSkewness,
               quality.maxNonOrthogonality, quality.maxSkewness, file);
    const std::size_t shown = std::min<std::size_t>(outcome.ids.size(), 3);
    for (std::size_t i = 0; i < shown; ++i)
    {
        const Vec3& x = mesh.cellCentres()[outcome.ids[i]];
        fmt::print(stderr, "  failing cell {} at ({:.6g} {:.6g} {:.6g})\n", outcome.ids[i], x.x,
                   x.y, x.z);
    }
    return 3;
}

// Read, dual, write, summary. Throws InputError for bad input, TopologyError for a mesh the
// dual builder cannot dual. Returns the exit status.
int run(const Settings& s)
{
    StageTimer timer(!s.quiet);
    if (!s.quiet) fmt::print("polyDual: {} -> {}/constant/polyMesh\n", s.input, s.caseDir);
    timer.start("read");
    InputReport inputReport;
    PolyMesh primal = readMesh(s.input, inputReport,
                               s.numbering == "input" ? MeshOrder::input : MeshOrder::spatial);
    timer.stop();
    if (!s.quiet) printInputNotes(inputReport);

    if (!s.noDual && inputReport.kind == InputKind::foamPolyMesh)
        checkPrimalTopology(primal, s.input);
    if (!s.noDual)
        if (const label dropped =
                [&]
            {
                PD_PROFILE("remove unused points");
                return removeUnusedPoints(primal);
            }();
            dropped > 0 && !s.quiet)
            fmt::print("  note: {} points used by no face dropped\n", dropped);
    timer.start("primal addressing");
    // Primal edges are counted where they are built: by the dual (with its edge links), else
    // here.
    Counts primalCounts = countEntities(primal, false);
    const double primalVolume =
        volumeFromBoundary(primal.faces, primal.nInternalFaces(), primal.points);
    timer.stop();

    RunResult result;
    if (s.noDual)
    {
        primalCounts.edges = static_cast<long>(primal.edges().size());
        result.mesh = std::move(primal);
    }
    else
    {
        timer.start("dual");
        result = buildDual(primal, s, primalCounts);
        timer.stop();
        if (s.baffles && !result.partitionNotes.empty())
            throw InputError(s.input, 0, "cannot make baffles: " + result.partitionNotes.front());
        for (const auto& note : result.partitionNotes) fmt::print("  warning: {}\n", note);
    }

    timer.start("write");
    writeOutputs(result, s);
    timer.stop();
    if (s.decompose >= 0)
    {
        timer.start("decompose");
        writeDecomposition(result, s);
        timer.stop();
    }

    printSummary(result, s, primalCounts, primalVolume, timer);
    return reportFailingCells(result, s);
}

} // namespace

int main(int argc, char** argv)
{
    applyRuntimeSettings(argv);
    Settings settings;
    if (const std::optional<int> status = parseArguments(argc, argv, settings)) return *status;
    try
    {
        return run(settings);
    }
    catch (const InputError& e)
    {
        std::cerr << "polyDual: error: " << e.what() << "\n";
        return 1;
    }
    catch (const TopologyError& e)
    {
        // The dual builder knows the mesh, not the file it came from.
        std::cerr << "polyDual: error: " << settings.input << ": " << e.what() << "\n";
        return 1;
    }
    catch (const std::exception& e)
    {
        std::cerr << "polyDual: error: " << e.what() << "\n";
        return 1;
    }
}
