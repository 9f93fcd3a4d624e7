#include "mesh/cellShapes.hpp"

#include <algorithm>
#include <array>

namespace pd
{

namespace
{

constexpr int maxCorners = 8;
constexpr int maxFaces = 6;

// One cell's faces as outward vertex loops (at most 6 faces of at most 4 vertices here).
struct LocalCell
{
    int nFaces = 0;
    int size[maxFaces] = {};
    label vertex[maxFaces][4] = {};
};

// Neighbours of v along cell edges that are not in `exclude`: the edge (v, w) belongs to some
// face where w follows v or v follows w.
int otherNeighbours(const LocalCell& cell, label v, std::span<const label> exclude, label* out)
{
    int n = 0;
    auto add = [&](label w)
    {
        if (w == NO_INDEX || w == v) return;
        if (std::find(exclude.begin(), exclude.end(), w) != exclude.end()) return;
        if (std::find(out, out + n, w) != out + n) return;
        if (n < maxCorners) out[n++] = w;
    };
    for (int f = 0; f < cell.nFaces; ++f)
        for (int i = 0; i < cell.size[f]; ++i)
        {
            const label a = cell.vertex[f][i], b = cell.vertex[f][(i + 1) % cell.size[f]];
            if (a == v) add(b);
            if (b == v) add(a);
        }
    return n;
}

using FaceKey = std::array<label, 4>;

// Insertion sort of a few items (std::sort on these tiny arrays trips g++ 12's -Warray-bounds).
template <class T> void sortFew(T* a, int n)
{
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && a[j] < a[j - 1]; --j) std::swap(a[j], a[j - 1]);
}

FaceKey sortedKey(const label* loop, int n)
{
    FaceKey key{NO_INDEX, NO_INDEX, NO_INDEX, NO_INDEX};
    for (int i = 0; i < n && i < 4; ++i) key[i] = loop[i];
    sortFew(key.data(), std::min(n, 4));
    return key;
}

// True when the faces of `shape` over corners `v` are, as vertex sets, exactly the cell's faces.
bool facesMatch(const LocalCell& cell, CellShape shape, const label* v)
{
    const ShapeFaces& sf = shapeFaces(shape);
    if (sf.nFaces != cell.nFaces) return false;
    std::array<FaceKey, maxFaces> want, have;
    for (int f = 0; f < sf.nFaces; ++f)
    {
        label loop[4];
        for (int i = 0; i < sf.nVertices[f]; ++i) loop[i] = v[sf.vertex[f][i]];
        want[f] = sortedKey(loop, sf.nVertices[f]);
        have[f] = sortedKey(cell.vertex[f], cell.size[f]);
    }
    sortFew(want.data(), sf.nFaces);
    sortFew(have.data(), sf.nFaces);
    return std::equal(want.begin(), want.begin() + sf.nFaces, have.begin());
}

// Extrudes a base face (given in Gmsh's inward-reversed order 0..n-1) to its opposite face:
// each base corner's single neighbour off the base becomes corner i + n. False if not unique.
bool extrude(const LocalCell& cell, label* v, int n)
{
    for (int i = 0; i < n; ++i)
    {
        label other[maxCorners];
        if (otherNeighbours(cell, v[i], std::span<const label>(v, n), other) != 1) return false;
        v[i + n] = other[0];
    }
    return true;
}

// The shape of one cell and its corners, from its outward face loops.
CellType recognise(const LocalCell& cell, label* v)
{
    int tris = 0, quads = 0;
    for (int f = 0; f < cell.nFaces; ++f)
    {
        if (cell.size[f] == 3)
            ++tris;
        else if (cell.size[f] == 4)
            ++quads;
        else
            return CellType::polyhedron;
    }
    auto firstFace = [&](int size)
    {
        for (int f = 0; f < cell.nFaces; ++f)
            if (cell.size[f] == size) return f;
        return -1;
    };
    // Gmsh's outward base faces are {0,2,1} (tet, prism) and {0,3,2,1} (pyramid, hex): the
    // corners 0,1,2(,3) run around the base in the reverse of its outward loop.
    auto reversedBase = [&](int f)
    {
        const int n = cell.size[f];
        v[0] = cell.vertex[f][0];
        for (int i = 1; i < n; ++i) v[i] = cell.vertex[f][n - i];
    };
    if (cell.nFaces == 4 && tris == 4)
    {
        reversedBase(0);
        for (int i = 0; i < 3; ++i)
        {
            const label w = cell.vertex[1][i];
            if (w != v[0] && w != v[1] && w != v[2]) v[3] = w;
        }
        return facesMatch(cell, CellShape::tet, v) ? CellType::tet : CellType::polyhedron;
    }
    if (cell.nFaces == 5 && quads == 1 && tris == 4)
    {
        reversedBase(firstFace(4));
        label apex[maxCorners];
        if (otherNeighbours(cell, v[0], std::span<const label>(v, 4), apex) != 1)
            return CellType::polyhedron;
        v[4] = apex[0];
        return facesMatch(cell, CellShape::pyramid, v) ? CellType::pyramid : CellType::polyhedron;
    }
    if (cell.nFaces == 5 && quads == 3 && tris == 2)
    {
        reversedBase(firstFace(3));
        if (!extrude(cell, v, 3)) return CellType::polyhedron;
        return facesMatch(cell, CellShape::prism, v) ? CellType::prism : CellType::polyhedron;
    }
    if (cell.nFaces == 6 && quads == 6)
    {
        reversedBase(0);
        if (!extrude(cell, v, 4)) return CellType::polyhedron;
        return facesMatch(cell, CellShape::hex, v) ? CellType::hex : CellType::polyhedron;
    }
    return CellType::polyhedron;
}

} // namespace

