#include "mesh/ShapeMesh.hpp"

#include "mesh/Addressing.hpp"
#include "mesh/SpatialOrder.hpp"

#include "core/BucketScatter.hpp"
#include "core/KeyGroups.hpp"
#include "core/Profile.hpp"
#include "core/RawVector.hpp"

#include "core/Error.hpp"
#include "core/PackedId.hpp"
#include "core/Threads.hpp"

#include "core/Mask.hpp"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <span>
#include <stdexcept>

namespace pd
{

namespace
{

// A surface element in a field whose values >= 0 are CellFace codes (a face occurrence's `who`,
// a slot's partner).
using SurfaceElementCode = NegativeCode<struct SurfaceElementTag>;

constexpr ShapeFaces tetFaces{4, {3, 3, 3, 3}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
constexpr ShapeFaces pyramidFaces{
    5, {4, 3, 3, 3, 3}, {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}};
constexpr ShapeFaces prismFaces{
    5, {3, 3, 4, 4, 4}, {{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {0, 3, 5, 2}}};
constexpr ShapeFaces hexFaces{
    6,
    {4, 4, 4, 4, 4, 4},
    {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {0, 4, 7, 3}}};

// Signed volume of a shape from its outward faces (pyramids to the vertex average).
double shapeVolume(CellShape shape, std::span<const label> v, const std::vector<Vec3>& points)
{
    const ShapeFaces& sf = shapeFaces(shape);
    Vec3 centre;
    for (label p : v) centre += points[p];
    centre /= static_cast<double>(v.size());
    double volume = 0;
    for (int f = 0; f < sf.nFaces; ++f)
    {
        const Vec3& a = points[v[sf.vertex[f][0]]];
        for (int i = 1; i + 1 < sf.nVertices[f]; ++i)
        {
            const Vec3& b = points[v[sf.vertex[f][i]]];
            const Vec3& c = points[v[sf.vertex[f][i + 1]]];
            volume += dot(cross(b - a, c - a), a - centre);
        }
    }
    return volume / 6.0;
}

// An element this flat, relative to the cube of its bounding-box diagonal, has zero volume in
// double precision for any practical purpose (Gmsh's worst slivers are above 1e-6).
constexpr double degenerateVolume = 1e-13;

double cube(double x)
{
    return x * x * x;
}

double boxDiagonal(std::span<const label> v, const std::vector<Vec3>& points)
{
    Vec3 lo = points[v[0]], hi = lo;
    for (label p : v)
        for (int k = 0; k < 3; ++k)
        {
            lo[k] = std::min(lo[k], points[p][k]);
            hi[k] = std::max(hi[k], points[p][k]);
        }
    return mag(hi - lo);
}

const char* shapeName(CellShape shape)
{
    switch (shape)
    {
    case CellShape::tet:
        return "tetrahedron";
    case CellShape::pyramid:
        return "pyramid";
    case CellShape::prism:
        return "prism";
    case CellShape::hex:
        break;
    }
    return "hexahedron";
}

// "element 12 (tetrahedron)": the number the file gives the element (inputCell: the cells'
// input positions when they have been renumbered, else empty).
std::string elementName(const ShapeMesh& shapes, std::span<const label> inputCell, label c)
{
    const label input = inputCell.empty() ? c : inputCell[c];
    const std::uint64_t tag = shapes.cellTag.empty()
                                  ? shapes.firstCellTag + static_cast<std::uint64_t>(input)
                                  : shapes.cellTag[input];
    return "element " + std::to_string(tag) + " (" + shapeName(shapes.cellShape[c]) + ")";
}

// Where an element is: its vertex average.
std::string describeElement(const ShapeMesh& shapes, label c)
{
    Vec3 centre;
    const auto v = shapes.cellVertices[c];
    for (label p : v) centre += shapes.points[p];
    centre /= static_cast<double>(v.size());
    char buffer[128];
    std::snprintf(buffer, sizeof buffer, "centred at (%.6g %.6g %.6g)", centre.x, centre.y,
                  centre.z);
    return buffer;
}

// Reverses the orientation of an inverted element by a vertex permutation.
void flipShape(CellShape shape, std::span<label> v)
{
    switch (shape)
    {
    case CellShape::tet:
        std::swap(v[1], v[2]);
        break;
    case CellShape::pyramid:
        std::swap(v[1], v[3]);
        break;
    case CellShape::prism:
        for (int i = 0; i < 3; ++i) std::swap(v[i], v[i + 3]);
        break;
    case CellShape::hex:
        for (int i = 0; i < 4; ++i) std::swap(v[i], v[i + 4]);
        break;
    }
}

// One face occurrence, bucketed by its lowest vertex; the other vertices sorted: the next two
// packed in `rest01` (one integer compare instead of an array compare), the fourth in `rest2`
// (NO_INDEX for triangles). `who` >= 0 is a CellFace, < 0 a SurfaceElementCode. Labels
// are below 2^31, so bit 31 of rest01 is free: it holds the loop's winding (whether the
// lowest vertex's successor is lower than its predecessor), which two occurrences of one face
// share only when their cells lie on the same side of it (duplicated or folded elements).
constexpr std::uint64_t windingBit = std::uint64_t{1} << 31;
struct FaceKey
{
    std::uint64_t rest01;
    label rest2;
    label who;
    std::uint64_t vertices() const { return rest01 & ~windingBit; }
    bool winding() const { return (rest01 & windingBit) != 0; }
    bool sameFace(const FaceKey& b) const { return vertices() == b.vertices() && rest2 == b.rest2; }
};

// By the sorted vertices, then cells (who >= 0, higher first) before elements.
inline bool faceKeyLess(const FaceKey& a, const FaceKey& b)
{
    if (a.vertices() != b.vertices()) return a.vertices() < b.vertices();
    if (a.rest2 != b.rest2) return a.rest2 < b.rest2;
    return a.who > b.who;
}

// What one group of equal keys (one face) makes.
struct FaceGroup
{
    int nCellFaces = 0;
    label cellFace[2] = {NO_INDEX, NO_INDEX}; // first two `who` of cells
    label element = NO_INDEX;                 // first surface element
    int nElements = 0;
    bool winding[2] = {false, false}; // of the first two cells' loops
    // Two cells on the same side of their shared face.
    bool overlapping() const { return nCellFaces == 2 && winding[0] == winding[1]; }
};

template <class It> FaceGroup readGroup(It first, It last)
{
    FaceGroup g;
    for (auto it = first; it != last; ++it)
    {
        if (it->who >= 0)
        {
            if (g.nCellFaces < 2)
            {
                g.cellFace[g.nCellFaces] = it->who;
                g.winding[g.nCellFaces] = it->winding();
            }
            ++g.nCellFaces;
        }
        else
        {
            if (g.element == NO_INDEX) g.element = SurfaceElementCode::of(it->who).index;
            ++g.nElements;
        }
    }
    return g;
}

// old -> new point labels (NO_INDEX for dropped points), applied to vertex lists in place.
void remapVertices(RawVector<label>& vertices, const std::vector<label>& newPoint)
{
    const std::size_t n = vertices.size();
#pragma omp parallel for schedule(static) if (pd::worthThreads(n))
    for (std::size_t i = 0; i < n; ++i)
        if (vertices[i] != NO_INDEX) vertices[i] = newPoint[vertices[i]];
}

// Points along the Z-order curve; newPoint (input -> compact label) composed with the order.
void sortPointsSpatially(std::vector<Vec3>& points, std::vector<label>& newPoint)
{
    const std::vector<label> curve = mortonOrder(points);
    const label n = static_cast<label>(points.size());
    std::vector<label> rank(n);
    std::vector<Vec3> sorted(n);
    for (label k = 0; k < n; ++k)
    {
        rank[curve[k]] = k;
        sorted[k] = points[curve[k]];
    }
    points = std::move(sorted);
    for (label& p : newPoint)
        if (p != NO_INDEX) p = rank[p];
}

// One shape throughout (a tet mesh, a hex mesh): whole rows, with the region and the input
// position, go through the counting sort and come out in place; the row offsets stay.
template <int K>
RawVector<label> sortUniformCells(ShapeMesh& shapes, label nPoints, const RawVector<label>& lowest)
{
    const label nCells = static_cast<label>(shapes.cellShape.size());
    const bool hasRegions = shapes.cellRegion.size() == static_cast<std::size_t>(nCells);
    struct Row
    {
        label vertex[K];
        label region, input;
    };
    std::vector<label> bucketStart;
    RawVector<Row> rows;
    bucketScatter<Row>(
        nPoints, nCells,
        [&](label c, auto&& emit)
        {
            Row r;
            std::copy_n(shapes.cellVertices.values.data() + static_cast<std::size_t>(K) * c, K,
                        r.vertex);
            r.region = hasRegions ? shapes.cellRegion[c] : NO_INDEX;
            r.input = c;
            emit(lowest[c], r);
        },
        bucketStart, rows);
    RawVector<label> inputCell(nCells);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nCells))
    for (label c = 0; c < nCells; ++c)
    {
        std::copy_n(rows[c].vertex, K,
                    shapes.cellVertices.values.data() + static_cast<std::size_t>(K) * c);
        if (hasRegions) shapes.cellRegion[c] = rows[c].region;
        inputCell[c] = rows[c].input;
    }
    return inputCell;
}

// Cells reordered by their lowest point (a counting sort, input order within a point), so
// cells that share points sit together. Returns new -> input cell.
RawVector<label> sortCellsByLowestPoint(ShapeMesh& shapes, label nPoints)
{
    const label nCells = static_cast<label>(shapes.cellShape.size());
    RawVector<label> lowest(nCells);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nCells))
    for (label c = 0; c < nCells; ++c)
    {
        const auto v = shapes.cellVertices[c];
        lowest[c] = *std::min_element(v.begin(), v.end());
    }
    const bool oneShape = std::adjacent_find(shapes.cellShape.begin(), shapes.cellShape.end(),
                                             std::not_equal_to<>()) == shapes.cellShape.end();
    if (oneShape && shapes.cellShape[0] == CellShape::tet)
        return sortUniformCells<4>(shapes, nPoints, lowest);
    if (oneShape && shapes.cellShape[0] == CellShape::hex)
        return sortUniformCells<8>(shapes, nPoints, lowest);
    std::vector<label> bucketStart;
    RawVector<label> inputCell;
    bucketScatter<label>(
        nPoints, nCells, [&](label c, auto&& emit) { emit(lowest[c], c); }, bucketStart, inputCell);
    RawVector<label>().swap(lowest);
    labelCompactList vertices;
    vertices.offsets.resize(nCells + 1);
    vertices.offsets[0] = 0;
    for (label c = 0; c < nCells; ++c)
        vertices.offsets[c + 1] = vertices.offsets[c] + shapes.cellVertices.rowSize(inputCell[c]);
    vertices.values.resize(vertices.offsets.back());
    std::vector<CellShape> shape(nCells);
    const bool hasRegions = shapes.cellRegion.size() == static_cast<std::size_t>(nCells);
    std::vector<label> region(hasRegions ? nCells : 0);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nCells))
    for (label c = 0; c < nCells; ++c)
    {
        const label from = inputCell[c];
        const auto v = shapes.cellVertices[from];
        std::copy(v.begin(), v.end(), vertices.values.begin() + vertices.offsets[c]);
        shape[c] = shapes.cellShape[from];
        if (hasRegions) region[c] = shapes.cellRegion[from];
    }
    shapes.cellVertices = std::move(vertices);
    shapes.cellShape = std::move(shape);
    if (hasRegions) shapes.cellRegion = std::move(region);
    return inputCell;
}

