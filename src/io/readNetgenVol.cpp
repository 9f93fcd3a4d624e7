#include "io/readNetgen.hpp"

#include "io/TextCursor.hpp"
#include "io/foamWord.hpp"

#include <algorithm>
#include <map>

namespace pd
{

namespace
{

class VolReader
{
  public:
    VolReader(const std::string& path, FileBytes&& bytes, NetgenInfo& info)
        : bytes_(std::move(bytes)), in_(path, bytes_.data(), bytes_.data() + bytes_.size()),
          info_(info)
    {
    }

    ShapeMesh read()
    {
        const std::string_view first = keyword();
        if (first != "mesh3d")
            in_.fail("expected 'mesh3d' at the start of a NETGEN .vol file, found " +
                     describe(first));
        long pointsLine = 0, volumeLine = 0;
        while (true)
        {
            const long line = in_.line();
            const std::string_view word = keyword();
            if (word.empty() || word == "endmesh") break;
            if (word == "dimension")
            {
                const int dim = in_.integer<int>("mesh dimension");
                if (dim != 3)
                    in_.fail("expected a 3D mesh (dimension 3), found dimension " +
                             std::to_string(dim));
            }
            else if (word == "geomtype")
                in_.integer<int>("geometry type");
            else if (word == "surfaceelements" || word == "surfaceelementsgi" ||
                     word == "surfaceelementsuv")
                readSurfaceElements(word == "surfaceelementsgi"   ? 1
                                    : word == "surfaceelementsuv" ? 2
                                                                  : 0);
            else if (word == "volumeelements")
            {
                readVolumeElements();
                volumeLine = line;
            }
            else if (word == "points")
            {
                readPoints();
                pointsLine = line;
            }
            else if (word == "materials")
                readNames(materialNames_, "material");
            else if (word == "bcnames")
                readNames(bcNames_, "boundary condition");
            else if (word == "identificationtypes")
                skipCountedValues();
            else if (word.starts_with("edgesegments") || word == "pointelements" ||
                     word == "identifications" || word == "cd2names" || word == "cd3names" ||
                     word.starts_with("singular_") || word == "face_colours")
                skipCountedLines(word);
            // Any other word is skipped, as NETGEN's own loader skips what it does not know.
        }
        if (pointsLine == 0) in_.fail("expected a 'points' section, found end of mesh");
        if (volumeLine == 0) in_.fail("expected a 'volumeelements' section, found end of mesh");
        checkNodeRange();
        return finish();
    }

  private:
    // Next section keyword, skipping '#' comment lines.
    std::string_view keyword()
    {
        while (true)
        {
            const std::string_view t = in_.token();
            if (!t.starts_with('#')) return t;
            in_.restOfLine();
        }
    }

    static std::string describe(std::string_view t)
    {
        if (t.empty()) return "end of file";
        std::string quoted(1, '\'');
        quoted.append(t.substr(0, 40));
        quoted.push_back('\'');
        return quoted;
    }

