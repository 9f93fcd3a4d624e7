#pragma once
// EdgeLinks: around every primal edge a -> b, each face's crossing in the right-hand sense
// about the edge: the cell the walk leaves (`before`) and the one it enters (`after`).
//   offsets  (nEdges+1)   row of edge e: links[offsets[e] .. offsets[e+1])
//   links    (sum of the edges' face counts)
// A boundary face b (b = f - nInternalFaces) stands for the outside as outsideCode(b), so the ring
// of cells around an edge is a chain of links read from one contiguous row: no face loops,
// owners or neighbours are looked up while the rings are walked. A row lists the edge's faces
// in face order, but walkers do not rely on any order (a ring starts at its lowest cell).
#include "core/Label.hpp"
#include "core/PackedId.hpp"
#include "core/RawVector.hpp"
#include "mesh/PolyMesh.hpp"

#include <vector>

namespace pd
{

struct EdgeLink
{
    label before, after;
};

struct EdgeLinks
{
    std::vector<label> offsets;
    RawVector<EdgeLink> links;
};

// The code of boundary face b in a link (the outside beyond it), and back.
using OutsideFace = NegativeCode<struct OutsideFaceTag>;
constexpr label outsideCode(label b)
{
    return OutsideFace{b}.code();
}
constexpr bool isOutside(label x)
{
    return OutsideFace::holds(x);
}
constexpr label outsideFace(label x)
{
    return OutsideFace::of(x).index;
}

// The links of every edge of `mesh`. When the mesh's edges are not built yet they are made
// in the same pass (and cached in the mesh, without faceEdges, which the dual's fast path does
// not need); otherwise from faceEdges.
EdgeLinks buildEdgeLinks(const PolyMesh& mesh);

} // namespace pd