// Drops points no cell uses and, for MeshOrder::spatial, numbers points along the Z-order
// curve and cells by their lowest point. Returns new -> input cell (empty: input order kept).
RawVector<label> compactAndOrder(ShapeMesh& shapes, ConversionReport& report, MeshOrder order)
{
    RawVector<label> inputCell;
    {
        PD_PROFILE("compact points");
        const label nOldPoints = static_cast<label>(shapes.points.size());
        std::vector<label> newPoint = compactUsedPoints(shapes.points, shapes.cellVertices.values);
        report.unusedPointsDropped = nOldPoints - static_cast<label>(shapes.points.size());
        shapes.points.shrink_to_fit();
        if (order == MeshOrder::spatial) sortPointsSpatially(shapes.points, newPoint);
        remapVertices(shapes.cellVertices.values, newPoint);
        remapVertices(shapes.boundaryFaces.values, newPoint);
    }
    if (order == MeshOrder::spatial)
    {
        PD_PROFILE("order cells");
        inputCell = sortCellsByLowestPoint(shapes, static_cast<label>(shapes.points.size()));
    }
    return inputCell;
}

// Inverted elements are turned the right way out; degenerate ones are an error, since the
// dual of a flat element is not a mesh. Run after the renumbering, which gives these reads of
// points their locality; the error names the file's first degenerate element.
void orientElements(ShapeMesh& shapes, std::span<const label> inputCell,
                    const std::string& fileName, ConversionReport& report)
{
    PD_PROFILE("element volumes");
    const label nCells = static_cast<label>(shapes.cellShape.size());
    auto inputOf = [&](label c) { return inputCell.empty() ? c : inputCell[c]; };
    label nInverted = 0, firstDegenerate = labelMax;
#pragma omp parallel for schedule(static) reduction(+ : nInverted) reduction(min : firstDegenerate) if (pd::worthThreads(nCells))
    for (label c = 0; c < nCells; ++c)
    {
        auto v = shapes.cellVertices[c];
        const double volume = shapeVolume(shapes.cellShape[c], v, shapes.points);
        if (std::abs(volume) <= degenerateVolume * cube(boxDiagonal(v, shapes.points)))
            firstDegenerate = std::min(firstDegenerate, inputOf(c));
        else if (volume < 0)
        {
            flipShape(shapes.cellShape[c], v);
            ++nInverted;
        }
    }
    if (firstDegenerate != labelMax)
    {
        label c = firstDegenerate;
        if (!inputCell.empty())
            c = static_cast<label>(std::find(inputCell.begin(), inputCell.end(), firstDegenerate) -
                                   inputCell.begin());
        throw InputError(fileName, 0,
                         elementName(shapes, inputCell, c) +
                             " has zero volume: " + describeElement(shapes, c) +
                             "; remove or fix it (the dual of a degenerate element is not a mesh)");
    }
    report.invertedCellsFixed = nInverted;
}