    long count(const char* what)
    {
        const long n = in_.integer<long>(what);
        if (n < 0 || n > 1'000'000'000) in_.fail(std::string("expected a non-negative ") + what);
        return n;
    }

    void readPoints()
    {
        const long n = count("number of points");
        if (!points_.empty()) in_.fail("a second 'points' section");
        in_.checkCount(static_cast<std::uint64_t>(n), 6, "points");
        points_.reserve(n);
        for (long i = 0; i < n; ++i)
        {
            const double x = in_.real("point x coordinate");
            const double y = in_.real("point y coordinate");
            const double z = in_.real("point z coordinate");
            points_.push_back({x, y, z});
        }
        info_.pointsRead = static_cast<label>(n);
    }

    // A node number (1-based) as a 0-based index; its upper bound is checked once points are read.
    label node(const char* what)
    {
        const long p = in_.integer<long>(what);
        if (p < 1 || p > labelMax)
            in_.fail(std::string("expected a ") + what + " >= 1, found " + std::to_string(p));
        return static_cast<label>(p - 1);
    }

    // geomInfo: 0 none, 1 one trignum per node (surfaceelementsgi), 2 u v per node (uv).
    void readSurfaceElements(int geomInfo)
    {
        const long n = count("number of surface elements");
        for (long i = 0; i < n; ++i)
        {
            in_.integer<int>("surface number");
            const int bcnr = in_.integer<int>("boundary condition number");
            in_.integer<int>("inner domain");
            in_.integer<int>("outer domain");
            int np = in_.integer<int>("surface element node count");
            if (np == 0) np = 3; // NETGEN's loader reads 0 as a triangle
            const int corners = netgenSurfaceCorners(np);
            if (corners == 0)
                in_.fail("unsupported surface element with " + std::to_string(np) +
                         " nodes: expected 3, 4, 6 or 8");
            label nodes[8];
            for (int k = 0; k < np; ++k) nodes[k] = node("surface element node number");
            for (int k = 0; k < np * geomInfo; ++k) in_.real("surface element geometry info");
            if (np != corners) ++info_.higherOrderElements;
            boundaryFaces_.appendRow(nodes, nodes + corners);
            boundaryBc_.push_back(bcnr);
            boundaryLine_.push_back(in_.line());
        }
    }

    void readVolumeElements()
    {
        const long n = count("number of volume elements");
        for (long i = 0; i < n; ++i)
        {
            int material = in_.integer<int>("material number");
            if (material == 0) material = 1; // as NETGEN's loader
            const int np = in_.integer<int>("volume element node count");
            const auto shape = netgenVolumeShape(np);
            if (!shape)
                in_.fail("unsupported volume element with " + std::to_string(np) +
                         " nodes: expected 4, 5, 6, 8, 10, 13, 15 or 20");
            label nodes[20];
            for (int k = 0; k < np; ++k) nodes[k] = node("volume element node number");
            const int corners = shapeVertexCount(*shape);
            if (np != corners) ++info_.higherOrderElements;
            if (mirrorNetgenHandedness(*shape, nodes)) ++info_.tetsReoriented;
            cellShape_.push_back(*shape);
            cellVertices_.appendRow(nodes, nodes + corners);
            cellMaterial_.push_back(material);
            cellLine_.push_back(in_.line());
        }
    }

    // `n` then n lines "number name" (name may be missing, as NETGEN's ReadNumberAndName).
    void readNames(std::map<int, std::string>& names, const char* what)
    {
        const long n = count((std::string("number of ") + what + " names").c_str());
        for (long i = 0; i < n; ++i)
        {
            const int nr = in_.integer<int>((std::string(what) + " number").c_str());
            // The name is the next word on the same line, if any.
            std::string_view rest = in_.restOfLine();
            while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t'))
                rest.remove_prefix(1);
            const auto end = std::find_if(rest.begin(), rest.end(),
                                          [](char c) { return TextCursor::isSpace(c); });
            names[nr] = std::string(rest.begin(), end);
        }
    }

    void skipCountedLines(std::string_view section)
    {
        const long n = count(("number of entries in '" + std::string(section) + "'").c_str());
        in_.restOfLine();
        for (long i = 0; i < n; ++i)
        {
            if (in_.atEnd())
                in_.fail("unexpected end of file in section '" + std::string(section) + "'");
            in_.restOfLine();
        }
    }

    void skipCountedValues()
    {
        const long n = count("number of identification types");
        for (long i = 0; i < n; ++i) in_.integer<int>("identification type");
    }

    void checkNodeRange()
    {
        const label nPoints = static_cast<label>(points_.size());
        auto check = [&](const labelCompactList& elements, const std::vector<long>& lines)
        {
            for (label e = 0; e < elements.size(); ++e)
                for (label p : elements[e])
                    if (p >= nPoints)
                        throw InputError(in_.file(), lines[e],
                                         "element references node " + std::to_string(p + 1) +
                                             ", but the file has " + std::to_string(nPoints) +
                                             " points");
        };
        check(cellVertices_, cellLine_);
        check(boundaryFaces_, boundaryLine_);
    }

    ShapeMesh finish()
    {
        ShapeMesh mesh;
        mesh.points = std::move(points_);
        mesh.cellShape = std::move(cellShape_);
        mesh.cellVertices = std::move(cellVertices_);
        mesh.boundaryFaces = std::move(boundaryFaces_);

        // Patches by name (bc numbers with one name merge), ordered by their lowest bc number.
        auto patchName = [&](int bcnr)
        {
            const auto it = bcNames_.find(bcnr);
            return it != bcNames_.end() && !it->second.empty() ? foamWord(it->second)
                                                               : "bc_" + std::to_string(bcnr);
        };
        std::map<int, std::string> bcToName;
        for (int bc : boundaryBc_) bcToName.try_emplace(bc, "");
        std::map<std::string, label> nameIndex;
        for (auto& [bc, name] : bcToName)
        {
            name = patchName(bc);
            if (nameIndex.try_emplace(name, static_cast<label>(mesh.patchNames.size())).second)
                mesh.patchNames.push_back(name);
        }
        mesh.boundaryPatch.reserve(boundaryBc_.size());
        for (int bc : boundaryBc_) mesh.boundaryPatch.push_back(nameIndex[bcToName[bc]]);

        // Regions: named materials when the file names them (materials with one name merge,
        // as the bc numbers of a patch do: NETGEN's BoundaryLayer makes a material per call,
        // often all under one name), else numbered domains when there are several (a single
        // unnamed domain needs no zone). Ordered by their lowest material number.
        std::map<int, label> regionIndex;
        for (int m : cellMaterial_) regionIndex.try_emplace(m, 0);
        const bool zones = !materialNames_.empty() || regionIndex.size() > 1;
        const label nCells = static_cast<label>(mesh.cellShape.size());
        mesh.cellRegion.assign(nCells, NO_INDEX);
        if (zones)
        {
            std::map<std::string, label> regionOfName;
            for (auto& [m, index] : regionIndex)
            {
                const auto it = materialNames_.find(m);
                const std::string name = it != materialNames_.end() && !it->second.empty()
                                             ? foamWord(it->second)
                                             : "domain" + std::to_string(m);
                const auto [named, added] =
                    regionOfName.try_emplace(name, static_cast<label>(mesh.regionNames.size()));
                if (added) mesh.regionNames.push_back(name);
                index = named->second;
            }
            for (label c = 0; c < nCells; ++c) mesh.cellRegion[c] = regionIndex[cellMaterial_[c]];
        }
        return mesh;
    }

    FileBytes bytes_;
    TextCursor in_;
    NetgenInfo& info_;
    std::vector<Vec3> points_;
    std::vector<CellShape> cellShape_;
    labelCompactList cellVertices_;
    std::vector<int> cellMaterial_;
    labelCompactList boundaryFaces_;
    std::vector<int> boundaryBc_;
    std::map<int, std::string> materialNames_, bcNames_;
    // Line of each element: points come after the elements, so node ranges are checked last.
    std::vector<long> cellLine_, boundaryLine_;
};

} // namespace

ShapeMesh readNetgenVol(const std::string& path, NetgenInfo& info)
{
    VolReader reader(path, readFileBytes(path), info);
    return reader.read();
}

} // namespace pd
