#include "io/writeProcessorMeshes.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string_view>
#include <unistd.h>

namespace pd
{

namespace fs = std::filesystem;

std::string processorStagingDirectory(const std::string& caseDir, label p)
{
    return (fs::path(caseDir) /
            (".processor" + std::to_string(p) + ".writing." + std::to_string(::getpid())))
        .string();
}

void writeProcessorMesh(const ProcessorMesh& processor, const std::string& processorDir,
                        const FoamWriteOptions& options)
{
    fs::path dir = fs::path(processorDir) / "constant";
    if (!options.region.empty()) dir /= options.region;
    dir /= "polyMesh";
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw InputError(dir.string(), 0, "cannot create directory: " + ec.message());
    writeFoamMeshFiles(processor.mesh, dir.string(), options);
    writeLabelList((dir / "pointProcAddressing").string(), processor.pointProcAddressing, options);
    writeLabelList((dir / "faceProcAddressing").string(), processor.faceProcAddressing, options);
    writeLabelList((dir / "cellProcAddressing").string(), processor.cellProcAddressing, options);
    writeLabelList((dir / "boundaryProcAddressing").string(), processor.boundaryProcAddressing,
                   options);
}

void installProcessorDirectories(const std::string& caseDir, label nProcs)
{
    // "processor<digits>", as decomposePar names them.
    auto isProcessorName = [](const std::string& name)
    {
        constexpr std::string_view prefix = "processor";
        return name.size() > prefix.size() && name.starts_with(prefix) &&
               std::all_of(name.begin() + prefix.size(), name.end(),
                           [](unsigned char c) { return std::isdigit(c) != 0; });
    };
    const std::string tag = std::to_string(::getpid());
    std::vector<fs::path> old;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(caseDir))
        if (entry.is_directory() && isProcessorName(entry.path().filename().string()))
            old.push_back(entry.path());
    // Out of the way first (a rename each), then the new ones in, then the old ones deleted.
    for (std::size_t i = 0; i < old.size(); ++i)
    {
        const fs::path aside =
            fs::path(caseDir) / (".processor.old." + tag + "." + std::to_string(i));
        fs::rename(old[i], aside);
        old[i] = aside;
    }
    for (label p = 0; p < nProcs; ++p)
        fs::rename(processorStagingDirectory(caseDir, p),
                   fs::path(caseDir) / ("processor" + std::to_string(p)));
    for (const fs::path& dir : old) fs::remove_all(dir, ec);
}

void removeProcessorStaging(const std::string& caseDir, label nProcs)
{
    std::error_code ec;
    for (label p = 0; p < nProcs; ++p) fs::remove_all(processorStagingDirectory(caseDir, p), ec);
}

} // namespace pd
