// Fuzz targets for the readers, one per PD_FUZZ_TARGET_<name> definition: msh (Gmsh 2.2/4.1,
// ASCII and binary), netgenVol, netgenNeutral, polyMesh (ASCII/binary, plain or gzip). Each
// input goes through what polyDual does with a file: read, convert to face addressing and, for
// small meshes, build the dual. Clear input errors (pd::InputError, pd::TopologyError) are the
// expected outcome; anything else (another exception, a sanitizer report, a hang) is a finding.
#include "core/Error.hpp"
#include "dual/DualMesh.hpp"
#include "io/readMesh.hpp"
#include "mesh/Addressing.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <unistd.h>
#include <vector>
#include <zlib.h>

namespace
{

namespace fs = std::filesystem;

// A scratch directory per process, in memory when /dev/shm exists; removed at exit.
struct ScratchDirectory
{
    fs::path path;
    ScratchDirectory()
    {
        const fs::path base =
            fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
        path = base / ("polyDual-fuzz-" + std::to_string(::getpid()));
        fs::create_directories(path);
    }
    ~ScratchDirectory()
    {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
};

const fs::path& scratch()
{
    static const ScratchDirectory dir;
    return dir.path;
}

void writeFile(const fs::path& path, std::string_view bytes, bool gzip)
{
    if (gzip)
    {
        gzFile out = gzopen(path.c_str(), "wb1");
        if (!out) return;
        if (bytes.size()) gzwrite(out, bytes.data(), static_cast<unsigned>(bytes.size()));
        gzclose(out);
        return;
    }
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return; // the input names a file that cannot be made: nothing to read
    if (bytes.size()) std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
}

// Reads `path` as polyDual would and, when it is a small valid mesh, builds its dual.
void convert(const std::string& path)
{
    try
    {
        pd::InputReport report;
        pd::PolyMesh primal = pd::readMesh(path, report);
        if (report.kind == pd::InputKind::foamPolyMesh) pd::checkPrimalTopology(primal, path);
        pd::removeUnusedPoints(primal);
        if (primal.nCells() > 5000) return; // big meshes are the bench's business, not the fuzzer's
        pd::DualReport dualReport;
        pd::buildDualMesh(primal, pd::DualOptions{}, dualReport);
    }
    catch (const pd::InputError& e)
    {
        static const bool verbose = std::getenv("PD_FUZZ_VERBOSE") != nullptr;
        if (verbose) std::printf("  input error: %s\n", e.what());
    }
    catch (const pd::TopologyError& e)
    {
        static const bool verbose = std::getenv("PD_FUZZ_VERBOSE") != nullptr;
        if (verbose) std::printf("  topology error: %s\n", e.what());
    }
}

#if defined(PD_FUZZ_TARGET_polyMesh)
// The input is a polyMesh directory: its files separated by lines "@@ <name>", e.g.
// "@@ points\n...\n@@ faces\n...". A name ending in .gz is gzip-compressed on the way (so the
// mutations act on the content and the gzip path is exercised); "@@ raw <name>" writes the
// bytes as they are (a .gz that may not be gzip).
void fuzzPolyMesh(std::string_view input)
{
    const fs::path dir = scratch() / "case" / "constant" / "polyMesh";
    fs::remove_all(scratch() / "case");
    fs::create_directories(dir);
    std::size_t at = 0;
    while (at < input.size())
    {
        const std::size_t head = input.find("@@ ", at);
        if (head == std::string_view::npos) break;
        const std::size_t nameEnd = input.find('\n', head);
        if (nameEnd == std::string_view::npos) break;
        std::string name(input.substr(head + 3, nameEnd - head - 3));
        const std::size_t next = input.find("\n@@ ", nameEnd);
        const std::string_view body = input.substr(
            nameEnd + 1, (next == std::string_view::npos ? input.size() : next + 1) - nameEnd - 1);
        at = next == std::string_view::npos ? input.size() : next + 1;
        bool raw = false;
        if (name.rfind("raw ", 0) == 0)
        {
            raw = true;
            name = name.substr(4);
        }
        const bool plain = std::all_of(name.begin(), name.end(),
                                       [](char c) {
                                           return std::isalnum(static_cast<unsigned char>(c)) ||
                                                  c == '.' || c == '_';
                                       });
        if (name.empty() || !plain || name.size() > 32 || name[0] == '.') continue;
        const bool gzip = !raw && name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0;
        writeFile(dir / name, body, gzip);
    }
    convert((scratch() / "case").string());
}
#endif

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string_view input(reinterpret_cast<const char*>(data), size);
#if defined(PD_FUZZ_TARGET_polyMesh)
    fuzzPolyMesh(input);
#else
#if defined(PD_FUZZ_TARGET_msh)
    const char* name = "input.msh";
#elif defined(PD_FUZZ_TARGET_netgenVol)
    const char* name = "input.vol";
#elif defined(PD_FUZZ_TARGET_netgenNeutral)
    const char* name = "input.neu";
#else
#error "define PD_FUZZ_TARGET_<msh|netgenVol|netgenNeutral|polyMesh>"
#endif
    const fs::path path = scratch() / name;
    writeFile(path, input, false);
    convert(path.string());
#endif
    return 0;
}
