#include "io/writeVtk.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <unistd.h>

namespace pd
{

namespace
{

namespace fs = std::filesystem;

constexpr std::uint8_t vtkPolyhedron = 42;

// VTK's inline binary: base64 of (UInt32 byte count, raw little-endian data).
void appendBase64(std::string& out, const void* data, std::size_t bytes)
{
    static constexpr char table[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string raw(4 + bytes, '\0');
    const std::uint32_t n = static_cast<std::uint32_t>(bytes);
    std::memcpy(raw.data(), &n, 4);
    if (bytes > 0) std::memcpy(raw.data() + 4, data, bytes);
    const auto* p = reinterpret_cast<const unsigned char*>(raw.data());
    const std::size_t len = raw.size();
    out.reserve(out.size() + 4 * ((len + 2) / 3) + 1);
    std::size_t i = 0;
    for (; i + 2 < len; i += 3)
    {
        const std::uint32_t v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += table[(v >> 6) & 63];
        out += table[v & 63];
    }
    if (i < len)
    {
        const std::uint32_t v = (p[i] << 16) | (i + 1 < len ? p[i + 1] << 8 : 0);
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += i + 1 < len ? table[(v >> 6) & 63] : '=';
        out += '=';
    }
}

template <class T> const char* vtkType();
template <> const char* vtkType<double>()
{
    return "Float64";
}
template <> const char* vtkType<std::int64_t>()
{
    return "Int64";
}
template <> const char* vtkType<std::int32_t>()
{
    return "Int32";
}
template <> const char* vtkType<std::uint8_t>()
{
    return "UInt8";
}

template <class T>
void dataArray(std::string& out, const char* name, int components, const std::vector<T>& values)
{
    out += fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" "
                       "format=\"binary\">\n          ",
                       vtkType<T>(), name, components);
    appendBase64(out, values.data(), values.size() * sizeof(T));
    out += "\n        </DataArray>\n";
}

std::vector<double> flatPoints(const std::vector<Vec3>& points)
{
    std::vector<double> xyz;
    xyz.reserve(3 * points.size());
    for (const Vec3& p : points) xyz.insert(xyz.end(), {p.x, p.y, p.z});
    return xyz;
}

std::string vtuFile(const PolyMesh& mesh)
{
    const label nCells = mesh.nCells();
    const labelCompactList& cellFaces = mesh.cellFaces();
    const labelCompactList& cellPoints = mesh.cellPoints();
    std::vector<std::int64_t> connectivity(cellPoints.values.begin(), cellPoints.values.end());
    std::vector<std::int64_t> offsets(cellPoints.offsets.begin() + 1, cellPoints.offsets.end());
    std::vector<std::uint8_t> types(nCells, vtkPolyhedron);
    // Face stream per cell: nFaces, then per face nVertices and its outward vertex loop.
    std::vector<std::int64_t> faces, faceOffsets(nCells);
    std::vector<std::int32_t> nFaces(nCells);
    for (label c = 0; c < nCells; ++c)
    {
        faces.push_back(cellFaces.rowSize(c));
        nFaces[c] = cellFaces.rowSize(c);
        for (label f : cellFaces[c])
        {
            const auto loop = mesh.faces[f];
            const std::size_t n = loop.size();
            faces.push_back(static_cast<std::int64_t>(n));
            if (mesh.owner[f] == c)
                faces.insert(faces.end(), loop.begin(), loop.end());
            else
                for (std::size_t i = 0; i < n; ++i) faces.push_back(loop[(n - i) % n]);
        }
        faceOffsets[c] = static_cast<std::int64_t>(faces.size());
    }

    std::string out;
    out += "<?xml version=\"1.0\"?>\n";
    out += "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
    out += "  <UnstructuredGrid>\n";
    out += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", mesh.nPoints(),
                       nCells);
    out += "      <Points>\n";
    dataArray(out, "Points", 3, flatPoints(mesh.points));
    out += "      </Points>\n      <Cells>\n";
    dataArray(out, "connectivity", 1, connectivity);
    dataArray(out, "offsets", 1, offsets);
    dataArray(out, "types", 1, types);
    dataArray(out, "faces", 1, faces);
    dataArray(out, "faceoffsets", 1, faceOffsets);
    out += "      </Cells>\n      <CellData Scalars=\"volume\">\n";
    dataArray(out, "volume", 1, mesh.cellVolumes());
    dataArray(out, "maxNonOrthogonality", 1, cellMaxNonOrthogonality(mesh));
    dataArray(out, "nFaces", 1, nFaces);
    out += "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    return out;
}

std::string vtpFile(const PolyMesh& mesh)
{
    // Only the points boundary faces use, renumbered in order of first use.
    std::vector<label> newPoint(mesh.nPoints(), NO_INDEX);
    std::vector<Vec3> points;
    std::vector<std::int64_t> connectivity, offsets;
    std::vector<std::int32_t> patchId;
    const std::vector<label> facePatch = mesh.boundaryFacePatch();
    for (label f = mesh.nInternalFaces(); f < mesh.nFaces(); ++f)
    {
        for (label p : mesh.faces[f])
        {
            if (newPoint[p] == NO_INDEX)
            {
                newPoint[p] = static_cast<label>(points.size());
                points.push_back(mesh.points[p]);
            }
            connectivity.push_back(newPoint[p]);
        }
        offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
        patchId.push_back(facePatch[f - mesh.nInternalFaces()]);
    }
    std::string out;
    out += "<?xml version=\"1.0\"?>\n";
    out += "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
    out += "  <!-- patchId:";
    for (std::size_t i = 0; i < mesh.patches.size(); ++i)
        out += fmt::format(" {}={}", i, mesh.patches[i].name);
    out += " -->\n  <PolyData>\n";
    out += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                       "NumberOfStrips=\"0\" "
                       "NumberOfPolys=\"{}\">\n",
                       points.size(), patchId.size());
    out += "      <Points>\n";
    dataArray(out, "Points", 3, flatPoints(points));
    out += "      </Points>\n      <Polys>\n";
    dataArray(out, "connectivity", 1, connectivity);
    dataArray(out, "offsets", 1, offsets);
    out += "      </Polys>\n      <CellData Scalars=\"patchId\">\n";
    dataArray(out, "patchId", 1, patchId);
    out += "      </CellData>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
    return out;
}

} // namespace

