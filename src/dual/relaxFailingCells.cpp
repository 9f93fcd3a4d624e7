// relaxFailingCells: the repair's final stage (and the quality stage's target search), moving
// the free points of the cells that still fail the limits one at a time by compass search,
// with lazily refreshed geometry.
#include "dual/DualQuality.hpp"

#include "check/checks.hpp"
#include "core/Mask.hpp"
#include "core/Profile.hpp"
#include "core/Threads.hpp"
#include "geometry/Polygon.hpp"
#include "mesh/Addressing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <omp.h>
#include <optional>
#include <span>

namespace pd
{

namespace
{

// The mesh's geometry as the search changes it, point by point.
using LocalGeometry = PolyMesh::Geometry;

// The floor below which faceScore does not tell scores apart.
struct ScoreFloor
{
    double degrees, cosine; // cosine: of the angle `degrees`, or above 1 where that is not > 0
    explicit ScoreFloor(double d)
        : degrees(d), cosine(d > 0 ? std::cos(d * std::numbers::pi / 180) : 2)
    {
    }
};

// How far a face is from the limits, in one figure to minimise: the larger of its
// non-orthogonality in degrees and its skewness scaled so that the two limits coincide (so the
// search neither trades one for the other up to its limit, nor stops just below it), and
// beyond any angle when a pyramid is not positive. A face below `floor` scores `floor`: its
// callers need only the scores above a margin, and that spares most faces their arc cosine
// and the walk round their points.
// With `watch`, the face's figures are noted there too (the first pass of the quality stage).
double faceScore(const PolyMesh& mesh, const LocalGeometry& g, const QualityLimits& limits, label f,
                 const ScoreFloor& floor, FaceWatch* watch = nullptr)
{
    const label own = mesh.owner[f];
    const Vec3& S = g.faceAreas[f];
    const Vec3& xf = g.faceCentres[f];
    const Vec3 Cpf = xf - g.cellCentres[own];
    double score = floor.degrees;
    const double pyrOwn = dot(S, Cpf) / 3;
    bool pyramidsPositive = pyrOwn > 1e-10 * std::abs(g.cellVolumes[own]);
    Vec3 d;
    double cosine = 1;
    const bool internal = f < mesh.nInternalFaces();
    if (internal)
    {
        const label nei = mesh.neighbour[f];
        const Vec3& Cn = g.cellCentres[nei];
        if (!(dot(S, Cn - xf) / 3 > 1e-10 * std::abs(g.cellVolumes[nei]))) pyramidsPositive = false;
        d = Cn - g.cellCentres[own];
        // The figure only where it may score above the floor or be watched.
        if (!check::cosineSurelyAbove(
                d, S, watch ? std::max(floor.cosine, watch->cosineBelow) : floor.cosine))
        {
            cosine = check::nonOrthogonalityCosine(d, S);
            if (!(cosine > floor.cosine))
                score = std::max(score,
                                 std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / std::numbers::pi);
        }
    }
    else
    {
        const Vec3 n = normalised(S);
        d = n * dot(n, Cpf);
    }
    if (!pyramidsPositive) score = 1000;
    // check::skewness is at most |sv| / (floorFactor |d|): past that bound only when it can
    // score above the floor.
    const double floorFactor = internal ? 0.2 : 0.4;
    const auto scaled = [&](double skew)
    { return skew / limits.maxSkewness * limits.maxNonOrthogonality; };
    // The bound only where it may score above the score so far or be watched.
    const double scoreAsSkewness = score / limits.maxNonOrthogonality * limits.maxSkewness;
    if (check::skewnessBoundSurelyBelow(check::skewnessVector(S, Cpf, d), d, floorFactor,
                                        watch ? std::min(scoreAsSkewness, watch->skewnessAbove)
                                              : scoreAsSkewness))
    {
        if (watch) watch->note(f, pyramidsPositive, cosine, 0);
        return score;
    }
    const double bound = check::skewnessBound(S, Cpf, d, floorFactor);
    if (watch) watch->note(f, pyramidsPositive, cosine, bound);
    if (scaled(bound) <= score) return score;
    const double skew = check::skewness(mesh.faces[f], mesh.points, xf, S, Cpf, d, floorFactor);
    return std::max(score, scaled(skew));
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
    PointMover(PolyMesh& mesh, LocalGeometry& g, const QualityLimits& limits, bool keepFacesSound,
               bool firstImprovement, CellShrinkGuard* shrinkGuard)
        : mesh_(mesh), g_(g), limits_(limits), keepFacesSound_(keepFacesSound),
          firstImprovement_(firstImprovement), shrinkGuard_(shrinkGuard),
          surfaceFace_(surfaceFaces(mesh)), mayBeNearLimit_(mesh.nFaces(), 1),
          faceStale_(mesh.nFaces(), 0), cellStale_(mesh.nCells(), 0),
          shared_(std::make_shared<SharedRecord>())
    {
        shared_->rowOfPoint.assign(static_cast<std::size_t>(mesh.nPoints()), NO_INDEX);
    }

    // The points relax may be asked to move next: their faces found (by one pass over the
    // faces, not the whole mesh's pointFaces, which on the 2.2M-tet cube took longer than the
    // quality stage's search and a seventh of its memory).
    void prepareFor(std::vector<label> points)
    {
        SharedRecord& shared = *shared_;
        for (label p : shared.pointsPrepared) shared.rowOfPoint[p] = NO_INDEX;
        shared.pointsPrepared = std::move(points);
        for (std::size_t i = 0; i < shared.pointsPrepared.size(); ++i)
            shared.rowOfPoint[shared.pointsPrepared[i]] = static_cast<label>(i);
        shared.facesOfPoints = invertCompactListFor(
            mesh_.faces, shared.rowOfPoint, static_cast<label>(shared.pointsPrepared.size()));
    }

    // prepareFor for points inside the volume (PointFreedom::free), each given with a cell of
    // its own (`seedCell`): their faces found from that cell, cell by cell through the faces
    // at the point (round a point inside the volume its cells are joined by them), where a few
    // points need not a pass over every face (the quality stage's: 2k points of the 300k-tet
    // cube's 362k faces).
    void prepareAround(std::vector<label> points, const std::vector<label>& seedCell)
    {
        SharedRecord& shared = *shared_;
        for (label p : shared.pointsPrepared) shared.rowOfPoint[p] = NO_INDEX;
        shared.pointsPrepared = std::move(points);
        labelCompactList faces;
        faces.reserve(static_cast<label>(shared.pointsPrepared.size()),
                      8 * shared.pointsPrepared.size());
        std::vector<label> row, cellsToVisit, cellsSeen;
        for (std::size_t i = 0; i < shared.pointsPrepared.size(); ++i)
        {
            const label p = shared.pointsPrepared[i];
            shared.rowOfPoint[p] = static_cast<label>(i);
            facesRound(p, seedCell[i], row, cellsToVisit, cellsSeen);
            faces.appendRow(row.begin(), row.end());
        }
        shared.facesOfPoints = std::move(faces);
        PD_PARANOID_ASSERT(shared.facesOfPoints.values ==
                           invertCompactListFor(mesh_.faces, shared.rowOfPoint,
                                                static_cast<label>(shared.pointsPrepared.size()))
                               .values);
    }

    // The points prepareFor was given last, in its order (the caller's list moved in, not
    // copied: all the dual's points for orthogonalise).
    const std::vector<label>& preparedPoints() const { return shared_->pointsPrepared; }
    // Moves point p by compass search, within its freedom, to lower its patch's score; true if
    // it moved.
    bool relax(label p, const PointFreedom& freedom)
    {
        // Most candidates find their patch mended by the moves before them (97 % of the quality
        // stage's on the 2.2M-tet cube at target 35): told by the faces near the limit, or by
        // their faces' scores, before the search's set-up scores and sorts them all.
        if (noFaceNearLimitRound(p)) return false;
        collectPatch(p);
        if (patchClearOfLimit())
        {
            for (label f : faces_) mayBeNearLimit_[f] = 0;
            return false;
        }
        collectSurfaceCorners(p);
        const std::vector<Vec3> directions = directionsFor(freedom);
        double step = 0.1 * shortestEdgeAt(p);
        if (!(step > 0) || directions.empty()) return false;
        const double smallest = step / 64;
        PatchScore current = sortWorstFacesFirst();
        if (keepFacesSound_) recordSoundness();
        if (shrinkGuard_) recordLengths();
        const Vec3 start = mesh_.points[p];
        std::size_t lastDirection = 0;
        // Done once every face it moves is below the limit with a degree to spare: a move never
        // lifts a face there above that (betterThan), so going on would only polish.
        for (int iteration = 0; iteration < 200 && step > smallest && !current.clearOfLimit();
             ++iteration)
        {
            const Vec3 here = mesh_.points[p];
            refusedByGuard_ = false;
            const bool improved =
                firstImprovement_
                    ? stepToFirstBetter(p, here, step, directions, lastDirection, current)
                    : stepToBest(p, here, step, directions, current);
            if (improved) continue;
            moveTo(p, here);
            // Where the only better moves shorten a cell past its bound, the point is against
            // it, and the search stops there: shorter steps crept along the bound a sliver of a
            // degree a step (the cylinder's slab of 91k cells: 78 % of the trials, 22 s against
            // 6.1; worst faces and the CAD corpus's figures the same, each mesh's within the
            // search's noise).
            if (refusedByGuard_) break;
            step /= 2;
        }
        refreshStale();
        if (mesh_.points[p] == start) return false;
        // The move changed every face of the patch (its cells'), and those alone.
        const double clearBelow = limits_.maxNonOrthogonality - 1;
        for (label f : faces_) mayBeNearLimit_[f] = !(scoreOf(f) < clearBelow);
        return true;
    }

    // (nFaces) the faces whose score may be a degree below the limit or above it: set by the
    // caller from its scores before the sweep, and kept by relax for the faces it scores (a
    // move changes only its patch's). A patch with none of them is clear of the limit without
    // its faces scored again.
    Mask& mayBeNearLimit() { return mayBeNearLimit_; }

    // The faces using p (ascending), a point prepareFor was given.
    std::span<const label> facesAt(label p) const
    {
        PD_DEBUG_ASSERT(shared_->rowOfPoint[p] != NO_INDEX);
        return shared_->facesOfPoints[shared_->rowOfPoint[p]];
    }

  private:
    // Whether no face of the cells round p may be near the limit (mayBeNearLimit): then
    // patchClearOfLimit holds.
    bool noFaceNearLimitRound(label p) const
    {
        const auto& cellFaces = mesh_.cellFaces();
        for (label f : facesAt(p))
        {
            const label cells[2] = {mesh_.owner[f],
                                    f < mesh_.nInternalFaces() ? mesh_.neighbour[f] : NO_INDEX};
            for (label c : cells)
                if (c != NO_INDEX)
                    for (label cf : cellFaces[c])
                        if (mayBeNearLimit_[cf]) return false;
        }
        return true;
    }

    // The faces using p (ascending) into `faces`, found from `seed`, a cell using p, through
    // the cells that share a face using p.
    void facesRound(label p, label seed, std::vector<label>& faces,
                    std::vector<label>& cellsToVisit, std::vector<label>& cellsSeen) const
    {
        faces.clear();
        cellsToVisit.assign(1, seed);
        cellsSeen.assign(1, seed);
        while (!cellsToVisit.empty())
        {
            const label c = cellsToVisit.back();
            cellsToVisit.pop_back();
            for (label f : mesh_.cellFaces()[c])
            {
                const auto loop = mesh_.faces[f];
                if (std::find(loop.begin(), loop.end(), p) == loop.end()) continue;
                faces.push_back(f);
                const label other = mesh_.owner[f] == c && f < mesh_.nInternalFaces()
                                        ? mesh_.neighbour[f]
                                        : mesh_.owner[f];
                if (std::find(cellsSeen.begin(), cellsSeen.end(), other) != cellsSeen.end())
                    continue;
                cellsSeen.push_back(other);
                cellsToVisit.push_back(other);
            }
        }
        std::sort(faces.begin(), faces.end());
        faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    }

    // One compass step from `here`: the first direction (from the last one taken on) whose move
    // is better than `current`, taken. True if one was.
    bool stepToFirstBetter(label p, const Vec3& here, double step,
                           const std::vector<Vec3>& directions, std::size_t& lastDirection,
                           PatchScore& current)
    {
        for (std::size_t k = 0; k < directions.size(); ++k)
        {
            const std::size_t d = (lastDirection + k) % directions.size();
            moveTo(p, here + step * directions[d]);
            if (foldsSurface(p)) continue;
            const std::optional<PatchScore> trial = score(current);
            if (trial && trial->betterThan(current) && withinShrinkGuard() &&
                (!keepFacesSound_ || facesStaySound()))
            {
                current = *trial;
                lastDirection = d;
                return true;
            }
        }
        return false;
    }

    // One compass step from `here`: every direction tried, the best move taken if it is better
    // than `current`. True if it was.
    bool stepToBest(label p, const Vec3& here, double step, const std::vector<Vec3>& directions,
                    PatchScore& current)
    {
        Vec3 bestMove;
        PatchScore best = current;
        for (const Vec3& direction : directions)
        {
            const Vec3 move = step * direction;
            moveTo(p, here + move);
            if (foldsSurface(p)) continue;
            const std::optional<PatchScore> trial = score(best);
            if (trial && trial->betterThan(best) && withinShrinkGuard() &&
                (!keepFacesSound_ || facesStaySound()))
                best = *trial, bestMove = move;
        }
        if (!best.betterThan(current)) return false;
        moveTo(p, here + bestMove);
        current = best;
        return true;
    }

    // The compass's directions: the axes (of space, the plane, the line) both ways, and the
    // diagonals between them, which the search needs along a valley across the axes.
    static std::vector<Vec3> directionsFor(const PointFreedom& freedom)
    {
        std::vector<Vec3> axes;
        switch (freedom.kind)
        {
        case PointFreedom::free:
            axes = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
            break;
        case PointFreedom::inPlane:
        {
            const Vec3& n = freedom.axis;
            const Vec3 helper = std::abs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
            const Vec3 u = normalised(helper - dot(helper, n) * n);
            axes = {u, cross(n, u)};
            break;
        }
        case PointFreedom::alongLine:
            axes = {freedom.axis};
            break;
        case PointFreedom::fixed:
            return {};
        }
        std::vector<Vec3> directions;
        for (const Vec3& a : axes) directions.push_back(a);
        for (const Vec3& a : axes) directions.push_back(-a);
        if (axes.size() == 2)
            for (double su : {1.0, -1.0})
                for (double sv : {1.0, -1.0})
                    directions.push_back(normalised(su * axes[0] + sv * axes[1]));
        if (axes.size() == 3)
            for (double sx : {1.0, -1.0})
                for (double sy : {1.0, -1.0})
                    for (double sz : {1.0, -1.0})
                        directions.push_back(normalised(Vec3{sx, sy, sz}));
        return directions;
    }

    // The corner at p of each surface face around it, and which way it faces now: a move that
    // turns one over would fold the surface (and change it).
    void collectSurfaceCorners(label p)
    {
        corners_.clear();
        for (label f : facesAt(p))
        {
            if (!surfaceFace_[f]) continue;
            const auto [before, after] = neighboursInLoop(mesh_.faces[f], p);
            SurfaceCorner c{before, after, {}, 0};
            c.normal = cornerArea(p, c);
            c.minimum = 1e-6 * dot(c.normal, c.normal);
            corners_.push_back(c);
        }
    }

    struct SurfaceCorner
    {
        label before, after;
        Vec3 normal;
        double minimum;
    };

    Vec3 cornerArea(label p, const SurfaceCorner& c) const
    {
        const Vec3& x = mesh_.points[p];
        return cross(mesh_.points[c.after] - x, mesh_.points[c.before] - x);
    }

    bool foldsSurface(label p) const
    {
        return std::any_of(corners_.begin(), corners_.end(),
                           [&](const SurfaceCorner& c)
                           { return !(dot(cornerArea(p, c), c.normal) > c.minimum); });
    }

    void collectPatch(label p)
    {
        cells_.clear();
        for (label f : facesAt(p))
        {
            cells_.push_back(mesh_.owner[f]);
            if (f < mesh_.nInternalFaces()) cells_.push_back(mesh_.neighbour[f]);
        }
        std::sort(cells_.begin(), cells_.end());
        cells_.erase(std::unique(cells_.begin(), cells_.end()), cells_.end());
        // The cells' rows are ascending: merged, not sorted (a tenth of orthogonalise's time
        // went to sorting), unless there are many.
        faces_.clear();
        const auto& cellFaces = mesh_.cellFaces();
        constexpr std::size_t mergeUpTo = 8;
        if (cells_.size() > mergeUpTo)
        {
            for (label c : cells_)
                for (label f : cellFaces[c]) faces_.push_back(f);
            std::sort(faces_.begin(), faces_.end());
        }
        else
            for (label c : cells_)
            {
                const auto row = cellFaces[c];
                mergeScratch_.resize(faces_.size() + row.size());
                std::merge(faces_.begin(), faces_.end(), row.begin(), row.end(),
                           mergeScratch_.begin());
                faces_.swap(mergeScratch_);
            }
        faces_.erase(std::unique(faces_.begin(), faces_.end()), faces_.end());
    }

    // Whether every face of the patch is a degree below the limit (PatchScore::clearOfLimit).
    bool patchClearOfLimit()
    {
        const double clearBelow = limits_.maxNonOrthogonality - 1;
        return std::all_of(faces_.begin(), faces_.end(),
                           [&](label f) { return scoreOf(f) < clearBelow; });
    }

    // Sorts the patch's faces by their score, highest first (a trial that cannot win then shows
    // it in its first faces: score's early exit), and returns the patch's score, summed in that
    // order as score() sums it.
    PatchScore sortWorstFacesFirst()
    {
        scored_.clear();
        for (label f : faces_) scored_.push_back({scoreOf(f), f});
        std::sort(scored_.begin(), scored_.end(), std::greater<>());
        PatchScore s;
        s.limit = limits_.maxNonOrthogonality;
        for (std::size_t i = 0; i < faces_.size(); ++i)
        {
            faces_[i] = scored_[i].second;
            addFace(s, scored_[i].first);
        }
        return s;
    }

    void addFace(PatchScore& s, double faceScoreValue) const
    {
        const double margin = margin_.degrees;
        s.worst = std::max(s.worst, faceScoreValue);
        if (faceScoreValue > margin)
            s.excess += (faceScoreValue - margin) * (faceScoreValue - margin);
    }

    // Whether a face passes the face-tet test, and its flatness (the face's geometry and its
    // cells' centres up to date).
    using Soundness = FaceSoundness;

    Soundness soundnessOf(label f) const
    {
        const Vec3& xf = g_.faceCentres[f];
        const bool internal = f < mesh_.nInternalFaces();
        const Vec3 towardNeighbour = internal ? g_.cellCentres[mesh_.neighbour[f]] - xf : Vec3{};
        return faceSoundness(mesh_.faces[f], mesh_.points, xf, g_.faceAreas[f],
                             xf - g_.cellCentres[mesh_.owner[f]],
                             internal ? &towardNeighbour : nullptr);
    }

    void recordSoundness()
    {
        soundBefore_.clear();
        for (label f : faces_) soundBefore_.push_back(soundnessOf(f));
    }

    // Whether no face of the patch turned unsound since soundBefore_ was recorded.
    bool facesStaySound()
    {
        constexpr double warpedBelow = 0.8;
        for (std::size_t i = 0; i < faces_.size(); ++i)
        {
            const label f = faces_[i];
            refreshAround(f);
            const Soundness now = soundnessOf(f);
            const Soundness& before = soundBefore_[i];
            if (before.tetsPositive && !now.tetsPositive) return false;
            if (now.flatness < std::min(before.flatness, warpedBelow)) return false;
        }
        return true;
    }

    CellInverseLengths inverseLengthsOf(label c)
    {
        refreshCell(c);
        return cellInverseLengths(mesh_.cellFaces()[c], g_.faceAreas, g_.cellVolumes[c]);
    }

    // The patch's cells' lengths before the stage's first move of them (shrinkGuard_).
    void recordLengths()
    {
        for (label c : cells_)
            if (!shrinkGuard_->knows(c)) shrinkGuard_->record(c, inverseLengthsOf(c));
    }

    // Whether the trial shortens no cell of the patch beyond the guard's bound (before the
    // faces' soundness, which costs more: a fifth of the search's time where the bound binds).
    bool cellsWithinShrinkGuard()
    {
        if (!shrinkGuard_) return true;
        return std::all_of(cells_.begin(), cells_.end(),
                           [&](label c) { return shrinkGuard_->allows(c, inverseLengthsOf(c)); });
    }

    // cellsWithinShrinkGuard for a better trial, noting where the guard refuses it.
    bool withinShrinkGuard()
    {
        if (cellsWithinShrinkGuard()) return true;
        refusedByGuard_ = true;
        return false;
    }

    double shortestEdgeAt(label p) const
    {
        double shortest = 1e300;
        for (label f : facesAt(p))
        {
            const auto [before, after] = neighboursInLoop(mesh_.faces[f], p);
            shortest = std::min(shortest, mag(mesh_.points[after] - mesh_.points[p]));
            shortest = std::min(shortest, mag(mesh_.points[before] - mesh_.points[p]));
        }
        return shortest < 1e300 ? shortest : 0;
    }

    // The geometry a move changes (the faces round p, the cells of the patch) is marked stale
    // and brought up to date only where a score reads it (scoreOf): most trials stop after a
    // few faces. The same figures from the same points, whenever they are computed.
    void moveTo(label p, const Vec3& x)
    {
        mesh_.points[p] = x;
        for (label f : facesAt(p))
            if (!faceStale_[f]) faceStale_[f] = 1, staleFaces_.push_back(f);
        for (label c : cells_)
            if (!cellStale_[c]) cellStale_[c] = 1, staleCells_.push_back(c);
    }

    void refreshFace(label f)
    {
        if (!faceStale_[f]) return;
        faceCentreAndArea(mesh_.faces[f], mesh_.points, g_.faceCentres[f], g_.faceAreas[f]);
        faceStale_[f] = 0;
    }

    void refreshCell(label c)
    {
        if (!cellStale_[c]) return;
        for (label f : mesh_.cellFaces()[c]) refreshFace(f);
        cellGeometry(c);
        cellStale_[c] = 0;
    }

    // Everything stale brought up to date: what the caller reads between points.
    void refreshStale()
    {
        for (label f : staleFaces_) refreshFace(f);
        for (label c : staleCells_) refreshCell(c);
        staleFaces_.clear();
        staleCells_.clear();
    }

    // What a face's score and soundness read: its geometry and its cells'.
    void refreshAround(label f)
    {
        refreshFace(f);
        refreshCell(mesh_.owner[f]);
        if (f < mesh_.nInternalFaces()) refreshCell(mesh_.neighbour[f]);
    }

    double scoreOf(label f)
    {
        refreshAround(f);
        return faceScore(mesh_, g_, limits_, f, margin_);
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

    // The patch's score after a trial move, or nullopt as soon as the faces scored show that it
    // cannot be betterThan `toBeat`, the search's best so far (the excess only grows face by
    // face, the worst too), which spares most trials most of their faces.
    std::optional<PatchScore> score(const PatchScore& toBeat)
    {
        PatchScore s;
        s.limit = limits_.maxNonOrthogonality;
        const double excessBound = toBeat.excess * (1 - 1e-12);
        const double worstBound = std::max(toBeat.worst, s.limit - 1) + 1e-9;
        for (label f : faces_)
        {
            addFace(s, scoreOf(f));
            if (!(s.excess < excessBound && s.worst <= worstBound)) return std::nullopt;
        }
        return s;
    }

    PolyMesh& mesh_;
    LocalGeometry& g_;
    const QualityLimits& limits_;
    const bool keepFacesSound_;
    const bool firstImprovement_;        // else the best of all directions, at each step
    CellShrinkGuard* const shrinkGuard_; // or nullptr: no bound
    bool refusedByGuard_ = false;        // a better move, in the compass step under way
    const ScoreFloor margin_{limits_.maxNonOrthogonality - 10};
    Mask surfaceFace_;
    Mask mayBeNearLimit_;
    Mask faceStale_, cellStale_;
    std::vector<label> staleFaces_, staleCells_;
    std::vector<label> cells_, faces_;
    std::vector<label> mergeScratch_; // collectPatch's
    std::vector<std::pair<double, label>> scored_;
    std::vector<SurfaceCorner> corners_;
    std::vector<Soundness> soundBefore_; // (faces_) at the start of the point's search
    // The points prepareFor was given and their faces.
    struct SharedRecord
    {
        std::vector<label> rowOfPoint; // (nPoints) pointsPrepared's row in facesOfPoints
        std::vector<label> pointsPrepared;
        labelCompactList facesOfPoints;
    };
    std::shared_ptr<SharedRecord> shared_;
};

} // namespace

bool geometryMatchesPoints(const PolyMesh& mesh)
{
    const PolyMesh fresh = mesh.copyWithoutCaches();
    return fresh.faceCentres() == mesh.faceCentres() && fresh.faceAreas() == mesh.faceAreas() &&
           fresh.cellCentres() == mesh.cellCentres() && fresh.cellVolumes() == mesh.cellVolumes();
}

void countMoved(const Mask& moved, const PointFreedoms& freedom, RelaxReport& report)
{
    for (label p = 0; p < freedom.size(); ++p)
        if (moved[p])
        {
            ++report.movedPoints;
            if (freedom.kind(p) != PointFreedom::free) ++report.movedSurfacePoints;
        }
}

namespace
{

// The faces of the cells that use the points (each a point `mover` was prepared for),
// ascending: those whose scores the points' moves can change.
std::vector<label> facesOfCellsAt(const PolyMesh& mesh, const PointMover& mover,
                                  const std::vector<label>& points)
{
    std::vector<label> cells;
    for (label p : points)
        for (label f : mover.facesAt(p))
        {
            cells.push_back(mesh.owner[f]);
            if (f < mesh.nInternalFaces()) cells.push_back(mesh.neighbour[f]);
        }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    std::vector<label> faces;
    for (label c : cells)
        for (label f : mesh.cellFaces()[c]) faces.push_back(f);
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    return faces;
}

// Whether no point of a cell may move, each cell's answer found once: a bounded pass asks it of
// both cells of every failing face on every sweep.
class ImmovableCells
{
  public:
    ImmovableCells(const PolyMesh& mesh, const PointFreedoms& freedom)
        : mesh_(mesh), freedom_(freedom), known_(static_cast<std::size_t>(mesh.nCells()), unknown)
    {
    }

