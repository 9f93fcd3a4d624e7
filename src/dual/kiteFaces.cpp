// kiteFaces: the dual faces between the dual cells of one multi-cell point, made of the kites
// [p, mid(e1), centre(f), mid(e2)] of its cut primal faces.   out: one face per chain of kites
#include "dual/DualAssembly.hpp"

#include "core/Mask.hpp"
#include <tuple>

namespace pd::assembly
{

namespace
{

struct Kite
{
    label back, front, start, centre, end; // loop p -> start -> centre -> end
    bool surface;                          // on an internal surface (not chained with others)
};

// The kites of the primal faces at p whose two cells are in different sectors, oriented from
// the lower dual cell to the higher, sorted by sector pair, surface flag and start.
void kitesAt(const PolyMesh& primal, const DualCellOf& dualCell, DualPoints& points,
             const Mask* cutFaces, label p, std::vector<Kite>& kites)
{
    const label nInternal = primal.nInternalFaces();
    const auto& pointFaces = primal.pointFaces();
    kites.clear();
    for (label f : pointFaces[p])
    {
        if (f >= nInternal) continue;
        label back = dualCell(p, primal.owner[f]), front = dualCell(p, primal.neighbour[f]);
        if (back == front) continue;
        const auto face = primal.faces[f];
        const label k = static_cast<label>(face.size());
        const label i = static_cast<label>(std::find(face.begin(), face.end(), p) - face.begin());
        const auto fe = primal.faceEdges()[f];
        PD_ASSERT(!points.faceCentrePoint.empty() && points.faceCentrePoint[f] != NO_INDEX);
        label start = points.midpointOf(primal, fe[i]);
        label end = points.midpointOf(primal, fe[(i + k - 1) % k]);
        if (back > front) std::swap(back, front), std::swap(start, end);
        const bool surface = cutFaces && !cutFaces->empty() && (*cutFaces)[f];
        kites.push_back({back, front, start, points.faceCentrePoint[f], end, surface});
    }
    // Kites on an internal surface make faces of their own (the surface's faceZone or
    // baffles), apart from the kites of the faces that continue it beyond a free edge.
    std::sort(kites.begin(), kites.end(),
              [](const Kite& x, const Kite& y)
              {
                  return std::tie(x.back, x.front, x.surface, x.start) <
                         std::tie(y.back, y.front, y.surface, y.start);
              });
}

// The faces of one group of kites (kites[g, h): one sector pair, one surface flag), chained
// through their shared midpoints: each kite starts where another ends, except a chain's first.
// `pointId` is p's dual point.
void chainKites(const std::vector<Kite>& kites, std::size_t g, std::size_t h, label pointId,
                std::vector<label>& loop, FaceSet& out)
{
    Mask done(h - g, false);
    auto isEnd = [&](label point)
    {
        for (std::size_t x = g; x < h; ++x)
            if (kites[x].end == point) return true;
        return false;
    };
    auto emitChain = [&](std::size_t first)
    {
        loop.assign({pointId, kites[first].start});
        std::size_t x = first;
        for (;;)
        {
            done[x - g] = true;
            loop.push_back(kites[x].centre);
            loop.push_back(kites[x].end);
            std::size_t next = h;
            for (std::size_t y = g; y < h; ++y)
                if (!done[y - g] && kites[y].start == kites[x].end) next = y;
            if (next == h) break;
            x = next;
        }
        if (loop.back() == loop[1])
        {
            // A closed ring around p (an internal point on a surface): p is inside it.
            loop.pop_back();
            loop.erase(loop.begin());
        }
        PD_ASSERT(loop.front() != NO_INDEX); // an open fan of kites starts at p, a dual point
        appendFace(out, loop, kites[first].back, kites[first].front, NO_INDEX);
    };
    for (std::size_t x = g; x < h; ++x)
        if (!isEnd(kites[x].start)) emitChain(x);
    for (std::size_t x = g; x < h; ++x)
        if (!done[x - g]) emitChain(x);
}

} // namespace

// A single kite can lean far from the line between the two cell centres; the union of a chain
// follows the cut surface. Serial: few points are multi-cell, and the midpoints they number
// are appended in point order.
FaceSet kiteFaces(const PolyMesh& primal, const DualCellOf& dualCell, DualPoints& points,
                  const Mask* cutFaces)
{
    FaceSet out;
    std::vector<label> loop;
    loop.reserve(64);
    std::vector<Kite> kites;
    const CellSplit& split = dualCell.split;
    for (label p = 0; p < primal.nPoints() && !split.sector.values.empty(); ++p)
    {
        if (split.sector[p].empty()) continue;
        kitesAt(primal, dualCell, points, cutFaces, p, kites);
        for (std::size_t g = 0; g < kites.size();)
        {
            std::size_t h = g;
            while (h < kites.size() && kites[h].back == kites[g].back &&
                   kites[h].front == kites[g].front && kites[h].surface == kites[g].surface)
                ++h;
            chainKites(kites, g, h, points.keptPoint[p], loop, out);
            g = h;
        }
    }
    return out;
}

} // namespace pd::assembly
