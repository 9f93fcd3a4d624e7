// relaxFailingCells: the repair's final stage, moving the free points of the cells that still
// fail the quality limits.
#include "dual/DualQuality.hpp"

#include "check/checks.hpp"
#include "geometry/Polygon.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pd
{

namespace
{

constexpr double ROOT_VSMALL = 1e-150;

// The mesh's geometry as the search changes it, point by point.
struct LocalGeometry
{
    std::vector<Vec3> faceCentres, faceAreas, cellCentres;
    std::vector<double> cellVolumes;
};

// How far a face is from the limits, in one figure to minimise: its non-orthogonality in
// degrees while its pyramids are positive and its skewness below the limit, and beyond any
// angle (180 plus how badly) when they are not.
double faceScore(const PolyMesh& mesh, const LocalGeometry& g, const QualityLimits& limits, label f)
{
    const label own = mesh.owner[f];
    const Vec3& S = g.faceAreas[f];
    const Vec3& xf = g.faceCentres[f];
    const Vec3 Cpf = xf - g.cellCentres[own];
    double score = 0;
    const double pyrOwn = dot(S, Cpf) / 3;
    if (!(pyrOwn > 1e-10 * std::abs(g.cellVolumes[own]))) score = 1000;
    Vec3 d;
    if (f < mesh.nInternalFaces())
    {
        const label nei = mesh.neighbour[f];
        const Vec3& Cn = g.cellCentres[nei];
        if (!(dot(S, Cn - xf) / 3 > 1e-10 * std::abs(g.cellVolumes[nei]))) score = 1000;
        d = Cn - g.cellCentres[own];
        const double cosine = dot(d, S) / (mag(d) * mag(S) + ROOT_VSMALL);
        score = std::max(score, std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / std::numbers::pi);
    }
    else
    {
        const Vec3 n = normalised(S);
        d = n * dot(n, Cpf);
    }
    const double skew = check::skewness(mesh.faces[f], mesh.points, xf, S, Cpf, d,
                                        f < mesh.nInternalFaces() ? 0.2 : 0.4);
    if (skew > limits.maxSkewness) score = std::max(score, 180 + skew);
    return score;
}

bool failsLimits(double score, const QualityLimits& limits)
{
    return score > limits.maxNonOrthogonality;
}

// The faces of the cells around a point: the sum of the squares of their scores above the limit
// less a margin (what a move must lower), and the worst score (which a move must not raise,
// unless to just below the limit). The sum moves the faces that fail and those about to, where
// the worst alone would stall on a face this point cannot help.
struct PatchScore
{
    double worst = 0, excess = 0, limit = 70;
    bool clearOfLimit() const { return worst < limit - 1; }
    bool betterThan(const PatchScore& o) const
    {
        return excess < o.excess * (1 - 1e-12) && worst <= std::max(o.worst, limit - 1) + 1e-9;
    }
};

class PointMover
{
  public:
    PointMover(PolyMesh& mesh, LocalGeometry& g, const QualityLimits& limits)
        : mesh_(mesh), g_(g), limits_(limits)
    {
    }

    // Moves point p by compass search to lower its patch's score; true if it moved.
    bool relax(label p)
    {
        collectPatch(p);
        double step = 0.1 * shortestEdgeAt(p);
        if (!(step > 0)) return false;
        const double smallest = step / 64;
        PatchScore current = score();
        const Vec3 start = mesh_.points[p];
        // Done once every face it moves is below the limit with a degree to spare: a move never
        // lifts a face there above that (betterThan), so going on would only polish.
        for (int iteration = 0; iteration < 200 && step > smallest && !current.clearOfLimit();
             ++iteration)
        {
            const Vec3 here = mesh_.points[p];
            Vec3 bestMove;
            PatchScore best = current;
            for (int axis = 0; axis < 6; ++axis)
            {
                Vec3 move;
                (axis % 3 == 0   ? move.x
                 : axis % 3 == 1 ? move.y
                                 : move.z) = axis < 3 ? step : -step;
                moveTo(p, here + move);
                const PatchScore trial = score();
                if (trial.betterThan(best)) best = trial, bestMove = move;
            }
            if (best.betterThan(current))
            {
                moveTo(p, here + bestMove);
                current = best;
            }
            else
            {
                moveTo(p, here);
                step /= 2;
            }
        }
        return !(mesh_.points[p] == start);
    }

  private:
    // The compass's directions: the axes both ways.
    static Vec3 direction(int i)
    {
        Vec3 v;
        (i % 3 == 0 ? v.x : i % 3 == 1 ? v.y : v.z) = i < 3 ? 1 : -1;
        return v;
    }

    void collectPatch(label p)
    {
        cells_.clear();
        for (label f : mesh_.pointFaces()[p])
        {
            cells_.push_back(mesh_.owner[f]);
            if (f < mesh_.nInternalFaces()) cells_.push_back(mesh_.neighbour[f]);
        }
        std::sort(cells_.begin(), cells_.end());
        cells_.erase(std::unique(cells_.begin(), cells_.end()), cells_.end());
        faces_.clear();
        for (label c : cells_)
            for (label f : mesh_.cellFaces()[c]) faces_.push_back(f);
        std::sort(faces_.begin(), faces_.end());
        faces_.erase(std::unique(faces_.begin(), faces_.end()), faces_.end());
    }

    double shortestEdgeAt(label p) const
    {
        double shortest = 1e300;
        for (label f : mesh_.pointFaces()[p])
        {
            const auto face = mesh_.faces[f];
            const label n = static_cast<label>(face.size());
            for (label i = 0; i < n; ++i)
                if (face[i] == p)
                {
                    shortest =
                        std::min(shortest, mag(mesh_.points[face[(i + 1) % n]] - mesh_.points[p]));
                    shortest = std::min(shortest,
                                        mag(mesh_.points[face[(i + n - 1) % n]] - mesh_.points[p]));
                }
        }
        return shortest < 1e300 ? shortest : 0;
    }

    void moveTo(label p, const Vec3& x)
    {
        mesh_.points[p] = x;
        for (label f : mesh_.pointFaces()[p])
            faceCentreAndArea(mesh_.faces[f], mesh_.points, g_.faceCentres[f], g_.faceAreas[f]);
        for (label c : cells_) cellGeometry(c);
    }

    // OpenFOAM's cell centre and volume (as computeCellGeometry, for one cell).
    void cellGeometry(label c)
    {
        const auto cf = mesh_.cellFaces()[c];
        Vec3 estimate;
        for (label f : cf) estimate += g_.faceCentres[f];
        estimate /= static_cast<double>(cf.size());
        Vec3 centre;
        double volume = 0;
        for (label f : cf)
        {
            const double pyr3Vol = mesh_.owner[f] == c
                                       ? dot(g_.faceAreas[f], g_.faceCentres[f] - estimate)
                                       : dot(g_.faceAreas[f], estimate - g_.faceCentres[f]);
            centre += pyr3Vol * (0.75 * g_.faceCentres[f] + 0.25 * estimate);
            volume += pyr3Vol;
        }
        g_.cellCentres[c] = std::abs(volume) > 1e-300 ? centre / volume : estimate;
        g_.cellVolumes[c] = volume / 3;
    }

    PatchScore score() const
    {
        PatchScore s;
        s.limit = limits_.maxNonOrthogonality;
        const double margin = limits_.maxNonOrthogonality - 10;
        for (label f : faces_)
        {
            const double x = faceScore(mesh_, g_, limits_, f);
            s.worst = std::max(s.worst, x);
            if (x > margin) s.excess += (x - margin) * (x - margin);
        }
        return s;
    }

    PolyMesh& mesh_;
    LocalGeometry& g_;
    const QualityLimits& limits_;
    std::vector<label> cells_, faces_;
};

} // namespace

RelaxReport relaxFailingCells(PolyMesh& mesh, const std::vector<std::uint8_t>& fixedPoint,
                              const QualityLimits& limits, int maxSweeps)
{
    RelaxReport report;
    LocalGeometry g{mesh.faceCentres(), mesh.faceAreas(), mesh.cellCentres(), mesh.cellVolumes()};
    const label nFaces = mesh.nFaces();
    std::vector<bool> moved(mesh.nPoints(), false);
    PointMover mover(mesh, g, limits);
    for (int sweep = 0; sweep < maxSweeps; ++sweep)
    {
        // The free points of the cells of the faces that fail.
        std::vector<label> candidates;
        for (label f = 0; f < nFaces; ++f)
        {
            if (!failsLimits(faceScore(mesh, g, limits, f), limits)) continue;
            const label cells[2] = {mesh.owner[f],
                                    f < mesh.nInternalFaces() ? mesh.neighbour[f] : NO_INDEX};
            for (label c : cells)
                if (c != NO_INDEX)
                    for (label p : mesh.cellPoints()[c])
                        if (!fixedPoint[p]) candidates.push_back(p);
        }
        std::sort(candidates.begin(), candidates.end());
        candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
        if (candidates.empty()) break;
        bool any = false;
        for (label p : candidates)
            if (mover.relax(p)) any = moved[p] = true;
        ++report.sweeps;
        if (!any) break;
    }
    report.movedPoints = static_cast<label>(std::count(moved.begin(), moved.end(), true));
    mesh.clearDerived();
    return report;
}

std::vector<std::uint8_t> pointsOnBoundaryAndZones(const PolyMesh& mesh)
{
    std::vector<std::uint8_t> fixed(mesh.nPoints(), 0);
    for (label f = mesh.nInternalFaces(); f < mesh.nFaces(); ++f)
        for (label p : mesh.faces[f]) fixed[p] = 1;
    for (const Zone& z : mesh.faceZones)
        for (label f : z.labels)
            for (label p : mesh.faces[f]) fixed[p] = 1;
    return fixed;
}

} // namespace pd