    bool operator()(label c)
    {
        std::uint8_t& known = known_[c];
        if (known == unknown) known = anyPointMay(c) ? movable : immovable;
        return known == immovable;
    }

  private:
    bool anyPointMay(label c) const
    {
        for (label f : mesh_.cellFaces()[c])
            for (label p : mesh_.faces[f])
                if (freedom_.kind(p) != PointFreedom::fixed) return true;
        return false;
    }

    static constexpr std::uint8_t unknown = 0, movable = 1, immovable = 2;
    const PolyMesh& mesh_;
    const PointFreedoms& freedom_;
    std::vector<std::uint8_t> known_; // (nCells)
};

// Which searches of the quality stage's points would find what they found before. A move of a
// point changes its faces and its cells (those using it); a point's search reads the faces of
// its cells and both cells of each of those faces. So a point whose search found no move
// finds none again until a move changes one of those cells: the moves are counted, each cell
// stamped with the count of the last move that changed it, and each point with the count at
// its search in vain.
class SearchesInVain
{
  public:
    SearchesInVain(label nPoints, label nCells) : searchedAt_(nPoints, 0), cellMovedAt_(nCells, 0)
    {
    }

    void searchedInVain(label p) { searchedAt_[p] = moves_; }

    // Point q moved (its faces: `facesOfQ`).
    void moved(const PolyMesh& mesh, std::span<const label> facesOfQ)
    {
        ++moves_;
        for (label f : facesOfQ)
        {
            cellMovedAt_[mesh.owner[f]] = moves_;
            if (f < mesh.nInternalFaces()) cellMovedAt_[mesh.neighbour[f]] = moves_;
        }
    }

