#include "dual/Sectors.hpp"

#include "core/UnionFind.hpp"
#include "geometry/Polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <queue>

namespace pd
{

namespace
{

// Groups of the cells around p (local indices into `cells`) joined across the faces at p that
// are not cut; returns the number of groups, `side` the group of each cell.
int groupCells(const PolyMesh& primal, std::span<const label> cells,
               const std::vector<label>& faces, const Mask& cut, std::vector<label>& side)
{
    const label nInternal = primal.nInternalFaces();
    UnionFind sets(cells.size());
    auto local = [&](label c)
    { return static_cast<label>(std::lower_bound(cells.begin(), cells.end(), c) - cells.begin()); };
    for (std::size_t i = 0; i < faces.size(); ++i)
    {
        const label f = faces[i];
        if (f >= nInternal || cut[i]) continue;
        sets.unite(local(primal.owner[f]), local(primal.neighbour[f]));
    }
    side.assign(cells.size(), NO_INDEX);
    std::vector<label> group(cells.size(), NO_INDEX);
    int n = 0;
    for (std::size_t c = 0; c < cells.size(); ++c)
    {
        const label r = sets.find(static_cast<label>(c));
        if (group[r] == NO_INDEX) group[r] = n++;
        side[c] = group[r];
    }
    return n;
}

// The two neighbours of p in face f (a face at p): the ends of the edge of p's link that f is.
void sidesAtPoint(const PolyMesh& primal, label f, label p, label& a, label& b)
{
    const auto loop = primal.faces[f];
    const std::size_t k = loop.size();
    const std::size_t i =
        static_cast<std::size_t>(std::find(loop.begin(), loop.end(), p) - loop.begin());
    a = loop[(i + 1) % k];
    b = loop[(i + k - 1) % k];
}

// The cut faces at p as a path in p's link: its two ends (the neighbours of p on one cut face),
// its inner vertices, and the surface's normal at p (the cut faces' areas, oriented as the
// first one's, not normalised).
struct CutPath
{
    std::vector<label> ends, inner;
    Vec3 normal;
};

CutPath cutPathAt(const PolyMesh& primal, label p, const std::vector<label>& faces, const Mask& cut)
{
    CutPath out;
    std::vector<std::pair<label, int>> degree; // (neighbour, cut faces at it)
    Vec3 firstNormal;
    bool haveFirst = false;
    for (std::size_t i = 0; i < faces.size(); ++i)
    {
        if (!cut[i]) continue;
        label a, b;
        sidesAtPoint(primal, faces[i], p, a, b);
        for (label q : {a, b})
        {
            auto it = std::find_if(degree.begin(), degree.end(),
                                   [&](const auto& d) { return d.first == q; });
            if (it == degree.end())
                degree.push_back({q, 1});
            else
                ++it->second;
        }
        Vec3 c, area;
        faceCentreAndArea(primal.faces[faces[i]], primal.points, c, area);
        if (!haveFirst) firstNormal = area, haveFirst = true;
        out.normal += dot(area, firstNormal) >= 0 ? area : -1.0 * area;
    }
    for (const auto& [q, d] : degree) (d == 1 ? out.ends : out.inner).push_back(q);
    return out;
}

// The rim of a wall point's link: the far ends of its boundary edges, sorted.
std::vector<label> rimAt(const PolyMesh& primal, label p, const std::vector<label>& faces)
{
    std::vector<label> rim;
    for (std::size_t i = 0; i < faces.size(); ++i)
        if (faces[i] >= primal.nInternalFaces())
        {
            label a, b;
            sidesAtPoint(primal, faces[i], p, a, b);
            rim.push_back(a);
            rim.push_back(b);
        }
    std::sort(rim.begin(), rim.end());
    rim.erase(std::unique(rim.begin(), rim.end()), rim.end());
    return rim;
}

// The uncut internal faces at p as the links of a graph on p's neighbours, each costing its
// centre's distance from the surface's plane at p.
struct LinkGraph
{
    std::vector<label> nodes; // sorted neighbours of p
    std::vector<std::pair<std::pair<label, label>, std::pair<double, std::size_t>>>
        links;                                                        // ((a, b), (cost, slot))
    std::vector<std::vector<std::pair<label, std::size_t>>> adjacent; // (node, link)
    double scale = 0; // the farthest face centre from p