// The key of one face occurrence (a cell's local face or a surface element) with its bucket,
// the loop's lowest vertex.
inline std::pair<label, FaceKey> faceKeyOf(const label* loop, int n, label who)
{
    label sorted[4] = {NO_INDEX, NO_INDEX, NO_INDEX, NO_INDEX};
    for (int i = 0; i < n; ++i) // insertion sort of 3 or 4 labels
    {
        label v = loop[i];
        int j = i;
        for (; j > 0 && sorted[j - 1] > v; --j) sorted[j] = sorted[j - 1];
        sorted[j] = v;
    }
    int lowest = 0;
    for (int i = 1; i < n; ++i)
        if (loop[i] < loop[lowest]) lowest = i;
    const bool winding = loop[(lowest + 1) % n] < loop[(lowest + n - 1) % n];
    const std::uint64_t rest01 = static_cast<std::uint64_t>(static_cast<std::uint32_t>(sorted[1]))
                                     << 32 |
                                 static_cast<std::uint32_t>(sorted[2]) | (winding ? windingBit : 0);
    return std::pair{sorted[0], FaceKey{rest01, n == 4 ? sorted[3] : NO_INDEX, who}};
}

// Which surface elements take part in the matching: those whose points all survived the
// compaction (an element on a point no cell uses lies on no face). A loop that is not a
// triangle or a quad is an error.
Mask matchableElements(const ShapeMesh& shapes, const std::string& fileName)
{
    const label nElements = shapes.boundaryFaces.size();
    Mask elementValid(nElements, true);
    for (label e = 0; e < nElements; ++e)
    {
        const auto loop = shapes.boundaryFaces[e];
        if (loop.size() != 3 && loop.size() != 4)
            throw InputError(fileName, 0,
                             "boundary element with " + std::to_string(loop.size()) + " vertices");
        if (std::find(loop.begin(), loop.end(), NO_INDEX) != loop.end())
            elementValid[e] = false; // uses a point no cell uses
    }
    return elementValid;
}