    // Whether p's search would find no move again (its faces: `facesOfP`).
    bool wouldFindNothing(const PolyMesh& mesh, label p, std::span<const label> facesOfP) const
    {
        const std::uint32_t at = searchedAt_[p];
        if (at == 0) return false;
        const auto& cellFaces = mesh.cellFaces();
        const auto changedSince = [&](label f)
        {
            return cellMovedAt_[mesh.owner[f]] > at ||
                   (f < mesh.nInternalFaces() && cellMovedAt_[mesh.neighbour[f]] > at);
        };
        for (label pf : facesOfP)
            for (label c :
                 {mesh.owner[pf], pf < mesh.nInternalFaces() ? mesh.neighbour[pf] : NO_INDEX})
                if (c != NO_INDEX)
                    for (label f : cellFaces[c])
                        if (changedSince(f)) return false;
        return true;
    }

  private:
    std::vector<std::uint32_t> searchedAt_;  // (nPoints) 0: not searched in vain
    std::vector<std::uint32_t> cellMovedAt_; // (nCells)
    std::uint32_t moves_ = 1;
};

} // namespace

namespace
{

// The mover prepared for the candidates (point, a cell of it), in their order: round each point
// where they are all inside the volume and a few against the faces (each point's cells and
// their faces, about 60 faces' loops read, against every face's loop), else by the pass over
// the faces.
void prepare(PointMover& mover, const PolyMesh& mesh, const PointFreedoms& freedom,
             const std::vector<std::pair<label, label>>& candidates)
{
    std::vector<label> points, seedCells;
    points.reserve(candidates.size());
    seedCells.reserve(candidates.size());
    for (const auto& [p, c] : candidates)
    {
        points.push_back(p);
        seedCells.push_back(c);
    }
    const bool inside = std::all_of(points.begin(), points.end(),
                                    [&](label p) { return freedom.kind(p) == PointFreedom::free; });
    if (inside && 16 * static_cast<label>(points.size()) < mesh.nFaces())
        mover.prepareAround(std::move(points), seedCells);
    else
        mover.prepareFor(std::move(points));
}

// Which faces fail `limits` (faceScore) into `failing`, and which score a degree below the
// limit or above into `nearLimit` (from a floor just below that: the scores above it are
// those a floor at the limit gives, so the failing faces are the same); with `watch`, every
// face and cell noted there too. In parallel, in one pass over the geometry.
void findFailingFaces(const PolyMesh& mesh, const LocalGeometry& g, const QualityLimits& limits,
                      Mask& failing, Mask& nearLimit, FaceWatch* watch)
{
    const ScoreFloor belowNear(limits.maxNonOrthogonality - 1 - 1e-6);
    const label nFaces = mesh.nFaces();
    const label nCells = mesh.nCells();
#pragma omp parallel if (pd::worthThreads(nFaces))
    {
        std::optional<FaceWatch> part;
        if (watch) part = watch->part();
        FaceWatch* notes = part ? &*part : nullptr;
#pragma omp for schedule(static) nowait
        for (label f = 0; f < nFaces; ++f)
        {
            const double score = faceScore(mesh, g, limits, f, belowNear, notes);
            failing[f] = failsLimits(score, limits);
            nearLimit[f] = score > belowNear.degrees;
        }
        if (watch)
        {
#pragma omp for schedule(static) nowait
            for (label c = 0; c < nCells; ++c) part->noteCell(g.cellVolumes[c]);
#pragma omp critical(pdFaceWatchMerge)
            watch->merge(*part);
        }
    }
}

} // namespace

RelaxReport relaxFailingCells(PolyMesh& mesh, const PointFreedoms& freedom,
                              const QualityLimits& limits, int maxSweeps, bool keepFacesSound,
                              CompassStep compassStep, FaceWatch* watch,
                              CellShrinkGuard* shrinkGuard)
{
    RelaxReport report;
    LocalGeometry g = mesh.takeGeometry();
    const label nFaces = mesh.nFaces();
    Mask moved(mesh.nPoints(), false);
    PointMover mover(mesh, g, limits, keepFacesSound, compassStep == CompassStep::firstBetter,
                     shrinkGuard);
    const ScoreFloor atLimit(limits.maxNonOrthogonality);
    Mask onFailingFace(mesh.nPoints(), 0);
    Mask failing(nFaces, 0);
    SearchesInVain searches(mesh.nPoints(), mesh.nCells());
    std::optional<ImmovableCells> immovable;
    if (shrinkGuard) immovable.emplace(mesh, freedom);
    label failingBefore = 0; // bounded: faces failing before the last sweep
    // After the first sweep only the faces of the cells round the points the last one moved
    // can have changed: their scores alone are taken again.
    std::vector<label> rescore;
    for (int sweep = 0; sweep < maxSweeps; ++sweep)
    {
        // The points of the cells of the faces that fail, that may move; those of the failing
        // faces themselves first, which turn the faces and mostly mend them, so that the others
        // mostly find their patch mended and stop at once.
        std::vector<std::pair<label, label>> candidates; // (point, a cell of it)
        std::fill(onFailingFace.begin(), onFailingFace.end(), 0);
        {
            PD_PROFILE("find failing faces");
            // Each face's score is read-only work: in parallel, the flags gathered in order.
            if (sweep == 0)
                findFailingFaces(mesh, g, limits, failing, mover.mayBeNearLimit(), watch);
            else
            {
                const auto nRescore = static_cast<std::int64_t>(rescore.size());
#pragma omp parallel for schedule(static) if (pd::worthThreads(nRescore))
                for (std::int64_t i = 0; i < nRescore; ++i)
                    failing[rescore[i]] =
                        failsLimits(faceScore(mesh, g, limits, rescore[i], atLimit), limits);
            }
        }
        // Bounded (the quality stage below 60), a sweep that mends less than a twentieth of the
        // faces failing before it ends the search: there the bound, or cells kept as they are
        // beside the faces, hold most of them where they are (a NETGEN prism-layer sphere: 2449
        // faces above 40 deg, 2276 after eight sweeps, 3.4 s against 0.05 s at a target of 60).
        if (shrinkGuard)
        {
            const auto nFailing = static_cast<label>(std::count(failing.begin(), failing.end(), 1));
            if (sweep > 0 && 20 * (failingBefore - nFailing) < failingBefore) break;
            failingBefore = nFailing;
        }
        for (label f = 0; f < nFaces; ++f)
        {
            if (!failing[f]) continue;
            // Bounded, the faces of a cell none of whose points may move (a cell kept as it is,
            // -keep) are left: those of a prism layer's top held the search for 1-2 s on
            // test-work's layer meshes of 2-4k cells (against 0.05-0.1 s at a target of 60) and
            // gained it 2-5 deg.
            if (immovable && ((*immovable)(mesh.owner[f]) ||
                              (f < mesh.nInternalFaces() && (*immovable)(mesh.neighbour[f]))))
                continue;
            for (label p : mesh.faces[f]) onFailingFace[p] = 1;
            const label cells[2] = {mesh.owner[f],
                                    f < mesh.nInternalFaces() ? mesh.neighbour[f] : NO_INDEX};
            for (label c : cells)
                if (c != NO_INDEX)
                    // Through the cell's faces: cellPoints would be built for the whole mesh.
                    for (label cf : mesh.cellFaces()[c])
                        for (label p : mesh.faces[cf])
                            if (freedom.kind(p) != PointFreedom::fixed)
                                candidates.emplace_back(p, c);
        }
        // By point, each with the lowest of its cells (any would do).
        std::sort(candidates.begin(), candidates.end());
        candidates.erase(std::unique(candidates.begin(), candidates.end(),
                                     [](const auto& a, const auto& b)
                                     { return a.first == b.first; }),
                         candidates.end());
        std::stable_partition(candidates.begin(), candidates.end(),
                              [&](const auto& candidate)
                              { return onFailingFace[candidate.first] != 0; });
        if (candidates.empty()) break;
        PD_PROFILE("move points");
        prepare(mover, mesh, freedom, candidates);
        std::vector<label> movedNow;
        for (label p : mover.preparedPoints())
            if (searches.wouldFindNothing(mesh, p, mover.facesAt(p)))
                continue;
            else if (mover.relax(p, freedom[p]))
            {
                moved[p] = 1;
                movedNow.push_back(p);
                searches.moved(mesh, mover.facesAt(p));
            }
            else
                searches.searchedInVain(p);
        ++report.sweeps;
        if (movedNow.empty()) break;
        rescore = facesOfCellsAt(mesh, mover, movedNow);
        if (watch)
            watch->changedFaces.insert(watch->changedFaces.end(), rescore.begin(), rescore.end());
    }
    if (watch)
    {
        std::vector<label>& changed = watch->changedFaces;
        std::sort(changed.begin(), changed.end());
        changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    }
    countMoved(moved, freedom, report);
    report.moved.reserve(static_cast<std::size_t>(report.movedPoints));
    for (label p = 0; p < mesh.nPoints(); ++p)
        if (moved[p]) report.moved.push_back(p);
    // The geometry is up to date with the points (each search refreshes what it left stale),
    // the same figures a computation from scratch gives: the caller's assessment needs no
    // second one (0.16 s on the 2.2M-tet cube at -qualityTarget 35).
    mesh.restoreGeometry(std::move(g));
    PD_PARANOID_ASSERT(geometryMatchesPoints(mesh));
    return report;
}

} // namespace pd