CellShape toCellShape(CellType type)
{
    switch (type)
    {
    case CellType::tet:
        return CellShape::tet;
    case CellType::pyramid:
        return CellShape::pyramid;
    case CellType::prism:
        return CellShape::prism;
    case CellType::hex:
    case CellType::polyhedron:
        break;
    }
    return CellShape::hex;
}

label CellShapes::count(CellType t) const
{
    return static_cast<label>(std::count(shape.begin(), shape.end(), t));
}

CellShapes recogniseCellShapes(const PolyMesh& mesh)
{
    const label nCells = mesh.nCells();
    const labelCompactList& cellFaces = mesh.cellFaces();
    CellShapes result;
    result.shape.resize(nCells, CellType::polyhedron);
    result.vertices.reserve(nCells, static_cast<std::size_t>(nCells) * 4);
    for (label c = 0; c < nCells; ++c)
    {
        const auto faces = cellFaces[c];
        LocalCell cell;
        bool simple = faces.size() <= static_cast<std::size_t>(maxFaces);
        for (std::size_t k = 0; simple && k < faces.size(); ++k)
        {
            const label f = faces[k];
            const auto loop = mesh.faces[f];
            if (loop.size() > 4 || loop.size() < 3)
            {
                simple = false;
                break;
            }
            const int n = static_cast<int>(loop.size());
            cell.size[cell.nFaces] = n;
            // Outward loop: as stored for the owner, reversed for the neighbour.
            const bool owned = mesh.owner[f] == c;
            for (int i = 0; i < n; ++i)
                cell.vertex[cell.nFaces][i] = owned ? loop[i] : loop[(n - i) % n];
            ++cell.nFaces;
        }
        label v[maxCorners] = {NO_INDEX, NO_INDEX, NO_INDEX, NO_INDEX,
                               NO_INDEX, NO_INDEX, NO_INDEX, NO_INDEX};
        const CellType type = simple ? recognise(cell, v) : CellType::polyhedron;
        result.shape[c] = type;
        const int nCorners = type == CellType::polyhedron ? 0 : shapeVertexCount(toCellShape(type));
        result.vertices.appendRow(v, v + nCorners);
    }
    return result;
}

} // namespace pd