// All face occurrences (cell faces, then surface elements), bucketed by lowest vertex; each
// bucket is sorted by a total order when it is matched.
struct FaceKeys
{
    std::vector<label> bucketStart;
    RawVector<FaceKey> keys;
};

FaceKeys bucketFaceKeys(const ShapeMesh& shapes, const Mask& elementValid)
{
    const label nCells = static_cast<label>(shapes.cellShape.size());
    const label nElements = shapes.boundaryFaces.size();
    FaceKeys out;
    bucketScatter<FaceKey>(
        static_cast<label>(shapes.points.size()), nCells + nElements,
        [&](label s, auto&& emit)
        {
            if (s < nCells)
            {
                const ShapeFaces& sf = shapeFaces(shapes.cellShape[s]);
                const auto v = shapes.cellVertices[s];
                for (int f = 0; f < sf.nFaces; ++f)
                {
                    label loop[4];
                    for (int i = 0; i < sf.nVertices[f]; ++i) loop[i] = v[sf.vertex[f][i]];
                    const auto [bucket, key] =
                        faceKeyOf(loop, sf.nVertices[f], CellFace::of(s, f).code);
                    emit(bucket, key);
                }
                return;
            }
            const label e = s - nCells;
            if (!elementValid[e]) return;
            const auto [bucket, key] = faceKeyOf(shapes.boundaryFaces[e].data(),
                                                 static_cast<int>(shapes.boundaryFaces.rowSize(e)),
                                                 SurfaceElementCode{e}.code());
            emit(bucket, key);
        },
        out.bucketStart, out.keys);
    return out;
}

// Calls visit(group) for each group of equal keys (one face) of a sorted bucket.
template <class Visit> void forEachFaceGroup(FaceKey* first, FaceKey* last, Visit&& visit)
{
    for (FaceKey* it = first; it != last;)
    {
        FaceKey* groupEnd = it + 1;
        while (groupEnd != last && groupEnd->sameFace(*it)) ++groupEnd;
        visit(readGroup(it, groupEnd));
        it = groupEnd;
    }
}

// What lies across each cell-local face ("slot", numbered cell by cell):
//   partner[slot] >= 0    CellFace of the cell on the other side
//   partner[slot] == NO_INDEX   a boundary face no surface element tags (defaultFaces)
//   partner[slot] <= -2   a boundary face tagged by a surface element (SurfaceElementCode)
struct FaceMatch
{
    std::vector<label> slotStart; // (nCells + 1) each cell's first slot
    std::vector<label> partner;
    std::vector<label> taggedInternal; // surface elements on internal faces (internal surfaces)
    label slotOf(label who) const { return slotStart[CellFace{who}.cell()] + CellFace{who}.face(); }
};

std::vector<label> cellSlotStart(const ShapeMesh& shapes)
{
    const label nCells = static_cast<label>(shapes.cellShape.size());
    std::vector<label> slotStart(nCells + 1);
    slotStart[0] = 0;
    for (label c = 0; c < nCells; ++c)
        slotStart[c + 1] = slotStart[c] + shapeFaces(shapes.cellShape[c]).nFaces;
    return slotStart;
}

