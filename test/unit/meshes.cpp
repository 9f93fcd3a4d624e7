#include "meshes.hpp"

#include <cmath>
#include <map>

namespace pd::test
{

namespace
{

std::string planeOf(const std::vector<Vec3>& pts, std::span<const label> loop)
{
    const char* names[3][2] = {{"x0", "x1"}, {"y0", "y1"}, {"z0", "z1"}};
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
        {
            bool on = true;
            for (label v : loop) on = on && std::abs(pts[v][axis] - side) < 1e-12;
            if (on) return names[axis][side];
        }
    return "other";
}

} // namespace

PolyMesh fromShapes(ShapeMesh shapes, bool tagBoundary)
{
    if (tagBoundary)
    {
        // Every cell face that lies on a unit-cube plane becomes a surface element.
        std::map<std::string, label> patchIds;
        for (label c = 0; c < static_cast<label>(shapes.cellShape.size()); ++c)
        {
            const ShapeFaces& sf = shapeFaces(shapes.cellShape[c]);
            const auto v = shapes.cellVertices[c];
            for (int f = 0; f < sf.nFaces; ++f)
            {
                std::vector<label> loop;
                for (int i = 0; i < sf.nVertices[f]; ++i) loop.push_back(v[sf.vertex[f][i]]);
                const std::string plane = planeOf(shapes.points, loop);
                if (plane == "other") continue;
                auto [it, inserted] =
                    patchIds.try_emplace(plane, static_cast<label>(shapes.patchNames.size()));
                if (inserted) shapes.patchNames.push_back(plane);
                shapes.boundaryFaces.appendRow(loop.begin(), loop.end());
                shapes.boundaryPatch.push_back(it->second);
            }
        }
    }
    shapes.cellRegion.assign(shapes.cellShape.size(), NO_INDEX);
    ConversionReport report;
    return polyMeshFromShapes(std::move(shapes), "test", report);
}

PolyMesh oneTet()
{
    ShapeMesh s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    s.cellShape = {CellShape::tet};
    const label v[] = {0, 1, 2, 3};
    s.cellVertices.appendRow(std::begin(v), std::end(v));
    return fromShapes(std::move(s));
}

PolyMesh twoTets()
{
    ShapeMesh s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    s.cellShape = {CellShape::tet, CellShape::tet};
    const label a[] = {0, 1, 2, 3}, b[] = {1, 2, 3, 4};
    s.cellVertices.appendRow(std::begin(a), std::end(a));
    s.cellVertices.appendRow(std::begin(b), std::end(b)); // inverted on purpose: fixed on reading
    return fromShapes(std::move(s));
}

PolyMesh cubeOfSixTets()
{
    ShapeMesh s;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) s.points.push_back({double(i), double(j), double(k)});
    // Kuhn triangulation: the six tets around the diagonal 0-7.
    const label tets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                              {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
    for (const auto& t : tets)
    {
        s.cellShape.push_back(CellShape::tet);
        s.cellVertices.appendRow(std::begin(t), std::end(t));
    }
    return fromShapes(std::move(s));
}

PolyMesh hexBlock(int n)
{
    ShapeMesh s;
    auto id = [n](int i, int j, int k)
    { return static_cast<label>(i + (n + 1) * (j + (n + 1) * k)); };
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i)
                s.points.push_back({double(i) / n, double(j) / n, double(k) / n});
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
            {
                const label v[] = {id(i, j, k),
                                   id(i + 1, j, k),
                                   id(i + 1, j + 1, k),
                                   id(i, j + 1, k),
                                   id(i, j, k + 1),
                                   id(i + 1, j, k + 1),
                                   id(i + 1, j + 1, k + 1),
                                   id(i, j + 1, k + 1)};
                s.cellShape.push_back(CellShape::hex);
                s.cellVertices.appendRow(std::begin(v), std::end(v));
            }
    return fromShapes(std::move(s));
}

std::vector<label> halvesInX(const PolyMesh& m)
{
    std::vector<label> region(m.nCells());
    for (label c = 0; c < m.nCells(); ++c) region[c] = m.cellCentres()[c].x < 0.5 ? 0 : 1;
    return region;
}

} // namespace pd::test
