#include "io/caseSkeleton.hpp"

#include "core/Error.hpp"

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <utility>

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

namespace
{

// Writes each (name, text) into dir unless the file exists; returns how many were written.
int writeMissing(const std::filesystem::path& dir,
                 std::initializer_list<std::pair<const char*, const char*>> files)
{
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(dir.string(), 0, "cannot create directory: " + ec.message());
    int written = 0;
    for (const auto& [name, text] : files)
    {
        const std::filesystem::path path = dir / name;
        if (std::filesystem::exists(path)) continue;
        std::ofstream out(path);
        out << text;
        if (!out) throw InputError(path.string(), 0, "cannot write file");
        ++written;
    }
    return written;
}

} // namespace

int writeCaseSkeleton(const std::string& caseDir, const std::vector<std::string>& regions)
{
    const std::filesystem::path system = std::filesystem::path(caseDir) / "system";
    int written = 0;
    // Multi-region tools (checkMesh -region r) read system/<r>/fvSchemes and fvSolution.
    for (const std::string& region : regions)
        written += writeMissing(system / region,
                                {{"fvSchemes", fvSchemesText}, {"fvSolution", fvSolutionText}});
    written += writeMissing(system, {{"controlDict", controlDictText},
                                     {"fvSchemes", fvSchemesText},
                                     {"fvSolution", fvSolutionText}});
    return written;
}

} // namespace pd