// The first offending face in bucket order (bucket firstBad), as a serial scan would report
// it: a face of more than two cells, or two cells on the same side of their face.
[[noreturn]] void throwBadFace(FaceKeys& faceKeys, label firstBad, const ShapeMesh& shapes,
                               std::span<const label> inputCell, const std::string& fileName)
{
    forEachFaceGroup(
        faceKeys.keys.data() + faceKeys.bucketStart[firstBad],
        faceKeys.keys.data() + faceKeys.bucketStart[firstBad + 1],
        [&](const FaceGroup& g)
        {
            if (g.nCellFaces > 2)
                throw InputError(
                    fileName, 0,
                    "non-conforming mesh: a face of " +
                        elementName(shapes, inputCell, CellFace{g.cellFace[0]}.cell()) + " " +
                        describeElement(shapes, CellFace{g.cellFace[0]}.cell()) + " is shared by " +
                        std::to_string(g.nCellFaces) +
                        " volume elements (expected at most 2: duplicated or "
                        "overlapping elements)");
            if (g.overlapping())
                throw InputError(
                    fileName, 0,
                    "overlapping elements: " +
                        elementName(shapes, inputCell, CellFace{g.cellFace[1]}.cell()) + " and " +
                        elementName(shapes, inputCell, CellFace{g.cellFace[0]}.cell()) + " " +
                        describeElement(shapes, CellFace{g.cellFace[0]}.cell()) +
                        " lie on the same side of a shared face (a duplicated or folded element)");
        });
    throw std::logic_error("polyMeshFromShapes: no bad face in the bucket that had one");
}

// Sorts a bucket of face keys (those of one lowest vertex) by faceKeyLess, a total order on
// them, so the result is std::sort's: grouped by the second-lowest vertex (KeyGroups: a bucket
// holds a few dozen keys on a handful of such vertices), then each group sorted on its own (a
// few keys). std::sort of the whole bucket took 14 ms of the 300k-tet cube's matching.
class FaceKeySorter
{
  public:
    explicit FaceKeySorter(label nPoints) : bySecond_(nPoints) {}

    void sort(FaceKey* first, FaceKey* last)
    {
        auto second = [](const FaceKey& k) { return static_cast<label>(k.rest01 >> 32); };
        const auto n = static_cast<label>(last - first);
        bySecond_.count(n, [&](label i) { return second(first[i]); });
        grouped_.resize(static_cast<std::size_t>(n));
        for (const FaceKey* k = first; k != last; ++k) grouped_[bySecond_.take(second(*k))] = *k;
        std::copy(grouped_.begin(), grouped_.end(), first);
        for (FaceKey* run = first; run != last;)
        {
            FaceKey* runEnd = run + 1;
            while (runEnd != last && second(*runEnd) == second(*run)) ++runEnd;
            std::sort(run, runEnd,
                      [](const FaceKey& a, const FaceKey& b)
                      { return faceKeyLess(a, b); }); // a lambda inlines, a function pointer not
            run = runEnd;
        }
    }

  private:
    KeyGroups bySecond_;
    std::vector<FaceKey> grouped_;
};

// Groups equal keys: two cell faces make an internal face, one a boundary face (patch from a
// matching surface element, else defaultFaces). Buckets are independent and every slot is in
// exactly one group: sorted and matched in parallel.
FaceMatch matchFaces(const ShapeMesh& shapes, std::span<const label> inputCell,
                     const std::string& fileName, ConversionReport& report)
{
    FaceMatch match;
    FaceKeys faceKeys;
    Mask elementValid;
    {
        PD_PROFILE("face keys");
        match.slotStart = cellSlotStart(shapes);
        elementValid = matchableElements(shapes, fileName);
        faceKeys = bucketFaceKeys(shapes, elementValid);
    }
    PD_PROFILE("match faces");
    const label nPoints = static_cast<label>(shapes.points.size());
    std::vector<label>& partner = match.partner;
    partner.assign(match.slotStart.back(), NO_INDEX);
    label nUnmatched = 0;
    for (bool valid : elementValid) nUnmatched += valid ? 0 : 1;
    label firstBad = labelMax, nDefault = 0, nInternalElements = 0;
#pragma omp parallel reduction(+ : nUnmatched, nDefault, nInternalElements) reduction(min : firstBad) if (pd::worthThreads(nPoints))
    {
        FaceKeySorter sorter(nPoints);
#pragma omp for schedule(dynamic, 512)
        for (label p = 0; p < nPoints; ++p)
        {
            FaceKey* first = faceKeys.keys.data() + faceKeys.bucketStart[p];
            FaceKey* last = faceKeys.keys.data() + faceKeys.bucketStart[p + 1];
            sorter.sort(first, last);
            forEachFaceGroup(first, last,
                             [&](const FaceGroup& g)
                             {
                                 if (g.nCellFaces > 2 || g.overlapping())
                                     firstBad = std::min(firstBad, p);
                                 if (g.nCellFaces == 0 || g.nCellFaces > 2)
                                 {
                                     nUnmatched += g.nCellFaces == 0 ? g.nElements : 0;
                                     return;
                                 }
                                 if (g.nCellFaces == 2)
                                 {
                                     partner[match.slotOf(g.cellFace[0])] = g.cellFace[1];
                                     partner[match.slotOf(g.cellFace[1])] = g.cellFace[0];
                                     nInternalElements += g.nElements;
                                     if (g.element != NO_INDEX)
                                     {
#pragma omp critical(taggedInternalFaces)
                                         match.taggedInternal.push_back(g.element);
                                     }
                                 }
                                 else
                                 {
                                     partner[match.slotOf(g.cellFace[0])] =
                                         g.element == NO_INDEX
                                             ? NO_INDEX
                                             : SurfaceElementCode{g.element}.code();
                                     nDefault += g.element == NO_INDEX ? 1 : 0;
                                     nUnmatched += g.nElements > 1 ? g.nElements - 1 : 0;
                                 }
                             });
        }
    }
    if (firstBad != labelMax) throwBadFace(faceKeys, firstBad, shapes, inputCell, fileName);
    report.defaultFaces = nDefault;
    report.internalBoundaryElements = nInternalElements;
    report.unmatchedBoundaryElements = nUnmatched;
    return match;
}

