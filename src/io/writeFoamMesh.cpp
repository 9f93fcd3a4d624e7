#include "io/foamMesh.hpp"

#include "core/Error.hpp"
#include "core/Threads.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>
#include <zlib.h>

namespace pd
{

namespace fs = std::filesystem;

namespace
{

// An output file that is plain or gzip-compressed.
class OutFile
{
  public:
    OutFile(const std::string& path, bool compress)
        : path_(compress ? path + ".gz" : path), compress_(compress)
    {
        if (compress_)
        {
            gz_ = gzopen(path_.c_str(), "wb6");
            if (!gz_) throw InputError(path_, 0, "cannot create file");
            gzbuffer(gz_, 1 << 20);
        }
        else
        {
            file_ = std::fopen(path_.c_str(), "wb");
            if (!file_) throw InputError(path_, 0, "cannot create file");
        }
    }
    ~OutFile()
    {
        if (gz_) gzclose(gz_);
        if (file_) std::fclose(file_);
    }
    void write(const void* data, std::size_t n)
    {
        if (n == 0) return;
        if (compress_)
        {
            const char* p = static_cast<const char*>(data);
            while (n > 0)
            {
                const unsigned chunk = static_cast<unsigned>(std::min<std::size_t>(n, 1u << 30));
                if (gzwrite(gz_, p, chunk) != static_cast<int>(chunk))
                    throw InputError(path_, 0, "write error");
                p += chunk;
                n -= chunk;
            }
        }
        else if (std::fwrite(data, 1, n, file_) != n)
            throw InputError(path_, 0, "write error (disk full?)");
    }
    void write(const fmt::memory_buffer& b) { write(b.data(), b.size()); }
    void close()
    {
        bool ok = true;
        if (gz_) ok = gzclose(gz_) == Z_OK;
        if (file_) ok = std::fclose(file_) == 0;
        gz_ = nullptr;
        file_ = nullptr;
        if (!ok) throw InputError(path_, 0, "error closing file");
    }

