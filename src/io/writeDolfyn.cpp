#include "io/writeDolfyn.hpp"

#include "mesh/cellShapes.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace pd
{

namespace
{

namespace fs = std::filesystem;

constexpr int dolfynVersion = 527;
constexpr int stockFaceVertices = 4;
constexpr int stockBinaryFaces = 12; // CFace(Ncel,12)
constexpr int stockAsciiFaces = 10;  // '(12(i8,1x))' holds i, NFaces and 10 faces
constexpr std::size_t regionNameLength = 32;

// A Fortran 'i8' field: values beyond 8 characters would run into the next field.
long i8(long v)
{
    if (v > 99'999'999 || v < -9'999'999)
        throw std::runtime_error("DOLFYN: number " + std::to_string(v) +
                                 " does not fit an i8 field");
    return v;
}

// A real for '1pe16.9': a decimal point and an exponent always (../shared/formats/dolfyn.md), two
// exponent digits (Fortran drops the 'E' for three), so magnitudes below 1e-99 are written as zero.
double e16(double v)
{
    if (!std::isfinite(v) || std::abs(v) >= 1e99)
        throw std::runtime_error("DOLFYN: value " + std::to_string(v) + " cannot be written");
    return std::abs(v) < 1e-99 ? 0.0 : v;
}

// Geometry the DOLFYN solver reads, by the formulas of ../shared/formats/dolfyn.md.
struct DolfynGeometry
{
    std::vector<Vec3> cellCentre;     // (nCells) vertex average
    std::vector<Vec3> faceCentre;     // (nFaces) vertex average
    std::vector<double> lambda;       // (nFaces) d1/(d1+d2), -1 on boundary faces
    std::vector<double> wallDistance; // (nBoundaryFaces) n̂·(xf - xP)
};

DolfynGeometry dolfynGeometry(const PolyMesh& mesh)
{
    DolfynGeometry g;
    const labelCompactList& cellPoints = mesh.cellPoints();
    g.cellCentre.resize(mesh.nCells());
    for (label c = 0; c < mesh.nCells(); ++c)
    {
        Vec3 sum;
        for (label p : cellPoints[c]) sum += mesh.points[p];
        g.cellCentre[c] = sum / static_cast<double>(cellPoints.rowSize(c));
    }
    g.faceCentre.resize(mesh.nFaces());
    for (label f = 0; f < mesh.nFaces(); ++f)
    {
        Vec3 sum;
        for (label p : mesh.faces[f]) sum += mesh.points[p];
        g.faceCentre[f] = sum / static_cast<double>(mesh.faces.rowSize(f));
    }
    const auto& S = mesh.faceAreas();
    g.lambda.assign(mesh.nFaces(), -1.0);
    for (label f = 0; f < mesh.nInternalFaces(); ++f)
    {
        const Vec3 n = normalised(S[f]);
        const double d1 = dot(n, g.faceCentre[f] - g.cellCentre[mesh.owner[f]]);
        const double d2 = dot(n, g.cellCentre[mesh.neighbour[f]] - g.faceCentre[f]);
        g.lambda[f] = d1 + d2 != 0 ? d1 / (d1 + d2) : 0.5;
    }
    g.wallDistance.resize(mesh.nBoundaryFaces());
    for (label f = mesh.nInternalFaces(); f < mesh.nFaces(); ++f)
        g.wallDistance[f - mesh.nInternalFaces()] =
            dot(normalised(S[f]), g.faceCentre[f] - g.cellCentre[mesh.owner[f]]);
    return g;
}

// DOLFYN's fluid table id of each cell: 1 + its first cellZone, nZones + 1 outside every zone
// (1 for all cells when there are no zones).
std::vector<int> cellTableIds(const PolyMesh& mesh)
{
    const int unzoned = static_cast<int>(mesh.cellZones.size()) + 1;
    std::vector<int> ctid(mesh.nCells(), unzoned);
    for (std::size_t z = mesh.cellZones.size(); z-- > 0;)
        for (label c : mesh.cellZones[z].labels) ctid[c] = static_cast<int>(z) + 1;
    return ctid;
}

// The four vertex fields of a face record (1-based): a triangle's v4 is -1 in fc:, a repeat of
// v3 in .bnd and bn: (as the preprocessor reads .bnd); an n-gon keeps its first four.
std::array<long, 4> fourVertices(std::span<const label> loop, bool repeatForTriangle)
{
    std::array<long, 4> v{};
    for (int k = 0; k < 4; ++k) v[k] = k < static_cast<int>(loop.size()) ? loop[k] + 1 : -1;
    if (loop.size() == 3 && repeatForTriangle) v[3] = v[2];
    return v;
}

std::string regionName(const std::string& name, DolfynReport& report)
{
    if (name.size() <= regionNameLength) return name;
    ++report.namesTruncated;
    return name.substr(0, regionNameLength);
}

// ------------------------------------------------------------------ gfortran unformatted
// One sequential record: int32 length, payload, int32 length.
class FortranRecords
{
  public:
    template <class... T> void record(const T&... items)
    {
        const std::size_t start = out_.size();
        out_.resize(start + 4);
        (put(items), ...);
        const std::uint32_t length = static_cast<std::uint32_t>(out_.size() - start - 4);
        std::memcpy(out_.data() + start, &length, 4);
        raw(&length, 4);
    }
    // A record of a length-prefixed run of int32 values followed by float32 values.
    void recordOf(const std::vector<std::int32_t>& ints, const std::vector<float>& reals)
    {
        const std::uint32_t length = static_cast<std::uint32_t>(4 * (ints.size() + reals.size()));
        raw(&length, 4);
        raw(ints.data(), 4 * ints.size());
        raw(reals.data(), 4 * reals.size());
        raw(&length, 4);
    }
    std::string& str() { return out_; }

  private:
    void raw(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
    void put(int v)
    {
        const std::int32_t x = v;
        raw(&x, 4);
    }
    void put(long v)
    {
        const std::int32_t x = static_cast<std::int32_t>(v);
        raw(&x, 4);
    }
    void put(double v)
    {
        const float x = static_cast<float>(v);
        raw(&x, 4);
    }
    void put(const char* s) { raw(s, std::strlen(s)); }
    void put(const std::string& s) { raw(s.data(), s.size()); }
    std::string out_;
};

std::string padded(const std::string& s, std::size_t width)
{
    std::string r = s.substr(0, width);
    r.resize(width, ' ');
    return r;
}

// ------------------------------------------------------------------ the .dge file
std::string dgeFile(const PolyMesh& mesh, const DolfynGeometry& g, const std::vector<int>& ctid,
                    bool binary, bool ngon, DolfynReport& report)
{
    const label nCells = mesh.nCells(), nFaces = mesh.nFaces(), nInternal = mesh.nInternalFaces();
    const labelCompactList& cellFaces = mesh.cellFaces();
    const auto& S = mesh.faceAreas();
    const auto& volume = mesh.cellVolumes();
    const std::vector<label> facePatch = mesh.boundaryFacePatch();
    const int maxRid = static_cast<int>(mesh.patches.size());
    auto cell2 = [&](label f)
    { return f < nInternal ? static_cast<long>(mesh.neighbour[f]) + 1 : 0L; };
    auto bnd = [&](label f) { return f < nInternal ? 0L : static_cast<long>(f - nInternal) + 1; };
    std::vector<std::string> names{"Default"};
    for (const Patch& p : mesh.patches) names.push_back(regionName(p.name, report));

    if (binary)
    {
        FortranRecords out;
        out.record("dolfyn bin g");
        out.record(dolfynVersion);
        out.record(1.0);
        out.record("ce: ");
        out.record(i8(nCells));
        for (label c = 0; c < nCells; ++c)
        {
            const Vec3& x = g.cellCentre[c];
            out.record(i8(c + 1), ctid[c], x.x, x.y, x.z, volume[c]);
        }
        out.record(ngon ? "cfn:" : "cf: ");
        out.record(report.maxCellFaces);
        for (label c = 0; c < nCells; ++c)
        {
            out.record(i8(c + 1), static_cast<int>(cellFaces.rowSize(c)));
            for (label f : cellFaces[c]) out.record(i8(f + 1));
        }
        out.record(ngon ? "fcn:" : "fc: ");
        if (ngon)
            out.record(i8(nFaces), report.maxFaceVertices);
        else
            out.record(i8(nFaces));
        std::vector<std::int32_t> ints;
        std::vector<float> reals;
        for (label f = 0; f < nFaces; ++f)
        {
            const auto loop = mesh.faces[f];
            ints.assign({static_cast<std::int32_t>(f + 1), static_cast<std::int32_t>(bnd(f)),
                         mesh.owner[f] + 1, static_cast<std::int32_t>(cell2(f))});
            if (ngon)
            {
                ints.push_back(static_cast<std::int32_t>(loop.size()));
                for (label p : loop) ints.push_back(p + 1);
            }
            else
                for (long v : fourVertices(loop, false))
                    ints.push_back(static_cast<std::int32_t>(v));
            const Vec3& n = S[f];
            const Vec3& x = g.faceCentre[f];
            reals.assign({float(n.x), float(n.y), float(n.z), float(x.x), float(x.y), float(x.z),
                          float(g.lambda[f])});
            out.recordOf(ints, reals);
        }
        out.record("bn: ");
        out.record(i8(mesh.nBoundaryFaces()), maxRid);
        for (label f = nInternal; f < nFaces; ++f)
        {
            const auto v = fourVertices(mesh.faces[f], true);
            out.record(i8(f - nInternal + 1), i8(f + 1), v[0], v[1], v[2], v[3],
                       facePatch[f - nInternal] + 1, g.wallDistance[f - nInternal]);
        }
        out.record("vr: ");
        out.record(i8(mesh.nPoints()));
        for (label p = 0; p < mesh.nPoints(); ++p)
            out.record(i8(p + 1), mesh.points[p].x, mesh.points[p].y, mesh.points[p].z);
        out.record("rd: ");
        out.record(maxRid);
        for (int r = 0; r <= maxRid; ++r) out.record(r, padded(names[r], regionNameLength));
        out.record("eof ");
        return std::move(out.str());
    }

    fmt::memory_buffer out;
    auto it = std::back_inserter(out);
    auto text = [&](std::string_view t) { out.append(t.data(), t.data() + t.size()); };
    text("dolfyn asc g\n");
    fmt::format_to(it, "version {:6d}\n", dolfynVersion);
    fmt::format_to(it, "scale:{:12.5E}\n", 1.0);
    fmt::format_to(it, "ce: cells\n{:8d}\n", i8(nCells));
    for (label c = 0; c < nCells; ++c)
    {
        const Vec3& x = g.cellCentre[c];
        fmt::format_to(it, "{:8d} {:8d} {:16.9E} {:16.9E} {:16.9E} {:16.9E}\n", i8(c + 1), ctid[c],
                       e16(x.x), e16(x.y), e16(x.z), e16(volume[c]));
    }
    text(ngon ? "cfn: cell faces, n-gon layout\n" : "cf: cell faces\n");
    fmt::format_to(it, "{:8d}\n", report.maxCellFaces);
    for (label c = 0; c < nCells; ++c)
    {
        fmt::format_to(it, "{:8d} {:8d}", i8(c + 1), cellFaces.rowSize(c));
        for (label f : cellFaces[c]) fmt::format_to(it, " {:8d}", i8(f + 1));
        text("\n");
    }
    if (ngon)
        fmt::format_to(it, "fcn: faces, n-gon layout\n{:8d} {:8d}\n", i8(nFaces),
                       report.maxFaceVertices);
    else
        fmt::format_to(it, "fc: faces\n{:8d}\n", i8(nFaces));
    for (label f = 0; f < nFaces; ++f)
    {
        const auto loop = mesh.faces[f];
        fmt::format_to(it, "{:8d} {:8d} {:8d} {:8d}", i8(f + 1), bnd(f), i8(mesh.owner[f] + 1),
                       i8(cell2(f)));
        if (ngon)
        {
            fmt::format_to(it, " {:8d}", loop.size());
            for (label p : loop) fmt::format_to(it, " {:8d}", i8(p + 1));
        }
        else
            for (long v : fourVertices(loop, false)) fmt::format_to(it, " {:8d}", i8(v));
        const Vec3& n = S[f];
        const Vec3& x = g.faceCentre[f];
        fmt::format_to(it, " {:16.9E} {:16.9E} {:16.9E} {:16.9E} {:16.9E} {:16.9E} {:16.9E}\n",
                       e16(n.x), e16(n.y), e16(n.z), e16(x.x), e16(x.y), e16(x.z),
                       e16(g.lambda[f]));
    }
    fmt::format_to(it, "bn: boundaries\n{:8d} {:8d}\n", i8(mesh.nBoundaryFaces()), maxRid);
    for (label f = nInternal; f < nFaces; ++f)
    {
        const auto v = fourVertices(mesh.faces[f], true);
        // '(7(i8,1x),1(e12.5,1x))': 12 characters hold a sign, 6 digits and a 2-digit exponent.
        fmt::format_to(it, "{:8d} {:8d} {:8d} {:8d} {:8d} {:8d} {:8d} {:12.5E}\n",
                       i8(f - nInternal + 1), i8(f + 1), i8(v[0]), i8(v[1]), i8(v[2]), i8(v[3]),
                       facePatch[f - nInternal] + 1, e16(g.wallDistance[f - nInternal]));
    }
    fmt::format_to(it, "vr: vertices\n{:8d}\n", i8(mesh.nPoints()));
    for (label p = 0; p < mesh.nPoints(); ++p)
        fmt::format_to(it, "{:8d} {:16.9E} {:16.9E} {:16.9E}\n", i8(p + 1), e16(mesh.points[p].x),
                       e16(mesh.points[p].y), e16(mesh.points[p].z));
    fmt::format_to(it, "rd: regions\n{:8d}\n", maxRid);
    for (int r = 0; r <= maxRid; ++r)
        fmt::format_to(it, "{:8d} {}\n", r, padded(names[r], regionNameLength));
    text("eof\n");
    return fmt::to_string(out);
}

// ------------------------------------------------------------------ preprocessor input
// .cel vertex layout of each shape: positions into the Gmsh-ordered corners
// (../shared/formats/dolfyn.md).
constexpr int celLayout[4][8] = {
    {0, 1, 2, 2, 3, 3, 3, 3}, // tet      1 2 3 3 4 4 4 4
    {0, 1, 2, 3, 4, 4, 4, 4}, // pyramid  1 2 3 4 5 5 5 5
    {0, 1, 2, 2, 3, 4, 5, 5}, // prism    1 2 3 3 4 5 6 6
    {0, 1, 2, 3, 4, 5, 6, 7}, // hex      1 2 3 4 5 6 7 8
};

std::string vrtFile(const PolyMesh& mesh)
{
    fmt::memory_buffer out;
    // '(i9,6x,3g16.9)': number in columns 1-9, six blanks, three 16-character reals.
    for (label p = 0; p < mesh.nPoints(); ++p)
    {
        const Vec3& x = mesh.points[p];
        if (p + 1 > 999'999'999)
            throw std::runtime_error("DOLFYN: too many vertices for the .vrt i9 field");
        fmt::format_to(std::back_inserter(out), "{:9d}      {:16.9E}{:16.9E}{:16.9E}\n", p + 1,
                       e16(x.x), e16(x.y), e16(x.z));
    }
    return fmt::to_string(out);
}

std::string celFile(const CellShapes& shapes, const std::vector<int>& ctid)
{
    fmt::memory_buffer out;
    for (label c = 0; c < static_cast<label>(shapes.shape.size()); ++c)
    {
        const auto v = shapes.vertices[c];
        const int* layout = celLayout[static_cast<int>(shapes.shape[c])];
        fmt::format_to(std::back_inserter(out), "{:8d}", c + 1);
        for (int k = 0; k < 8; ++k)
            fmt::format_to(std::back_inserter(out), " {:8d}", v[layout[k]] + 1);
        fmt::format_to(std::back_inserter(out), " {:8d}\n", ctid[c]);
    }
    return fmt::to_string(out);
}

std::string bndFile(const PolyMesh& mesh)
{
    fmt::memory_buffer out;
    const std::vector<label> facePatch = mesh.boundaryFacePatch();
    for (label f = mesh.nInternalFaces(); f < mesh.nFaces(); ++f)
    {
        const auto v = fourVertices(mesh.faces[f], true);
        fmt::format_to(std::back_inserter(out), "{:8d} {:8d} {:8d} {:8d} {:8d} {:8d}\n",
                       f - mesh.nInternalFaces() + 1, v[0], v[1], v[2], v[3],
                       facePatch[f - mesh.nInternalFaces()] + 1);
    }
    return fmt::to_string(out);
}

std::string inpFile(const PolyMesh& mesh, DolfynReport& report)
{
    fmt::memory_buffer out;
    for (std::size_t r = 0; r < mesh.patches.size(); ++r)
        fmt::format_to(std::back_inserter(out), "rname,{},{}\n", r + 1,
                       regionName(mesh.patches[r].name, report));
    return fmt::to_string(out);
}

// All files under temporary names first, then renamed: a failure leaves no partial set.
void writeAll(const std::vector<std::pair<std::string, std::string>>& files)
{
    std::vector<std::string> temporaries;
    try
    {
        for (const auto& [path, content] : files)
        {
            const std::string tmp = path + ".tmp" + std::to_string(::getpid());
            temporaries.push_back(tmp);
            std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
            f.write(content.data(), static_cast<std::streamsize>(content.size()));
            f.close();
            if (!f) throw std::runtime_error("cannot write " + tmp);
        }
        for (std::size_t i = 0; i < files.size(); ++i) fs::rename(temporaries[i], files[i].first);
    }
    catch (...)
    {
        std::error_code ec;
        for (const auto& tmp : temporaries) fs::remove(tmp, ec);
        throw;
    }
}

} // namespace

void writeDolfyn(const PolyMesh& mesh, const std::string& name, const DolfynOptions& options,
                 DolfynReport& report)
{
    report = DolfynReport{};
    report.faceLimit = options.binary ? stockBinaryFaces : stockAsciiFaces;
    const labelCompactList& cellFaces = mesh.cellFaces();
    for (label c = 0; c < mesh.nCells(); ++c)
    {
        const int n = static_cast<int>(cellFaces.rowSize(c));
        report.maxCellFaces = std::max(report.maxCellFaces, n);
        int largest = 0;
        for (label f : cellFaces[c]) largest = std::max<int>(largest, mesh.faces.rowSize(f));
        report.maxFaceVertices = std::max(report.maxFaceVertices, largest);
        if (largest > stockFaceVertices) ++report.cellsWithNgonFaces;
        if (n > report.faceLimit) ++report.cellsOverFaceLimit;
        if (n > 6) ++report.cellsOverSixFaces;
    }
    report.ngon = report.cellsWithNgonFaces > 0 || report.cellsOverFaceLimit > 0;

    const DolfynGeometry geometry = dolfynGeometry(mesh);
    const std::vector<int> ctid = cellTableIds(mesh);
    std::vector<std::pair<std::string, std::string>> files;
    files.emplace_back(name + ".dge",
                       dgeFile(mesh, geometry, ctid, options.binary, report.ngon, report));

    const CellShapes shapes = recogniseCellShapes(mesh);
    report.polyhedra = shapes.count(CellType::polyhedron);
    if (report.polyhedra == 0)
    {
        files.emplace_back(name + ".vrt", vrtFile(mesh));
        files.emplace_back(name + ".cel", celFile(shapes, ctid));
        files.emplace_back(name + ".bnd", bndFile(mesh));
        files.emplace_back(name + ".inp", inpFile(mesh, report));
    }
    writeAll(files);
    for (const auto& file : files) report.files.push_back(file.first);
}

DolfynMessages describeDolfyn(const DolfynReport& report, const DolfynOptions& options)
{
    DolfynMessages m;
    std::string files;
    for (const auto& f : report.files) files += (files.empty() ? "" : ", ") + f;
    m.notes.push_back(fmt::format("DOLFYN: wrote {} ({} .dge, {} layout)", files,
                                  options.binary ? "binary" : "ASCII",
                                  report.ngon ? "n-gon extension" : "stock 0.527"));
    if (report.polyhedra > 0)
        m.notes.push_back(fmt::format(
            "DOLFYN: {} cells are polyhedra (not tet/pyramid/prism/hex): no preprocessor input "
            "(.vrt/.cel/.bnd/.inp) written, the .dge is the complete geometry",
            report.polyhedra));
    if (report.cellsWithNgonFaces > 0)
        m.warnings.push_back(fmt::format(
            "DOLFYN: {} cells have faces with more than 4 vertices (up to {}): stock 0.527 "
            "stores at most 4 vertices per face",
            report.cellsWithNgonFaces, report.maxFaceVertices));
    if (report.cellsOverFaceLimit > 0)
        m.warnings.push_back(fmt::format(
            "DOLFYN: {} cells have more than {} faces (up to {}): stock 0.527's {} reader "
            "holds at most {} faces per cell",
            report.cellsOverFaceLimit, report.faceLimit, report.maxCellFaces,
            options.binary ? "binary" : "ASCII", report.faceLimit));
    if (report.ngon)
        m.warnings.push_back("DOLFYN: the .dge is written in the n-gon extension layout (sections "
                             "cfn:/fcn:, see README "
                             "'DOLFYN n-gon extension'), which stock DOLFYN 0.527 cannot read");
    else if (report.cellsOverSixFaces > 0)
        m.notes.push_back(
            fmt::format("DOLFYN: {} cells have more than 6 faces: stock 0.527 reads them but warns "
                        "'Unsupported feature'",
                        report.cellsOverSixFaces));
    if (report.namesTruncated > 0)
        m.warnings.push_back(fmt::format("DOLFYN: {} region names cut to DOLFYN's 32 characters",
                                         report.namesTruncated));
    return m;
}

} // namespace pd