std::vector<double> cellMaxNonOrthogonality(const PolyMesh& mesh)
{
    const auto& S = mesh.faceAreas();
    const auto& C = mesh.cellCentres();
    std::vector<double> minCos(mesh.nCells(), 1.0);
    for (label f = 0; f < mesh.nInternalFaces(); ++f)
    {
        const Vec3 d = C[mesh.neighbour[f]] - C[mesh.owner[f]];
        const double denominator = mag(d) * mag(S[f]);
        const double cosine =
            denominator > 1e-300 ? std::clamp(dot(d, S[f]) / denominator, -1.0, 1.0) : 1.0;
        minCos[mesh.owner[f]] = std::min(minCos[mesh.owner[f]], cosine);
        minCos[mesh.neighbour[f]] = std::min(minCos[mesh.neighbour[f]], cosine);
    }
    std::vector<double> degrees(mesh.nCells());
    for (label c = 0; c < mesh.nCells(); ++c)
        degrees[c] = std::acos(minCos[c]) * 180.0 / std::numbers::pi;
    return degrees;
}

std::string vtkBoundaryPath(const std::string& vtuPath)
{
    const std::string stem =
        vtuPath.ends_with(".vtu") ? vtuPath.substr(0, vtuPath.size() - 4) : vtuPath;
    return stem + "_boundary.vtp";
}

void writeVtk(const PolyMesh& mesh, const std::string& vtuPath)
{
    const std::pair<std::string, std::string> files[] = {{vtuPath, vtuFile(mesh)},
                                                         {vtkBoundaryPath(vtuPath), vtpFile(mesh)}};
    std::vector<std::string> temporaries;
    try
    {
        for (const auto& [path, content] : files)
        {
            temporaries.push_back(path + ".tmp" + std::to_string(::getpid()));
            std::ofstream f(temporaries.back(), std::ios::binary | std::ios::trunc);
            f.write(content.data(), static_cast<std::streamsize>(content.size()));
            f.close();
            if (!f) throw std::runtime_error("cannot write " + temporaries.back());
        }
        for (std::size_t i = 0; i < 2; ++i) fs::rename(temporaries[i], files[i].first);
    }
    catch (...)
    {
        std::error_code ec;
        for (const auto& tmp : temporaries) fs::remove(tmp, ec);
        throw;
    }
}

} // namespace pd
