// checkPolyMesh: checkMesh's checks (OpenFOAM v1912 formulas and thresholds) plus polyhedral
// ones on any polyMesh. Exit 0 when the mesh passes, 1 when a counted check fails or the mesh
// cannot be read, 2 on bad usage.
#include "check/meshCheckReport.hpp"
#include "common/help.hpp"
#include "common/startUp.hpp"
#include "core/Error.hpp"
#include "io/foamMesh.hpp"

#include <boost/program_options.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace po = boost::program_options;
namespace fs = std::filesystem;

int main(int argc, char* argv[])
{
    pd::applyRuntimeSettings(argv);
    std::string caseDir = ".", jsonFile;
    bool allGeometry = false, allTopology = false, writeSets = false;
    const pd::HelpText help{
        "checkPolyMesh [OPTIONS]",
        "Checks <dir>/constant/polyMesh as OpenFOAM's checkMesh does (v1912's formulas and "
        "thresholds), plus polyhedral checks.",
        {{"0", "mesh OK"},
         {"1", "a counted check failed, or the mesh cannot be read"},
         {"2", "bad usage"}}};
    po::options_description options;
    options.add_options()("help,h", "print this help and exit")(
        "version", "print the version and the git commit and exit")(
        "case", po::value(&caseDir)->default_value(".")->value_name("dir"),
        "case directory (or a polyMesh directory)")("allGeometry", po::bool_switch(&allGeometry),
                                                    "also the -allGeometry checks of checkMesh")(
        "allTopology", po::bool_switch(&allTopology), "also the -allTopology checks of checkMesh")(
        "json", po::value(&jsonFile)->value_name("file"),
        "write every figure, offending id, patch and zone to <file> as JSON")(
        "writeSets", po::bool_switch(&writeSets),
        "write the offending cells to <dir>/postProcessing/checkPolyMesh/offendingCells.vtu "
        "(ParaView)");
    po::variables_map vm;
    try
    {
        po::store(po::command_line_parser(argc, argv)
                      .options(options)
                      .style(pd::commandLineStyle())
                      .run(),
                  vm);
        if (vm.count("help"))
        {
            pd::printHelp(std::cout, help, options);
            return 0;
        }
        if (vm.count("version"))
        {
            std::cout << pd::versionLine("checkPolyMesh") << "\n";
            return 0;
        }
        po::notify(vm);
    }
    catch (const po::error& e)
    {
        std::fprintf(stderr, "checkPolyMesh: %s (see checkPolyMesh -help)\n", e.what());
        return 2;
    }

    try
    {
        std::cout << "Create mesh from " << caseDir << "\n\n";
        if (allTopology) std::cout << "Enabling all (cell, face, edge, point) topology checks.\n\n";
        if (allGeometry) std::cout << "Enabling all geometry checks.\n\n";
        const pd::PolyMesh mesh = pd::readFoamMesh(caseDir);
        const pd::check::MeshCheckResult result =
            pd::check::runMeshChecks(mesh, {allGeometry, allTopology});
        std::cout << result.text;
        if (!jsonFile.empty())
        {
            pd::check::writeCheckJson(result, jsonFile);
            std::cout << "Wrote " << jsonFile << "\n";
        }
        if (writeSets)
        {
            const fs::path dir = fs::path(caseDir) / "postProcessing" / "checkPolyMesh";
            fs::create_directories(dir);
            const fs::path file = dir / "offendingCells.vtu";
            const pd::label n = pd::check::writeOffendingCellsVtu(mesh, result, file.string());
            std::cout << "Wrote " << n << " offending cells to " << file.string() << "\n";
        }
        std::cout << "\nEnd\n";
        return result.ok() ? 0 : 1;
    }
    catch (const pd::InputError& e)
    {
        std::fprintf(stderr, "checkPolyMesh: %s\n", e.what());
        return 1;
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "checkPolyMesh: %s\n", e.what());
        return 1;
    }
}
