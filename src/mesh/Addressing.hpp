#pragma once
// Builders of derived addressing, one relation per source file, each count-then-fill on flat
// arrays. PolyMesh caches their results; they are free functions so other layers (the dual
// builder) can run them on partial data.
#include "core/BucketScatter.hpp"
#include "core/CompactList.hpp"
#include "mesh/PolyMesh.hpp"

#include <vector>

namespace pd
{

// edges (nEdges, sorted by (start, end)) and faceEdges (same layout as faces: the edge from
// vertex i to vertex i+1 of each face), by bucketing face sides on their lower point.
void buildEdges(const labelCompactList& faces, label nPoints, std::vector<Edge>& edges,
                labelCompactList& faceEdges);

// faceEdges of the boundary faces only (nBoundaryFaces, same layout as their loops), by lookup
// in the sorted edge list: for the users that need no more (the dual's boundary), without
// building faceEdges for every face.
labelCompactList buildBoundaryFaceEdges(const labelCompactList& faces, label nInternalFaces,
                                        const std::vector<Edge>& edges, label nPoints);

// Every side v_i -> v_i+1 of every face, bucketed by its lower point (see bucketScatter):
// item(f, i, v_i, v_i+1) makes the side's item. bucketStart (nPoints+1); items in face order
// within each bucket. The edges are the distinct upper points of each bucket.
template <class Item, class MakeItem, class Allocate, class Store>
void bucketFaceSidesTo(const labelCompactList& faces, label nPoints, MakeItem&& item,
                       std::vector<label>& bucketStart, Allocate&& allocate, Store&& store)
{
    bucketScatterTo<Item>(
        nPoints, faces.size(),
        [&](label f, auto&& emit)
        {
            const auto face = faces[f];
            const std::size_t k = face.size();
            for (std::size_t i = 0; i < k; ++i)
            {
                const label a = face[i], b = face[i + 1 < k ? i + 1 : 0];
                emit(a < b ? a : b, item(f, i, a, b));
            }
        },
        bucketStart, allocate, store);
}

template <class Item, class MakeItem>
void bucketFaceSides(const labelCompactList& faces, label nPoints, MakeItem&& item,
                     std::vector<label>& bucketStart, RawVector<Item>& items)
{
    bucketFaceSidesTo<Item>(
        faces, nPoints, item, bucketStart, [&](std::size_t total) { items.resize(total); },
        [&](std::size_t at, const Item& value) { items[at] = value; });
}

// Keeps only the points some label of `vertexLabels` names, in their order; returns the new
// label of every old point (NO_INDEX for the dropped ones).
std::vector<label> compactUsedPoints(std::vector<Vec3>& points,
                                     std::span<const label> vertexLabels);

// Drops the points no face uses (renumbering faces); returns how many were dropped.
label removeUnusedPoints(PolyMesh& mesh);

// Number of distinct edges of `faces` (for summaries: cheaper than building them).
label countEdges(const labelCompactList& faces, label nPoints);

// Inverts a CSR relation: for rows r of `list` containing value v, result[v] holds r
// (rows ascending). nTargets is the number of distinct values.
labelCompactList invertCompactList(const labelCompactList& list, label nTargets);
// The same for rows [firstRow, lastRow) only (e.g. the boundary faces: result[v] holds the
// boundary faces using point or edge v).
labelCompactList invertCompactList(const labelCompactList& list, label nTargets, label firstRow,
                                   label lastRow);

// The rows of invertCompactList for a few of the targets only: result[rowOfTarget[v]] holds
// the rows of `list` containing v (rows ascending) for each target v whose rowOfTarget[v] is not
// NO_INDEX (nRows distinct rows), without the whole inversion's memory and time (the quality
// stage's few thousand candidates among the 2.2M-tet cube's 2.3M dual points: 0.25 s, 78 MB).
labelCompactList invertCompactListFor(const labelCompactList& list,
                                      const std::vector<label>& rowOfTarget, label nRows);

// pointEdges (nPoints): edges at each point, ascending.
labelCompactList buildPointEdges(const std::vector<Edge>& edges, label nPoints);

// cellFaces (nCells): faces of each cell, ascending.
labelCompactList buildCellFaces(const std::vector<label>& owner,
                                const std::vector<label>& neighbour, label nCells);

// pointCells (nPoints): cells around each point, ascending and unique, from cellFaces.
labelCompactList buildPointCells(const labelCompactList& cellFaces, const labelCompactList& faces,
                                 label nPoints);

// cellPoints (nCells): points of each cell, ascending and unique.
labelCompactList buildCellPoints(const labelCompactList& cellFaces, const labelCompactList& faces,
                                 label nPoints);

} // namespace pd