// The faces in OpenFOAM order, as the owner's CellFace (faceWho), and where each
// patch starts (the last patch is defaultFaces).
struct FaceOrder
{
    RawVector<label> faceWho;
    std::vector<label> patchStart; // (nPatches + 1)
    label nInternal = 0;
};

// Straight in OpenFOAM order, no reordering copy: internal faces cell by cell, each cell's
// faces towards higher cells by neighbour (upper-triangular); then boundary faces by patch,
// in cell order.
FaceOrder orderMatchedFaces(const ShapeMesh& shapes, const FaceMatch& match)
{
    const label nCells = static_cast<label>(shapes.cellShape.size());
    const std::vector<label>& slotStart = match.slotStart;
    const std::vector<label>& partner = match.partner;
    auto slotOf = [&](label who) { return match.slotOf(who); };
    auto ownsFace = [&](label c, label s)
    {
        const label across = partner[s];
        if (across < 0) return false;
        const label other = CellFace{across}.cell();
        return other > c || (other == c && slotOf(across) > s); // a cell facing itself: once
    };
    // Per cell, its owned internal faces and its boundary faces: counted in parallel, so the
    // boundary faces are listed in cell order without a serial scan of every slot.
    // Uninitialised (each entry is written below): a serial zeroing of fresh memory would be
    // the first touch of these 2.3 MB at 300k tets.
    RawVector<label> ownedStart(nCells + 1), boundaryStart(nCells + 1);
    ownedStart[0] = boundaryStart[0] = 0;
#pragma omp parallel for schedule(static) if (pd::worthThreads(nCells))
    for (label c = 0; c < nCells; ++c)
    {
        label n = 0, nb = 0;
        for (label s = slotStart[c]; s < slotStart[c + 1]; ++s)
        {
            n += ownsFace(c, s) ? 1 : 0;
            nb += partner[s] < 0 ? 1 : 0;
        }
        ownedStart[c + 1] = n;
        boundaryStart[c + 1] = nb;
    }
    for (label c = 0; c < nCells; ++c)
    {
        ownedStart[c + 1] += ownedStart[c];
        boundaryStart[c + 1] += boundaryStart[c];
    }
    FaceOrder out;
    out.nInternal = ownedStart.back();
    const label defaultPatch = static_cast<label>(shapes.patchNames.size());
    const label nPatches = defaultPatch + 1;
    auto patchOfSlot = [&](label s)
    {
        return partner[s] == NO_INDEX
                   ? defaultPatch
                   : shapes.boundaryPatch[SurfaceElementCode::of(partner[s]).index];
    };
    std::vector<label> boundaryWho(boundaryStart.back()); // CellFace codes, in cell order
#pragma omp parallel for schedule(static) if (pd::worthThreads(nCells))
    for (label c = 0; c < nCells; ++c)
    {
        label at = boundaryStart[c];
        for (label s = slotStart[c]; s < slotStart[c + 1]; ++s)
            if (partner[s] < 0)
                boundaryWho[at++] = CellFace::of(c, static_cast<int>(s - slotStart[c])).code;
    }
    std::vector<label>& patchStart = out.patchStart;
    patchStart.assign(nPatches + 1, 0);
    for (label who : boundaryWho) ++patchStart[patchOfSlot(slotOf(who)) + 1];
    patchStart[0] = out.nInternal;
    for (label q = 0; q < nPatches; ++q) patchStart[q + 1] += patchStart[q];
    RawVector<label>& faceWho = out.faceWho;
    faceWho.resize(patchStart.back());
#pragma omp parallel for schedule(static) if (pd::worthThreads(nCells))
    for (label c = 0; c < nCells; ++c)
    {
        label* first = faceWho.data() + ownedStart[c];
        label* last = first;
        for (label s = slotStart[c]; s < slotStart[c + 1]; ++s)
            if (ownsFace(c, s))
            {
                // Insertion by neighbour (a handful of faces per cell).
                const label who = CellFace::of(c, static_cast<int>(s - slotStart[c])).code;
                const label key = CellFace{partner[s]}.cell();
                label* j = last++;
                for (; j > first && CellFace{partner[slotOf(j[-1])]}.cell() > key; --j) *j = j[-1];
                *j = who;
            }
    }
    std::vector<label> cursor(patchStart.begin(), patchStart.end() - 1);
    for (label who : boundaryWho) faceWho[cursor[patchOfSlot(slotOf(who))]++] = who;
    return out;
}

