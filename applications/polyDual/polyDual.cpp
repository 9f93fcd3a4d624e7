// polyDual: converts a tetrahedral (or mixed, or polyhedral) mesh into its polyhedral dual,
// one polyhedron around every primal vertex, and writes it as an OpenFOAM polyMesh.
#include "core/Error.hpp"
#include "core/Memory.hpp"
#include "core/Profile.hpp"
#include "core/Stopwatch.hpp"
#include "dual/DualMesh.hpp"
#include "dual/PartitionedDual.hpp"
#include "io/caseSkeleton.hpp"
#include "io/foamMesh.hpp"
#include "io/readMesh.hpp"
#include "io/writeDolfyn.hpp"
#include "io/writeVtk.hpp"
#include "mesh/Addressing.hpp"
#include "mesh/meshGeometry.hpp"

#include <boost/program_options.hpp>
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <numeric>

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

} // namespace

int main(int argc, char** argv)
{
    reexecWithHugePages(argv);
    std::string input, caseDir, format, centre, boundary, regionsMode, numbering;
    double featureAngle = 30;
    bool noDual = false, compress = false, quiet = false, noRepair = false, baffles = false;
    std::string dolfynName, vtkFile;
    bool dolfynBinary = false;

    po::options_description options(
        "Usage: polyDual [options] INPUT\n\n"
        "Converts the mesh INPUT (Gmsh .msh 2.2/4.1 ASCII or binary, NETGEN .vol or .neu, or an "
        "OpenFOAM\n"
        "case directory: any polyMesh, ASCII, binary or gzip) into its polyhedral dual and writes\n"
        "it to <case>/constant/polyMesh. Options may also be given as 'name value;' lines in\n"
        "<case>/system/polyDualDict; the command line wins.\n\nOptions");
    options.add_options()("help,h", "print this help and exit")(
        "case", po::value(&caseDir)->default_value("."),
        "case directory to write constant/polyMesh into")(
        "noDual", po::bool_switch(&noDual),
        "write the primal mesh as read (face-addressed), no dual")(
        "format", po::value(&format)->default_value("binary"),
        "polyMesh write format: ascii | binary")("compress", po::bool_switch(&compress),
                                                 "gzip the polyMesh files (.gz)")(
        "featureAngle", po::value(&featureAngle)->default_value(30),
        "boundary edges whose faces' normals differ by more than this angle (degrees) are feature "
        "edges")(
        "centre", po::value(&centre)->default_value("hybrid"),
        "central points of primal cells and boundary triangles: centroid | circumcentre | hybrid")(
        "boundary", po::value(&boundary)->default_value("preserve"),
        "preserve: dual boundary lies exactly on the primal one; smooth: thesis' basic rule "
        "(face centres joined directly away from features)")(
        "regions", po::value(&regionsMode)->default_value("zones"),
        "meshes with several regions (Gmsh physical volumes, NETGEN materials, cellZones): zones = "
        "one mesh, "
        "a dual cell per region at each interface point, regions as cellZones and interfaces as "
        "faceZones | "
        "split = each region its own mesh, constant/<region>/polyMesh, interfaces as mappedWall "
        "patch pairs | "
        "ignore = one region")(
        "baffles", po::bool_switch(&baffles),
        "internal surfaces (Gmsh physical surfaces inside a volume) become pairs of wall patches "
        "<name>_master / <name>_slave, as OpenFOAM's createBaffles makes them (default: a faceZone "
        "<name>)")("numbering", po::value(&numbering)->default_value("spatial"),
                   "Gmsh/NETGEN input: spatial = nodes along a space-filling curve and elements by "
                   "their lowest node "
                   "(fast, and the dual's cells come out in a compact, solver-friendly order) | "
                   "input = dual cell i is "
                   "the i-th used node of the file")(
        "noRepair", po::bool_switch(&noRepair),
        "do not repair dual cells that fail the quality limits (for studying the raw dual)")(
        "dolfyn", po::value(&dolfynName),
        "also write DOLFYN files NAME.dge (and NAME.vrt/.cel/.bnd/.inp for "
        "tet/pyramid/prism/hex meshes)")(
        "dolfynBinary", po::bool_switch(&dolfynBinary),
        "write NAME.dge as gfortran-unformatted binary, not ASCII")(
        "vtk", po::value(&vtkFile),
        "also write FILE.vtu (VTK_POLYHEDRON cells) and FILE_boundary.vtp for ParaView")(
        "quiet", po::bool_switch(&quiet), "print only errors and the final summary");
    po::options_description hidden;
    hidden.add_options()("input", po::value(&input));
    po::options_description all;
    all.add(options).add(hidden);
    po::positional_options_description positional;
    positional.add("input", 1);

    po::variables_map vm;
    try
    {
        const auto style =
            po::command_line_style::default_style | po::command_line_style::allow_long_disguise;
        po::store(po::command_line_parser(argc, argv)
                      .options(all)
                      .positional(positional)
                      .style(style)
                      .run(),
                  vm);
        if (vm.count("help"))
        {
            std::cout << options
                      << "\nExit status: 0 success, 1 bad input (message names file and line), 2 "
                         "bad usage.\n";
            return 0;
        }
        const std::string caseForDict = vm.count("case") ? vm["case"].as<std::string>() : ".";
        const auto dictArgs = dictionaryArguments(caseForDict);
        if (!dictArgs.empty())
            po::store(po::command_line_parser(dictArgs).options(options).run(), vm);
        po::notify(vm);
        if (input.empty()) throw UsageError("no INPUT mesh given (see polyDual --help)");
        if (format != "ascii" && format != "binary")
            throw UsageError("-format must be ascii or binary");
        if (centre != "centroid" && centre != "circumcentre" && centre != "hybrid")
            throw UsageError("-centre must be centroid, circumcentre or hybrid");
        if (boundary != "preserve" && boundary != "smooth")
            throw UsageError("-boundary must be preserve or smooth");
        if (numbering != "spatial" && numbering != "input")
            throw UsageError("-numbering must be spatial or input");
        if (regionsMode != "zones" && regionsMode != "split" && regionsMode != "ignore")
            throw UsageError("-regions must be zones, split or ignore");
        if (regionsMode == "split" && noDual)
            throw UsageError("-regions split needs the dual (not -noDual)");
        if (!(featureAngle >= 0 && featureAngle <= 180))
            throw UsageError("-featureAngle must be in [0, 180]");
    }
    catch (const po::error& e)
    {
        std::cerr << "polyDual: " << e.what() << " (see polyDual --help)\n";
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

    try
    {
        StageTimer timer(!quiet);
        if (!quiet) fmt::print("polyDual: {} -> {}/constant/polyMesh\n", input, caseDir);
        timer.start("read");
        InputReport inputReport;
        PolyMesh primal = readMesh(input, inputReport,
                                   numbering == "input" ? MeshOrder::input : MeshOrder::spatial);
        timer.stop();
        if (!quiet)
        {
            fmt::print("  input: {}\n", inputReport.format);
            if (inputReport.higherOrderElements > 0)
                fmt::print("  note: {} higher-order elements read by their corner nodes only\n",
                           inputReport.higherOrderElements);
            const auto& c = inputReport.conversion;
            if (c.unusedPointsDropped > 0)
                fmt::print("  note: {} nodes used by no volume element dropped\n",
                           c.unusedPointsDropped);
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

        if (!noDual && inputReport.format == "OpenFOAM polyMesh")
            checkPrimalTopology(primal, input);
        if (!noDual)
            if (const label dropped =
                    [&]
                {
                    PD_PROFILE("remove unused points");
                    return removeUnusedPoints(primal);
                }();
                dropped > 0 && !quiet)
                fmt::print("  note: {} points used by no face dropped\n", dropped);
        timer.start("primal addressing");
        // Primal edges are counted where they are built: by the dual (with its edge links), else
        // here.
        Counts primalCounts = countEntities(primal, false);
        const double primalVolume =
            volumeFromBoundary(primal.faces, primal.nInternalFaces(), primal.points);
        timer.stop();

        PolyMesh result;
        DualReport dualReport;
        std::vector<PolyMesh> regionMeshes; // -regions split
        std::vector<std::string> regionMeshNames;
        std::vector<std::string> partitionNotes;
        if (noDual)
        {
            primalCounts.edges = static_cast<long>(primal.edges().size());
            result = std::move(primal);
        }
        else
        {
            timer.start("dual");
            DualOptions dualOptions;
            dualOptions.featureAngle = featureAngle;
            dualOptions.centre = centre == "centroid"       ? CentreRule::centroid
                                 : centre == "circumcentre" ? CentreRule::circumcentre
                                                            : CentreRule::hybrid;
            dualOptions.preserveBoundary = boundary == "preserve";
            dualOptions.repair = !noRepair;
            try
            {
                PartitionOptions partition;
                partition.regions = regionsMode != "ignore";
                partition.split = regionsMode == "split";
                partition.baffles = baffles;
                PartitionedDual parts =
                    buildPartitionedDual(primal, dualOptions, dualReport, partition);
                result = std::move(parts.mesh);
                regionMeshes = std::move(parts.regionMeshes);
                regionMeshNames = std::move(parts.regionNames);
                partitionNotes = std::move(parts.notes);
            }
            catch (const InputError& e)
            {
                // The dual builder knows the mesh, not the file it came from.
                const std::string prefix = e.file() + ": ";
                const std::string what = e.what();
                throw InputError(input, 0,
                                 what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
            }
            primalCounts.edges = dualReport.primalEdges > 0
                                     ? dualReport.primalEdges
                                     : static_cast<long>(primal.edges().size());
            primal = PolyMesh{};
            timer.stop();
            if (baffles && !partitionNotes.empty())
                throw InputError(input, 0, "cannot make baffles: " + partitionNotes.front());
            for (const auto& note : partitionNotes) fmt::print("  warning: {}\n", note);
        }

        timer.start("write");
        FoamWriteOptions writeOptions;
        writeOptions.format = format == "ascii" ? FoamFormat::ascii : FoamFormat::binary;
        writeOptions.compress = compress;
        if (regionMeshes.empty())
        {
            PD_PROFILE("write polyMesh");
            writeFoamMesh(result, caseDir, writeOptions);
        }
        else
            for (std::size_t r = 0; r < regionMeshes.size(); ++r)
            {
                if (regionMeshes[r].nCells() == 0) continue;
                writeOptions.region = regionMeshNames[r];
                writeFoamMesh(regionMeshes[r], caseDir, writeOptions);
                if (!quiet)
                    fmt::print("  region {}: {} cells -> {}/constant/{}/polyMesh\n",
                               regionMeshNames[r], regionMeshes[r].nCells(), caseDir,
                               regionMeshNames[r]);
            }
        if (writeCaseSkeleton(caseDir, regionMeshes.empty() ? std::vector<std::string>{}
                                                            : regionMeshNames) > 0 &&
            !quiet)
            fmt::print("  note: wrote minimal system/ files so OpenFOAM tools can open the case\n");
        if (!dolfynName.empty())
        {
            DolfynOptions dolfynOptions;
            dolfynOptions.binary = dolfynBinary;
            DolfynReport dolfynReport;
            writeDolfyn(result, dolfynName, dolfynOptions, dolfynReport);
            const DolfynMessages messages = describeDolfyn(dolfynReport, dolfynOptions);
            if (!quiet)
                for (const auto& line : messages.notes) fmt::print("  note: {}\n", line);
            for (const auto& line : messages.warnings) fmt::print("  warning: {}\n", line);
        }
        if (!vtkFile.empty())
        {
            writeVtk(result, vtkFile);
            if (!quiet)
                fmt::print("  note: VTK: wrote {} and {}\n", vtkFile, vtkBoundaryPath(vtkFile));
        }
        timer.stop();

        const double volume = noDual ? primalVolume : result.totalVolume();
        fmt::print("\nSummary\n");
        fmt::print("  {:<8s} {:>12s} {:>12s} {:>12s} {:>12s}\n", "", "vertices", "edges", "faces",
                   "solids");
        fmt::print("  {:<8s} {:>12d} {:>12d} {:>12d} {:>12d}\n", "primal", primalCounts.vertices,
                   primalCounts.edges, primalCounts.faces, primalCounts.solids);
        if (!noDual)
        {
            Counts d = countEntities(result, false);
            // The dual is a cell complex of the primal's domain, so both have the same Euler
            // characteristic V - E + F - C and the dual's edge count follows from the other
            // counts (counting edges outright costs as much as building them). Not when the
            // dual changes the domain's topology: baffles cut it open along surfaces, split
            // regions are separate meshes, non-manifold primal edges are pulled apart.
            const bool sameTopology =
                !baffles && regionMeshes.empty() && dualReport.nonManifoldEdges == 0;
            if (sameTopology)
            {
                const long euler = primalCounts.vertices - primalCounts.edges + primalCounts.faces -
                                   primalCounts.solids;
                d.edges = d.vertices + d.faces - d.solids - euler;
            }
            else
                d = countEntities(result, true);
            fmt::print("  {:<8s} {:>12d} {:>12d} {:>12d} {:>12d}\n", "dual", d.vertices, d.edges,
                       d.faces, d.solids);
            fmt::print("  feature edges {}, feature points {}\n", dualReport.featureEdges,
                       dualReport.featurePoints);
            if (dualReport.liftedCapTets > 0)
                fmt::print(
                    "  cap tets (flat, on a curved wall): {} central points lifted off the wall\n",
                    dualReport.liftedCapTets);
            if (dualReport.surfacePoints > 0)
                fmt::print("  internal surfaces: the cells of {} points split into the surfaces' "
                           "two sides\n",
                           dualReport.surfacePoints);
            if (dualReport.badCellsBeforeRepair > 0)
                fmt::print("  repaired {} cells ({} failed the quality limits; {} split at "
                           "re-entrant edges into {} cells, "
                           "{} primal face centres inserted, {} rounds); {} cells still fail\n",
                           dualReport.repairedCells, dualReport.badCellsBeforeRepair,
                           dualReport.splitCells, dualReport.splitPieces,
                           dualReport.insertedFaceCentres, dualReport.repairRounds,
                           dualReport.badCellsAfterRepair);
            else
                fmt::print("  repaired 0 cells (all cells within the quality limits)\n");
            const std::size_t shown = std::min<std::size_t>(dualReport.repairSites.size(), 8);
            for (std::size_t i = 0; i < shown; ++i)
            {
                const auto& site = dualReport.repairSites[i];
                fmt::print("    {} the cell of point {} at ({:.6g} {:.6g} {:.6g})\n",
                           site.split ? "split" : "refined", site.point, site.location.x,
                           site.location.y, site.location.z);
            }
            if (dualReport.repairSites.size() > shown)
                fmt::print("    ... and {} more\n", dualReport.repairSites.size() - shown);
            fmt::print("  max non-orthogonality {:.2f} deg, max skewness {:.3f}\n",
                       dualReport.maxNonOrthogonality, dualReport.maxSkewness);
        }
        fmt::print("  cells {}  faces {}  internal faces {}  points {}  patches {}\n",
                   result.nCells(), result.nFaces(), result.nInternalFaces(), result.nPoints(),
                   result.patches.size());
        if (!result.cellZones.empty() && !noDual)
        {
            fmt::print("  regions {}:", result.cellZones.size());
            for (const Zone& z : result.cellZones)
                fmt::print(" {} ({} cells)", z.name, z.labels.size());
            fmt::print("\n");
            for (const Zone& z : result.faceZones)
                fmt::print("  faceZone {}: {} faces\n", z.name, z.labels.size());
        }
        fmt::print("  volume {:.12g} (primal {:.12g}, relative change {:.6e})\n", volume,
                   primalVolume, primalVolume != 0 ? (volume - primalVolume) / primalVolume : 0.0);
        fmt::print("  time {:.3f} s, peak memory {:.1f} MB\n", timer.total(),
                   peakResidentBytes() / 1048576.0);
        return 0;
    }
    catch (const InputError& e)
    {
        std::cerr << "polyDual: error: " << e.what() << "\n";
        return 1;
    }
    catch (const std::exception& e)
    {
        std::cerr << "polyDual: error: " << e.what() << "\n";
        return 1;
    }
}
