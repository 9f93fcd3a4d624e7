#pragma once
// EdgeRing: the walk round the ring of cells about one primal edge, link by link (in the spirit
// of OpenFOAM's edgeFaceCirculator), shared by walkSimpleRings and walkGeneralRings.
//   Ring: size() links, link j crossing from cell before(j) into after(j) (outsideCode(b) for
//   boundary face b).
// The two walkers differ only in where their links come from and what they make of them: the
// simple rings read EdgeLinks (no faces, no edgeFaces: the fast path builds neither) and start a
// cyclic ring at its lowest cell; the general rings read the edge's faces (they need each face's
// dual point for the cuts and inserted centres) and start at the edge's first face. The starts
// fix where each written face's vertex list begins: one rule for both would rotate the faces of
// one path and change the output, so each keeps its own. Internal to src/dual.
#include "dual/EdgeLinks.hpp"

#include <algorithm>
#include <vector>

namespace pd::assembly
{

// How a fan's walk ended: back at its first link (an internal edge's ring), through a
// boundary face (a boundary edge's chain), or open: a cell with no way on, or no way back to
// the start (not a manifold ring).
enum class FanEnd
{
    closed,
    boundary,
    open
};

// The first link that leaves `cell`, or -1. Around a manifold edge each cell is left through
// one link only, so the first is the one.
template <class Ring> int leavingLink(const Ring& ring, label cell)
{
    const int m = ring.size();
    for (int j = 0; j < m; ++j)
        if (ring.before(j) == cell) return j;
    return -1;
}

// Walks one fan from link `start`, crossing into each cell and out through the link that
// leaves it: visit(j) for every link crossed, `start` first. Ends after a link into the
// outside, or where the way on is `start` again; open at a cell with no way on, or after more
// crossings than links (a cell left twice: no manifold ring). No mask of crossed links: the
// bound on the steps is enough, and the walk is the hot loop of the dual's fast path.
template <class Ring, class Visit> FanEnd walkFan(const Ring& ring, int start, Visit&& visit)
{
    int j = start;
    for (int step = 0; step < ring.size(); ++step)
    {
        visit(j);
        const label cell = ring.after(j);
        if (isOutside(cell)) return FanEnd::boundary;
        j = leavingLink(ring, cell);
        if (j < 0) return FanEnd::open;
        if (j == start) return FanEnd::closed;
    }
    return FanEnd::open;
}

// The links a boundary edge's chains start from (entering from the outside), in the order of
// their boundary faces, so the chains do not depend on the order the links are listed in.
template <class Ring> void chainStarts(const Ring& ring, std::vector<int>& starts)
{
    starts.clear();
    for (int j = 0; j < ring.size(); ++j)
        if (isOutside(ring.before(j))) starts.push_back(j);
    std::sort(starts.begin(), starts.end(),
              [&](int x, int y) { return ring.before(x) > ring.before(y); });
}

} // namespace pd::assembly