// The mesh's faces, owner and neighbour in that order, each loop as the owner's shape lists
// it (outward, towards the neighbour).
PolyMesh meshFaces(const ShapeMesh& shapes, const FaceMatch& match, const FaceOrder& order)
{
    const label nFaces = static_cast<label>(order.faceWho.size());
    const label nInternal = order.nInternal;
    auto faceSize = [&](label who)
    { return shapeFaces(shapes.cellShape[CellFace{who}.cell()]).nVertices[CellFace{who}.face()]; };
    PolyMesh mesh;
    mesh.faces.offsets.resize(nFaces + 1);
    mesh.faces.offsets[0] = 0;
#pragma omp parallel for schedule(static) if (pd::worthThreads(nFaces))
    for (label i = 0; i < nFaces; ++i) mesh.faces.offsets[i + 1] = faceSize(order.faceWho[i]);
    for (label i = 0; i < nFaces; ++i) mesh.faces.offsets[i + 1] += mesh.faces.offsets[i];
    mesh.faces.values.resize(mesh.faces.offsets.back());
    mesh.owner.resize(nFaces);
    mesh.neighbour.resize(nInternal);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nFaces))
    for (label i = 0; i < nFaces; ++i)
    {
        const label who = order.faceWho[i];
        const label c = CellFace{who}.cell();
        const int f = CellFace{who}.face();
        const ShapeFaces& sf = shapeFaces(shapes.cellShape[c]);
        const auto v = shapes.cellVertices[c];
        label* out = mesh.faces.values.data() + mesh.faces.offsets[i];
        for (int k = 0; k < sf.nVertices[f]; ++k) out[k] = v[sf.vertex[f][k]];
        mesh.owner[i] = c;
        if (i < nInternal) mesh.neighbour[i] = CellFace{match.partner[match.slotOf(who)]}.cell();
    }
    return mesh;
}

// Internal surfaces (surface elements on internal faces: embedded surfaces, interfaces): their
// loops by sorted vertices, to find their faces: sorted loop -> (loop, patch).
using InternalSurfaces = std::map<std::vector<label>, std::pair<std::vector<label>, label>>;

InternalSurfaces internalSurfaceLoops(const ShapeMesh& shapes, std::vector<label> taggedInternal)
{
    std::sort(taggedInternal.begin(), taggedInternal.end());
    InternalSurfaces internalSurface;
    for (label e : taggedInternal)
    {
        const auto loop = shapes.boundaryFaces[e];
        std::vector<label> sorted(loop.begin(), loop.end());
        std::sort(sorted.begin(), sorted.end());
        internalSurface.try_emplace(std::move(sorted), std::vector<label>(loop.begin(), loop.end()),
                                    shapes.boundaryPatch[e]);
    }
    return internalSurface;
}

// Four labels in ascending order: a sorting network of five compare-exchanges.
inline void sortFour(label* v)
{
    auto order = [&](int i, int j)
    {
        const label low = std::min(v[i], v[j]), high = std::max(v[i], v[j]);
        v[i] = low;
        v[j] = high;
    };
    order(0, 1);
    order(2, 3);
    order(0, 2);
    order(1, 3);
    order(1, 2);
}

// The elements know their points: the cellPoints cache comes for free (the central points of
// the dual read it; building it from the faces costs several random reads per cell). Takes
// the cells' vertex lists.
void primeCellPointsFromElements(const PolyMesh& mesh, labelCompactList&& cellVertices)
{
    labelCompactList cellPoints;
    cellPoints.offsets = std::move(cellVertices.offsets);
    cellPoints.values = std::move(cellVertices.values);
    const label nCells = cellPoints.size();
    bool repeated = false; // collapsed elements (a hex with a repeated vertex): build it then
#pragma omp parallel for schedule(static) reduction(|| : repeated) if (pd::worthThreads(nCells))
    for (label c = 0; c < nCells; ++c)
    {
        auto row = cellPoints[c];
        if (row.size() == 4)
            sortFour(row.data()); // a tet: std::sort's call and loop took 6 ms at 300k tets
        else
            std::sort(row.begin(), row.end());
        repeated = repeated || std::adjacent_find(row.begin(), row.end()) != row.end();
    }
    if (!repeated) mesh.primeCellPoints(std::move(cellPoints));
}