    // The node of neighbour q, or NO_INDEX.
    label node(label q) const
    {
        const auto it = std::lower_bound(nodes.begin(), nodes.end(), q);
        return it != nodes.end() && *it == q ? static_cast<label>(it - nodes.begin()) : NO_INDEX;
    }
};

// The surface's wedge at p, in its plane (unit `normal`): from the direction of ends[0] to
// that of ends[1], on the side the surface's faces lie. The closing path must go round the
// other side (beyond the free edge), not over the surface, so faces whose centre lies over the
// wedge cost extra.
LinkGraph closingGraph(const PolyMesh& primal, label p, const std::vector<label>& faces,
                       const Mask& cut, const Vec3& normal, const std::vector<label>& ends)
{
    const label nInternal = primal.nInternalFaces();
    const Vec3& x = primal.points[p];
    auto inPlane = [&](const Vec3& d) { return d - dot(d, normal) * normal; };
    const Vec3 r1 = inPlane(primal.points[ends[0]] - x);
    auto angleOf = [&](const Vec3& d)
    {
        const double a = std::atan2(dot(normal, cross(r1, d)), dot(r1, d));
        return a < 0 ? a + 2 * std::numbers::pi : a;
    };
    Vec3 inward;
    for (std::size_t i = 0; i < faces.size(); ++i)
        if (cut[i])
        {
            Vec3 c, area;
            faceCentreAndArea(primal.faces[faces[i]], primal.points, c, area);
            inward += normalised(inPlane(c - x));
        }
    const double angle2 = angleOf(inPlane(primal.points[ends[1]] - x));
    const bool wedgeBelow =
        angleOf(inward) < angle2; // the wedge is [0, angle2], else [angle2, 2 pi)
    auto overSurface = [&](const Vec3& d)
    {
        const double a = angleOf(inPlane(d));
        return wedgeBelow ? a < angle2 : a > angle2;
    };
    LinkGraph g;
    for (std::size_t i = 0; i < faces.size(); ++i)
    {
        if (faces[i] >= nInternal || cut[i]) continue;
        label a, b;
        sidesAtPoint(primal, faces[i], p, a, b);
        Vec3 c, area;
        faceCentreAndArea(primal.faces[faces[i]], primal.points, c, area);
        const Vec3 d = c - primal.points[p];
        g.scale = std::max(g.scale, mag(d));
        g.links.push_back({{a, b}, {std::abs(dot(normal, d)), i}});
        if (overSurface(d)) g.links.back().second.first += 10 * mag(d);
        g.nodes.push_back(a);
        g.nodes.push_back(b);
    }
    std::sort(g.nodes.begin(), g.nodes.end());
    g.nodes.erase(std::unique(g.nodes.begin(), g.nodes.end()), g.nodes.end());
    g.adjacent.resize(g.nodes.size());
    for (std::size_t l = 0; l < g.links.size(); ++l)
    {
        const label a = g.node(g.links[l].first.first), b = g.node(g.links[l].first.second);
        g.adjacent[a].push_back({b, l});
        g.adjacent[b].push_back({a, l});
    }
    return g;
}

// Dijkstra over the link graph from `source` to the first node isTarget accepts, avoiding the
// forbidden nodes: the face slots of the path into `path`; false when no target is reached.
template <class IsTarget>
bool cheapestPath(const LinkGraph& g, label source, IsTarget&& isTarget, const Mask& forbidden,
                  std::vector<std::size_t>& path)
{
    std::vector<double> cost(g.nodes.size(), std::numeric_limits<double>::infinity());
    std::vector<std::size_t> via(g.nodes.size(), g.links.size());
    using Item = std::pair<double, label>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    cost[source] = 0;
    queue.push({0, source});
    label reached = NO_INDEX;
    while (!queue.empty())
    {
        const auto [c, n] = queue.top();
        queue.pop();
        if (c > cost[n]) continue;
        if (isTarget(n))
        {
            reached = n;
            break;
        }
        for (const auto& [m, l] : g.adjacent[n])
        {
            if (forbidden[m]) continue;
            const double next = c + g.links[l].second.first + 1e-3 * g.scale;
            if (next < cost[m])
            {
                cost[m] = next;
                via[m] = l;
                queue.push({next, m});
            }
        }
    }
    if (reached == NO_INDEX) return false;
    path.clear();
    for (label n = reached; n != source;)
    {
        const std::size_t l = via[n];
        path.push_back(g.links[l].second.second);
        const label a = g.node(g.links[l].first.first), b = g.node(g.links[l].first.second);
        n = a == n ? b : a;
    }
    return true;
}

// On a free edge of the surface: the faces (slots of `faces`) that close the cut around p. The
// faces at p are the edges of p's link (a graph on p's neighbours: face (p, a, ..., b) joins a
// and b); the cut faces form a path between the two neighbours along the free edge; the closing
// path runs between them through uncut internal faces, avoiding the cut path's inner vertices,
// and costs each face its distance from the surface's plane at p. At a wall point (a free edge
// reaching the wall) the link is a disc whose rim is p's boundary edges, and the cut path runs
// from the rim (the surface's edge in the wall) to the free edge's neighbour: the closing path
// runs from there to any other rim point. False when no closing path is found.
bool closingPathAt(const PolyMesh& primal, label p, const std::vector<label>& faces,
                   const Mask& cut, bool onBoundary, std::vector<std::size_t>& path)
{
    CutPath cutPath = cutPathAt(primal, p, faces, cut);
    std::vector<label>& ends = cutPath.ends;
    if (ends.size() != 2) return false;
    std::vector<label> rim;
    if (onBoundary) rim = rimAt(primal, p, faces);
    auto onRim = [&](label q) { return std::binary_search(rim.begin(), rim.end(), q); };
    if (onBoundary)
    {
        // ends[0] on the rim (the surface's edge in the wall), ends[1] the free one.
        if (onRim(ends[1])) std::swap(ends[0], ends[1]);
        if (!onRim(ends[0]) || onRim(ends[1])) return false;
    }
    const Vec3 normal = normalised(cutPath.normal);
    const LinkGraph g = closingGraph(primal, p, faces, cut, normal, ends);
    // Inside, from ends[1] to ends[0]; at the wall, from the free end to any other rim point.
    const label source = g.node(ends[1]), target = onBoundary ? NO_INDEX : g.node(ends[0]);
    if (source == NO_INDEX || (!onBoundary && target == NO_INDEX)) return false;
    auto isTarget = [&](label n)
    { return onBoundary ? g.nodes[n] != ends[0] && onRim(g.nodes[n]) : n == target; };
    Mask forbidden(g.nodes.size(), 0);
    for (label q : cutPath.inner)
        if (const label n = g.node(q); n != NO_INDEX) forbidden[n] = 1;
    return cheapestPath(g, source, isTarget, forbidden, path);
}

} // namespace

std::vector<std::vector<label>> sectorsAlongCuts(const PolyMesh& primal, const Mask& cutFaces,
                                                 Mask& extension, Mask& onFreeEdge, label& unsplit)
{
    const label nPoints = primal.nPoints();
    const label nInternal = primal.nInternalFaces();
    const auto& pointFaces = primal.pointFaces();
    const auto& pointCells = primal.pointCells();
    std::vector<std::vector<label>> sectors(nPoints);
    extension.assign(primal.nFaces(), 0);
    onFreeEdge.assign(nPoints, 0);
    unsplit = 0;
    std::vector<label> faces, side;
    Mask cut;
    std::vector<std::size_t> path;
    for (label p = 0; p < nPoints; ++p)
    {
        faces.assign(pointFaces[p].begin(), pointFaces[p].end());
        cut.assign(faces.size(), 0);
        bool onCut = false, onBoundary = false;
        for (std::size_t i = 0; i < faces.size(); ++i)
        {
            cut[i] = faces[i] < nInternal && cutFaces[faces[i]];
            onCut = onCut || cut[i];
            onBoundary = onBoundary || faces[i] >= nInternal;
        }
        if (!onCut) continue;
        const auto cells = pointCells[p];
        if (groupCells(primal, cells, faces, cut, side) >= 2)
        {
            sectors[p] = side;
            continue;
        }
        // On a free edge of the surface: the cut closed around p by a fan of faces beyond it.
        if (!closingPathAt(primal, p, faces, cut, onBoundary, path))
        {
            ++unsplit;
            continue;
        }
        for (std::size_t slot : path) cut[slot] = 1;
        if (groupCells(primal, cells, faces, cut, side) != 2)
        {
            ++unsplit;
            continue;
        }
        for (std::size_t slot : path) extension[faces[slot]] = 1;
        onFreeEdge[p] = 1;
        sectors[p] = side;
    }
    return sectors;
}

} // namespace pd