  private:
    std::string path_;
    bool compress_;
    gzFile gz_ = nullptr;
    FILE* file_ = nullptr;
};

void header(fmt::memory_buffer& b, FoamFormat format, const char* cls, const char* object,
            const std::string& note = "", const char* location = "constant/polyMesh")
{
    fmt::format_to(
        std::back_inserter(b),
        "/*--------------------------------*- C++ -*----------------------------------*\\\n"
        "  =========                 |\n"
        "  \\\\      /  F ield         | polyDual: polyhedral dual meshes for OpenFOAM\n"
        "   \\\\    /   O peration     |\n"
        "    \\\\  /    A nd           |\n"
        "     \\\\/     M anipulation  |\n"
        "\\*---------------------------------------------------------------------------*/\n"
        "FoamFile\n{{\n    version     2.0;\n    format      {};\n",
        format == FoamFormat::binary ? "binary" : "ascii");
    if (format == FoamFormat::binary)
        fmt::format_to(std::back_inserter(b), "    arch        \"LSB;label=32;scalar=64\";\n");
    fmt::format_to(std::back_inserter(b), "    class       {};\n", cls);
    if (!note.empty()) fmt::format_to(std::back_inserter(b), "    note        \"{}\";\n", note);
    fmt::format_to(
        std::back_inserter(b),
        "    location    \"{}\";\n    object      {};\n}}\n"
        "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n",
        location, object);
}

constexpr std::size_t flushSize = 1 << 22;

void flushIfLarge(OutFile& out, fmt::memory_buffer& b)
{
    if (b.size() >= flushSize)
    {
        out.write(b);
        b.clear();
    }
}

// ASCII lists are formatted in parallel: rounds of one block of items per thread, each into its
// own buffer, written in order (so the file is the same whatever the thread count).
template <class Format>
void formatInBlocks(OutFile& out, fmt::memory_buffer& b, std::size_t n, Format format)
{
    out.write(b);
    b.clear();
    // A few hundred KB of text per thread and round: larger blocks are no faster, only more
    // resident buffer (bench/MEASUREMENTS.md).
    constexpr std::size_t blockItems = 1 << 13;
    const int nThreads = n < 4 * blockItems ? 1 : std::max(1, omp_get_max_threads());
    std::vector<fmt::memory_buffer> buffers(static_cast<std::size_t>(nThreads));
    for (std::size_t roundStart = 0; roundStart < n;
         roundStart += blockItems * static_cast<std::size_t>(nThreads))
    {
#pragma omp parallel for schedule(static, 1) num_threads(nThreads)
        for (int t = 0; t < nThreads; ++t)
        {
            fmt::memory_buffer& buffer = buffers[static_cast<std::size_t>(t)];
            buffer.clear();
            const std::size_t first = roundStart + static_cast<std::size_t>(t) * blockItems;
            const std::size_t last = std::min(n, first + blockItems);
            for (std::size_t i = first; i < last; ++i) format(buffer, i);
        }
        for (const auto& buffer : buffers) out.write(buffer);
    }
}

// A label and a newline, without fmt's format-string machinery (the bulk of owner/neighbour).
inline void labelLine(fmt::memory_buffer& b, label v)
{
    const fmt::format_int s(v);
    b.append(s.data(), s.data() + s.size());
    b.push_back('\n');
}

template <class T>
void binaryList(OutFile& out, fmt::memory_buffer& b, const T* data, std::size_t n)
{
    fmt::format_to(std::back_inserter(b), "\n{}\n", n);
    if (n > 0)
    {
        b.push_back('(');
        out.write(b);
        b.clear();
        out.write(data, n * sizeof(T));
        b.push_back(')');
    }
    b.push_back('\n');
}

void labelListFile(const std::string& path, const std::vector<label>& list,
                   const FoamWriteOptions& opt, const char* object, const std::string& note,
                   const char* location = "constant/polyMesh")
{
    OutFile out(path, opt.compress);
    fmt::memory_buffer b;
    header(b, opt.format, "labelList", object, note, location);
    if (opt.format == FoamFormat::binary)
        binaryList(out, b, list.data(), list.size());
    else
    {
        fmt::format_to(std::back_inserter(b), "\n{}\n(\n", list.size());
        formatInBlocks(out, b, list.size(),
                       [&](fmt::memory_buffer& buf, std::size_t i) { labelLine(buf, list[i]); });
        b.append(std::string_view(")\n"));
    }
    b.append(std::string_view(
        "\n\n// ************************************************************************* //\n"));
    out.write(b);
    out.close();
}

void writePoints(const PolyMesh& mesh, const std::string& dir, const FoamWriteOptions& opt)
{
    OutFile out(dir + "/points", opt.compress);
    fmt::memory_buffer b;
    header(b, opt.format, "vectorField", "points");
    if (opt.format == FoamFormat::binary)
    {
        static_assert(sizeof(Vec3) == 3 * sizeof(double));
        binaryList(out, b, mesh.points.data(), mesh.points.size());
    }
    else
    {
        fmt::format_to(std::back_inserter(b), "\n{}\n(\n", mesh.points.size());
        formatInBlocks(out, b, mesh.points.size(),
                       [&](fmt::memory_buffer& buf, std::size_t i)
                       {
                           // Shortest round-trip representation: reading back gives the same
                           // doubles.
                           const Vec3& p = mesh.points[i];
                           fmt::format_to(std::back_inserter(buf), "({} {} {})\n", p.x, p.y, p.z);
                       });
        b.append(std::string_view(")\n"));
    }
    b.append(std::string_view(
        "\n\n// ************************************************************************* //\n"));
    out.write(b);
    out.close();
}

void writeFaces(const PolyMesh& mesh, const std::string& dir, const FoamWriteOptions& opt)
{
    OutFile out(dir + "/faces", opt.compress);
    fmt::memory_buffer b;
    if (opt.format == FoamFormat::binary)
    {
        header(b, opt.format, "faceCompactList", "faces");
        binaryList(out, b, mesh.faces.offsets.data(), mesh.faces.offsets.size());
        binaryList(out, b, mesh.faces.values.data(), mesh.faces.values.size());
    }
    else
    {
        header(b, opt.format, "faceList", "faces");
        const label n = mesh.nFaces();
        fmt::format_to(std::back_inserter(b), "\n{}\n(\n", n);
        formatInBlocks(out, b, static_cast<std::size_t>(n),
                       [&](fmt::memory_buffer& buf, std::size_t f)
                       {
                           // "k(v0 v1 ...)" by hand: fmt::join's per-item formatting dominates
                           // otherwise.
                           const auto face = mesh.faces[static_cast<label>(f)];
                           const fmt::format_int k(face.size());
                           buf.append(k.data(), k.data() + k.size());
                           buf.push_back('(');
                           for (std::size_t i = 0; i < face.size(); ++i)
                           {
                               if (i > 0) buf.push_back(' ');
                               const fmt::format_int v(face[i]);
                               buf.append(v.data(), v.data() + v.size());
                           }
                           buf.append(std::string_view(")\n"));
                       });
        b.append(std::string_view(")\n"));
    }
    b.append(std::string_view(
        "\n\n// ************************************************************************* //\n"));
    out.write(b);
    out.close();
}

void writeBoundary(const PolyMesh& mesh, const std::string& dir)
{
    // The boundary dictionary stays uncompressed ASCII whatever the mesh format, so users can
    // edit patch types in place (OpenFOAM accepts mixed formats per file).
    OutFile out(dir + "/boundary", false);
    fmt::memory_buffer b;
    header(b, FoamFormat::ascii, "polyBoundaryMesh", "boundary");
    fmt::format_to(std::back_inserter(b), "{}\n(\n", mesh.patches.size());
    for (const Patch& p : mesh.patches)
    {
        fmt::format_to(std::back_inserter(b), "    {}\n    {{\n        type            {};\n",
                       p.name, p.type);
        std::vector<std::string> groups = p.inGroups;
        if (groups.empty() && p.type == "wall") groups.push_back("wall");
        if (!groups.empty())
            fmt::format_to(std::back_inserter(b), "        inGroups        List<word> {}({});\n",
                           groups.size(), fmt::join(groups, " "));
        fmt::format_to(std::back_inserter(b),
                       "        nFaces          {};\n        startFace       {};\n", p.size,
                       p.start);
        for (const auto& [key, value] : p.entries)
            fmt::format_to(std::back_inserter(b), "        {:<15s} {};\n", key, value);
        b.append(std::string_view("    }\n"));
    }
    b.append(std::string_view(
        ")\n\n// ************************************************************************* //\n"));
    out.write(b);
    out.close();
}

void writeZones(const std::vector<Zone>& zones, const std::string& path, const char* cls,
                bool faceZone)
{
    // Zones are written ASCII whatever the mesh format (they are small and List<bool> has no
    // portable binary layout).
    OutFile out(path, false);
    fmt::memory_buffer b;
    header(b, FoamFormat::ascii, cls, faceZone ? "faceZones" : "cellZones");
    fmt::format_to(std::back_inserter(b), "{}\n(\n", zones.size());
    for (const Zone& z : zones)
    {
        fmt::format_to(std::back_inserter(b), "{}\n{{\n    type {};\n{} List<label> {}\n(\n",
                       z.name, faceZone ? "faceZone" : "cellZone",
                       faceZone ? "faceLabels" : "cellLabels", z.labels.size());
        for (label v : z.labels) fmt::format_to(std::back_inserter(b), "{}\n", v);
        b.append(std::string_view(")\n;\n"));
        if (faceZone)
        {
            fmt::format_to(std::back_inserter(b), "flipMap List<bool> {}\n(\n", z.labels.size());
            for (std::size_t i = 0; i < z.labels.size(); ++i)
                fmt::format_to(std::back_inserter(b), "{}\n",
                               i < z.flipMap.size() && z.flipMap[i] ? 1 : 0);
            b.append(std::string_view(")\n;\n"));
        }
        b.append(std::string_view("}\n"));
        flushIfLarge(out, b);
    }
    b.append(std::string_view(
        ")\n\n// ************************************************************************* //\n"));
    out.write(b);
    out.close();
}

} // namespace

void writeLabelList(const std::string& path, const std::vector<label>& list,
                    const FoamWriteOptions& options, const std::string& object,
                    const std::string& location)
{
    const std::string name = object.empty() ? fs::path(path).filename().string() : object;
    labelListFile(path, list, options, name.c_str(), "", location.c_str());
}

void writeFoamMeshFiles(const PolyMesh& mesh, const std::string& dir, const FoamWriteOptions& opt)
{
    const std::string note =
        fmt::format("nPoints:{}  nCells:{}  nFaces:{}  nInternalFaces:{}", mesh.nPoints(),
                    mesh.nCells(), mesh.nFaces(), mesh.nInternalFaces());
    // Two groups of files of about the same size (the faces; the points and the rest). Binary
    // or compressed, each file is one thread's work (a copy into the page cache, or zlib), so
    // the groups go to two threads. Plain ASCII keeps one file at a time: its lists are
    // formatted by all threads (formatInBlocks).
    auto pointsAndTheRest = [&]
    {
        writePoints(mesh, dir, opt);
        labelListFile(dir + "/owner", mesh.owner, opt, "owner", note);
        writeBoundary(mesh, dir);
        if (!mesh.cellZones.empty())
            writeZones(mesh.cellZones, dir + "/cellZones", "regIOobject", false);
        if (!mesh.faceZones.empty())
            writeZones(mesh.faceZones, dir + "/faceZones", "regIOobject", true);
    };
    auto faces = [&]
    {
        writeFaces(mesh, dir, opt);
        labelListFile(dir + "/neighbour", mesh.neighbour, opt, "neighbour", note);
    };
    const bool oneFileAtATime = opt.format == FoamFormat::ascii && !opt.compress;
    if (oneFileAtATime || !worthThreads(mesh.nFaces()))
    {
        pointsAndTheRest();
        faces();
        return;
    }
    std::exception_ptr failed[2];
#pragma omp parallel sections if (omp_get_max_threads() > 1)
    {
#pragma omp section
        try
        {
            pointsAndTheRest();
        }
        catch (...)
        {
            failed[0] = std::current_exception();
        }
#pragma omp section
        try
        {
            faces();
        }
        catch (...)
        {
            failed[1] = std::current_exception();
        }
    }
    for (const std::exception_ptr& e : failed)
        if (e) std::rethrow_exception(e);
}

namespace
{

// Removes the temporary directories of writers that were killed (their process is gone).
void removeLeftovers(const fs::path& constant)
{
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(constant, ec))
    {
        const std::string name = entry.path().filename().string();
        for (const char* prefix : {".polyMesh.writing.", ".polyMesh.old."})
        {
            const std::string p(prefix);
            if (name.rfind(p, 0) != 0) continue;
            const long pid = std::strtol(name.c_str() + p.size(), nullptr, 10);
            if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
                fs::remove_all(entry.path(), ec);
        }
    }
}

} // namespace