// The patches in patchStart's order: the named ones, then defaultFaces.
void addPatches(PolyMesh& mesh, const std::vector<std::string>& patchNames,
                const std::vector<label>& patchStart)
{
    for (const auto& name : patchNames) mesh.patches.push_back({name, "patch", 0, 0, {}, {}});
    mesh.patches.push_back({"defaultFaces", "patch", 0, 0, {}, {}});
    const label nPatches = static_cast<label>(mesh.patches.size());
    for (label q = 0; q < nPatches; ++q)
    {
        mesh.patches[q].start = patchStart[q];
        mesh.patches[q].size = patchStart[q + 1] - patchStart[q];
    }
}

// One faceZone per internal surface (named after its physical surface), flipMap true where
// the face's normal opposes the surface elements'. Before empty patches are dropped: the
// surfaces name their patch by its index among all of them.
void addInternalSurfaceZones(PolyMesh& mesh, const InternalSurfaces& internalSurface)
{
    if (internalSurface.empty()) return;
    std::map<label, Zone> zones;
    std::vector<label> sorted;
    for (label f = 0; f < mesh.nInternalFaces(); ++f)
    {
        const auto loop = mesh.faces[f];
        sorted.assign(loop.begin(), loop.end());
        std::sort(sorted.begin(), sorted.end());
        const auto it = internalSurface.find(sorted);
        if (it == internalSurface.end()) continue;
        const std::vector<label>& element = it->second.first;
        const std::size_t at = static_cast<std::size_t>(
            std::find(element.begin(), element.end(), loop[0]) - element.begin());
        const bool same = element[(at + 1) % element.size()] == loop[1];
        Zone& z = zones[it->second.second];
        z.name = mesh.patches[it->second.second].name;
        z.labels.push_back(f);
        z.flipMap.push_back(!same);
    }
    for (auto& [patch, z] : zones) mesh.faceZones.push_back(std::move(z));
}

// One cellZone per region that has cells.
void addRegionZones(PolyMesh& mesh, const ShapeMesh& shapes, label nCells)
{
    if (shapes.regionNames.empty()) return;
    std::vector<std::vector<label>> zoneCells(shapes.regionNames.size());
    for (label c = 0; c < nCells; ++c)
        if (shapes.cellRegion[c] != NO_INDEX) zoneCells[shapes.cellRegion[c]].push_back(c);
    for (std::size_t z = 0; z < zoneCells.size(); ++z)
        if (!zoneCells[z].empty())
            mesh.cellZones.push_back({shapes.regionNames[z], std::move(zoneCells[z]), {}});
}

} // namespace

const ShapeFaces& shapeFaces(CellShape shape)
{
    switch (shape)
    {
    case CellShape::tet:
        return tetFaces;
    case CellShape::pyramid:
        return pyramidFaces;
    case CellShape::prism:
        return prismFaces;
    case CellShape::hex:
        break;
    }
    return hexFaces;
}

int shapeVertexCount(CellShape shape)
{
    switch (shape)
    {
    case CellShape::tet:
        return 4;
    case CellShape::pyramid:
        return 5;
    case CellShape::prism:
        return 6;
    case CellShape::hex:
        break;
    }
    return 8;
}

PolyMesh polyMeshFromShapes(ShapeMesh&& shapes, const std::string& fileName,
                            ConversionReport& report, MeshOrder order)
{
    const label nCells = static_cast<label>(shapes.cellShape.size());
    if (nCells == 0)
        throw InputError(
            fileName, 0,
            "the mesh has no volume elements (tetrahedra, hexahedra, prisms or pyramids)");
    if (nCells > labelMax / CellFace::maxFaces)
        throw InputError(fileName, 0, "too many cells for 32-bit labels");

    const RawVector<label> inputCell = compactAndOrder(shapes, report, order);
    orientElements(shapes, inputCell, fileName, report);
    FaceMatch match = matchFaces(shapes, inputCell, fileName, report);

    PolyMesh mesh;
    InternalSurfaces internalSurface;
    std::vector<label> patchStart;
    {
        PD_PROFILE("order faces");
        {
            FaceOrder faceOrder = orderMatchedFaces(shapes, match);
            mesh = meshFaces(shapes, match, faceOrder);
            patchStart = std::move(faceOrder.patchStart);
        }
        internalSurface = internalSurfaceLoops(shapes, std::move(match.taggedInternal));
        match = FaceMatch{};
        primeCellPointsFromElements(mesh, std::move(shapes.cellVertices));
        shapes.cellVertices = labelCompactList{};
        shapes.boundaryFaces = labelCompactList{};
        std::vector<CellShape>().swap(shapes.cellShape);
        std::vector<label>().swap(shapes.boundaryPatch);
        mesh.points = std::move(shapes.points);
        addPatches(mesh, shapes.patchNames, patchStart);
    }
    addInternalSurfaceZones(mesh, internalSurface);
    // Drop patches that received no faces (names that only tag curves, or no defaultFaces).
    std::erase_if(mesh.patches, [](const Patch& p) { return p.size == 0; });
    addRegionZones(mesh, shapes, nCells);
    return mesh;
}

} // namespace pd
