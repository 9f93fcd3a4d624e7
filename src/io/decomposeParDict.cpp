#include "io/decomposeParDict.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <sstream>
#include <unistd.h>
#include <vector>

namespace pd
{

namespace fs = std::filesystem;

namespace
{

constexpr const char* marker = "// Written by polyDual -decompose";

// The words of the dictionary's top-level entries, with each ';' a word of its own: comments
// removed and every nested {...} block (FoamFile, *Coeffs) left out.
std::vector<std::string> topLevelWords(const std::string& text)
{
    std::vector<std::string> words;
    std::string word;
    auto endWord = [&]
    {
        if (!word.empty()) words.push_back(std::move(word));
        word.clear();
    };
    int depth = 0;
    for (std::size_t i = 0; i < text.size(); ++i)
    {
        const char c = text[i];
        if (c == '/' && i + 1 < text.size() && text[i + 1] == '/')
        {
            endWord();
            i = std::min(text.find('\n', i), text.size());
            continue;
        }
        if (c == '/' && i + 1 < text.size() && text[i + 1] == '*')
        {
            endWord();
            const std::size_t end = text.find("*/", i + 2);
            i = end == std::string::npos ? text.size() : end + 1;
            continue;
        }
        if (c == '{' || c == '}')
        {
            endWord();
            depth = c == '{' ? depth + 1 : std::max(depth - 1, 0);
            if (c == '}' && depth == 0) words.emplace_back(";"); // a block ends its entry
            continue;
        }
        if (depth > 0) continue;
        if (std::isspace(static_cast<unsigned char>(c)) || c == ';')
        {
            endWord();
            if (c == ';') words.emplace_back(";");
        }
        else
            word.push_back(c);
    }
    endWord();
    return words;
}

// The value of the top-level entry `key value;`, or nothing.
std::optional<std::string> entryValue(const std::vector<std::string>& words, const std::string& key)
{
    for (std::size_t i = 0; i + 2 < words.size(); ++i)
        if (words[i] == key && (i == 0 || words[i - 1] == ";") && words[i + 2] == ";")
            return words[i + 1];
    return std::nullopt;
}

} // namespace

std::optional<DecomposeParSettings> readDecomposeParDict(const std::string& caseDir)
{
    const fs::path path = fs::path(caseDir) / "system" / "decomposeParDict";
    std::ifstream in(path);
    if (!in) return std::nullopt;
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::vector<std::string> words = topLevelWords(buffer.str());
    DecomposeParSettings settings;
    settings.writtenByPolyDual = buffer.str().find(marker) != std::string::npos;
    const auto n = entryValue(words, "numberOfSubdomains");
    if (!n || n->empty() ||
        !std::all_of(n->begin(), n->end(), [](unsigned char c) { return std::isdigit(c) != 0; }))
        throw InputError(path.string(), 0, "no 'numberOfSubdomains N;' entry");
    settings.numberOfSubdomains = static_cast<label>(std::stol(*n));
    if (const auto method = entryValue(words, "method")) settings.method = *method;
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