void writeFoamMesh(const PolyMesh& mesh, const std::string& caseDir, const FoamWriteOptions& opt)
{
    const fs::path constant = opt.region.empty() ? fs::path(caseDir) / "constant"
                                                 : fs::path(caseDir) / "constant" / opt.region;
    const fs::path target = constant / "polyMesh";
    std::error_code ec;
    fs::create_directories(constant, ec);
    if (ec) throw InputError(constant.string(), 0, "cannot create directory: " + ec.message());
    const std::string tag = std::to_string(::getpid());
    const fs::path temporary = constant / (".polyMesh.writing." + tag);
    const fs::path old = constant / (".polyMesh.old." + tag);
    removeLeftovers(constant);
    fs::remove_all(temporary, ec);
    fs::create_directory(temporary, ec);
    if (ec) throw InputError(temporary.string(), 0, "cannot create directory: " + ec.message());
    try
    {
        writeFoamMeshFiles(mesh, temporary.string(), opt);
    }
    catch (...)
    {
        fs::remove_all(temporary, ec);
        throw;
    }
    // Swap the new mesh in; anything else the old directory held (sets, zones) goes with it.
    // The exchange is atomic (renameat2), so a kill at any moment leaves one complete mesh in
    // place; file systems without it get two renames and a tiny window.
    if (!fs::exists(target))
        fs::rename(temporary, target);
    else if (::renameat2(AT_FDCWD, temporary.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) ==
             0)
        fs::remove_all(temporary, ec); // now the old mesh
    else
    {
        fs::rename(target, old);
        fs::rename(temporary, target);
        fs::remove_all(old, ec);
    }
}

} // namespace pd
