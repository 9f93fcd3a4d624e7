#include "io/decomposeParDict.hpp"

#include "core/Error.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <regex>
#include <sstream>
#include <unistd.h>

namespace pd
{

namespace fs = std::filesystem;

namespace
{

constexpr const char* marker = "// Written by polyDual -decompose";

// The text with comments removed and every nested {...} block (FoamFile, *Coeffs) blanked out,
// so only top-level entries remain.
std::string topLevelText(std::string text)
{
    text = std::regex_replace(text, std::regex(R"(/\*[\s\S]*?\*/|//[^\n]*)"), " ");
    std::string out;
    int depth = 0;
    for (char c : text)
    {
        if (c == '{') ++depth;
        if (depth == 0) out.push_back(c);
        if (c == '}' && depth > 0) --depth;
    }
    return out;
}

} // namespace

std::optional<DecomposeParSettings> readDecomposeParDict(const std::string& caseDir)
{
    const fs::path path = fs::path(caseDir) / "system" / "decomposeParDict";
    std::ifstream in(path);
    if (!in) return std::nullopt;
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = topLevelText(buffer.str());
    DecomposeParSettings settings;
    settings.writtenByPolyDual = buffer.str().find(marker) != std::string::npos;
    std::smatch m;
    if (!std::regex_search(text, m, std::regex(R"((^|[\s;])numberOfSubdomains\s+(\d+)\s*;)")))
        throw InputError(path.string(), 0, "no 'numberOfSubdomains N;' entry");
    settings.numberOfSubdomains = static_cast<label>(std::stol(m[2].str()));
    if (std::regex_search(text, m, std::regex(R"((^|[\s;])method\s+(\w+)\s*;)")))
        settings.method = m[2].str();
    return settings;
}

void writeDecomposeParDict(const std::string& caseDir, label nProcs, const std::string& note)
{
    const fs::path system = fs::path(caseDir) / "system";
    fs::create_directories(system);
    const fs::path path = system / "decomposeParDict";
    const fs::path temporary = system / (".decomposeParDict.writing." + std::to_string(::getpid()));
    {
        std::ofstream out(temporary);
        out << fmt::format(R"(FoamFile
{{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      decomposeParDict;
}}
{}: {}.
// The processor directories hold that partition; method manual reads it back from
// constant/cellDecomposition, so decomposePar (e.g. decomposePar -fields) agrees with them.

numberOfSubdomains {};

method          manual;

manualCoeffs
{{
    dataFile    "cellDecomposition";
}}
)",
                           marker, note, nProcs);
        if (!out) throw InputError(temporary.string(), 0, "cannot write file");
    }
    fs::rename(temporary, path);
}

void writeCellDecomposition(const std::string& caseDir, const std::string& region,
                            const std::vector<label>& cellProc, const FoamWriteOptions& options)
{
    fs::path dir = fs::path(caseDir) / "constant";
    if (!region.empty()) dir /= region;
    fs::create_directories(dir);
    const fs::path temporary = dir / (".cellDecomposition.writing." + std::to_string(::getpid()));
    FoamWriteOptions plain = options;
    plain.compress = false; // decomposePar's manual method reads it uncompressed only
    writeLabelList(temporary.string(), cellProc, plain, "cellDecomposition", "constant");
    fs::rename(temporary, dir / "cellDecomposition");
}

} // namespace pd
