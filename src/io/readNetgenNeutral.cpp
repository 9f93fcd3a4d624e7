#include "io/readNetgen.hpp"

#include "io/TextCursor.hpp"

#include <charconv>
#include <cmath>
#include <map>

namespace pd
{

namespace
{

// NETGEN's neutral format has no keywords and no node counts: every element is one line, and
// its node count is the number of values on that line. So it is read line by line.
class NeutralReader
{
  public:
    NeutralReader(const std::string& path, FileBytes&& bytes, NetgenInfo& info)
        : bytes_(std::move(bytes)), in_(path, bytes_.data(), bytes_.data() + bytes_.size()),
          info_(info)
    {
    }

    ShapeMesh read()
    {
        ShapeMesh mesh;
        const long nPoints = count("number of points (the first line of a NETGEN neutral file)");
        in_.checkCount(static_cast<std::uint64_t>(nPoints), 6, "points");
        mesh.points.reserve(nPoints);
        for (long i = 0; i < nPoints; ++i)
        {
            double x[3];
            const int n = realsOnLine(x, 3, "point coordinates");
            if (n != 3)
                failAt("expected 3 point coordinates x y z, found " + std::to_string(n) +
                       (n == 2 ? " (a 2D mesh?)" : ""));
            if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
                failAt("point " + std::to_string(i + 1) +
                       " has a coordinate that is not a finite number");
            mesh.points.push_back({x[0], x[1], x[2]});
        }
        info_.pointsRead = static_cast<label>(nPoints);

        const long nCells = count("number of volume elements");
        std::vector<int> material;
        in_.checkCount(static_cast<std::uint64_t>(nCells), 10, "volume elements");
        material.reserve(nCells);
        long values[21];
        for (long i = 0; i < nCells; ++i)
        {
            const int n =
                integersOnLine(values, 21, "volume element: material number and node numbers");
            const auto shape = netgenVolumeShape(n - 1);
            if (!shape)
                failAt("expected a volume element 'material p1 .. pn' with 4, 5, 6, 8, 10, 13, 15 "
                       "or 20 nodes, found " +
                       std::to_string(n - 1) + " node numbers");
            label nodes[20];
            for (int k = 0; k < n - 1; ++k) nodes[k] = node(values[k + 1], nPoints);
            const int corners = shapeVertexCount(*shape);
            if (n - 1 != corners) ++info_.higherOrderElements;
            if (mirrorNetgenHandedness(*shape, nodes)) ++info_.tetsReoriented;
            mesh.cellShape.push_back(*shape);
            mesh.cellVertices.appendRow(nodes, nodes + corners);
            material.push_back(static_cast<int>(values[0]));
        }

        const long nElements = count("number of surface elements");
        std::vector<int> bc;
        in_.checkCount(static_cast<std::uint64_t>(nElements), 8, "surface elements");
        bc.reserve(nElements);
        for (long i = 0; i < nElements; ++i)
        {
            const int n =
                integersOnLine(values, 9, "surface element: boundary number and node numbers");
            const int corners = netgenSurfaceCorners(n - 1);
            if (corners == 0)
                failAt("expected a surface element 'bc p1 .. pn' with 3, 4, 6 or 8 nodes, found " +
                       std::to_string(n - 1) + " node numbers");
            label nodes[8];
            for (int k = 0; k < n - 1; ++k) nodes[k] = node(values[k + 1], nPoints);
            if (n - 1 != corners) ++info_.higherOrderElements;
            mesh.boundaryFaces.appendRow(nodes, nodes + corners);
            bc.push_back(static_cast<int>(values[0]));
        }
        if (!in_.atEnd())
            in_.fail("expected end of file after the surface elements, found more data");

        // The neutral format carries numbers only: patches bc_<n>, regions domain<n> (if several).
        std::map<int, label> patchIndex;
        for (int b : bc) patchIndex.try_emplace(b, 0);
        for (auto& [b, index] : patchIndex)
        {
            index = static_cast<label>(mesh.patchNames.size());
            mesh.patchNames.push_back("bc_" + std::to_string(b));
        }
        for (int b : bc) mesh.boundaryPatch.push_back(patchIndex[b]);
        std::map<int, label> regionIndex;
        for (int m : material) regionIndex.try_emplace(m, 0);
        mesh.cellRegion.assign(mesh.cellShape.size(), NO_INDEX);
        if (regionIndex.size() > 1)
        {
            for (auto& [m, index] : regionIndex)
            {
                index = static_cast<label>(mesh.regionNames.size());
                mesh.regionNames.push_back("domain" + std::to_string(m));
            }
            for (std::size_t c = 0; c < material.size(); ++c)
                mesh.cellRegion[c] = regionIndex[material[c]];
        }
        return mesh;
    }

  private:
    long count(const char* what)
    {
        long n[2];
        const int found = integersOnLine(n, 2, what);
        if (found != 1 || n[0] < 0 || n[0] > 1'000'000'000)
            failAt(std::string("expected one non-negative integer: ") + what);
        return n[0];
    }

    label node(long p, long nPoints)
    {
        if (p < 1 || p > nPoints)
            failAt("node number " + std::to_string(p) + " out of range 1.." +
                   std::to_string(nPoints));
        return static_cast<label>(p - 1);
    }

    // The next non-blank line (errors name its line number).
    std::string_view nextLine(const char* what)
    {
        while (true)
        {
            if (in_.position() >= in_.end())
                in_.fail(std::string("unexpected end of file: expected ") + what);
            lineNumber_ = in_.line();
            const std::string_view line = in_.restOfLine();
            if (line.find_first_not_of(" \t\r") != std::string_view::npos) return line;
        }
    }

    template <class T> int valuesOnLine(T* out, int maxValues, const char* what)
    {
        const std::string_view line = nextLine(what);
        const char* p = line.data();
        const char* end = p + line.size();
        int n = 0;
        while (true)
        {
            while (p < end && TextCursor::isSpace(*p)) ++p;
            if (p >= end) break;
            if (n == maxValues)
                failAt(std::string("too many values on the line: expected ") + what);
            T value{};
            if (*p == '+') ++p;
            auto [q, ec] = std::from_chars(p, end, value);
            if (ec != std::errc() || (q < end && !TextCursor::isSpace(*q)))
            {
                const char* e = p;
                while (e < end && !TextCursor::isSpace(*e)) ++e;
                failAt(std::string("expected ") + what + ", found '" + std::string(p, e) + "'");
            }
            out[n++] = value;
            p = q;
        }
        return n;
    }
    int realsOnLine(double* out, int maxValues, const char* what)
    {
        return valuesOnLine(out, maxValues, what);
    }
    int integersOnLine(long* out, int maxValues, const char* what)
    {
        return valuesOnLine(out, maxValues, what);
    }

    [[noreturn]] void failAt(const std::string& what) const
    {
        throw InputError(in_.file(), lineNumber_, what);
    }

    FileBytes bytes_;
    TextCursor in_;
    NetgenInfo& info_;
    long lineNumber_ = 0;
};

} // namespace

ShapeMesh readNetgenNeutral(const std::string& path, NetgenInfo& info)
{
    NeutralReader reader(path, readFileBytes(path), info);
    return reader.read();
}

} // namespace pd
