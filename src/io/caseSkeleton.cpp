#include "io/caseSkeleton.hpp"

#include "core/Error.hpp"

#include <filesystem>
#include <fstream>

namespace pd
{

namespace
{
constexpr const char* controlDictText = R"foam(FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      controlDict;
}
// Minimal controlDict written by polyDual so OpenFOAM tools (checkMesh, paraFoam) can open
// the case; replace it with your solver's.
application     checkMesh;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         0;
deltaT          1;
writeControl    timeStep;
writeInterval   1;
purgeWrite      0;
writeFormat     binary;
writePrecision  12;
writeCompression off;
timeFormat      general;
timePrecision   6;
runTimeModifiable false;
)foam";
constexpr const char* fvSchemesText = R"foam(FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      fvSchemes;
}
ddtSchemes { default steadyState; }
gradSchemes { default Gauss linear; }
divSchemes { default none; }
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
)foam";
constexpr const char* fvSolutionText = R"foam(FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      fvSolution;
}
solvers {}
)foam";
} // namespace

int writeCaseSkeleton(const std::string& caseDir, const std::vector<std::string>& regions)
{
    namespace fs = std::filesystem;
    int written = 0;
    // Multi-region tools (checkMesh -region r) read system/<r>/fvSchemes and fvSolution.
    for (const std::string& region : regions)
    {
        const fs::path dir = fs::path(caseDir) / "system" / region;
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw InputError(dir.string(), 0, "cannot create directory: " + ec.message());
        for (const auto& [name, text] :
             {std::pair{"fvSchemes", fvSchemesText}, std::pair{"fvSolution", fvSolutionText}})
        {
            const fs::path path = dir / name;
            if (fs::exists(path)) continue;
            std::ofstream out(path);
            out << text;
            if (!out) throw InputError(path.string(), 0, "cannot write file");
            ++written;
        }
    }
    const fs::path system = fs::path(caseDir) / "system";
    std::error_code ec;
    fs::create_directories(system, ec);
    if (ec) throw InputError(system.string(), 0, "cannot create directory: " + ec.message());
    const std::pair<const char*, const char*> files[] = {{"controlDict", controlDictText},
                                                         {"fvSchemes", fvSchemesText},
                                                         {"fvSolution", fvSolutionText}};
    for (const auto& [name, text] : files)
    {
        const fs::path path = system / name;
        if (fs::exists(path)) continue;
        std::ofstream out(path);
        out << text;
        if (!out) throw InputError(path.string(), 0, "cannot write file");
        ++written;
    }
    return written;
}

} // namespace pd
