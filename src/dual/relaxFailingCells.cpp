// relaxFailingCells: the repair's final stage, moving the free points of the cells that still
// fail the quality limits; and orthogonalisePoints, the quality stage's sweeps of every free
// point toward orthogonal faces. One point mover serves both: the same freedoms, guards and
// lazily refreshed geometry.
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
// and the walk round their points. With `cosineOut`, an internal face's cosine of its
// non-orthogonality goes there too (as misalignmentOf computes it, bit for bit).
double faceScore(const PolyMesh& mesh, const LocalGeometry& g, const QualityLimits& limits, label f,
                 const ScoreFloor& floor, double* cosineOut = nullptr)
{
    const label own = mesh.owner[f];
    const Vec3& S = g.faceAreas[f];
    const Vec3& xf = g.faceCentres[f];
    const Vec3 Cpf = xf - g.cellCentres[own];
    double score = floor.degrees;
    const double pyrOwn = dot(S, Cpf) / 3;
    if (!(pyrOwn > 1e-10 * std::abs(g.cellVolumes[own]))) score = 1000;
    Vec3 d;
    const bool internal = f < mesh.nInternalFaces();
    if (internal)
    {
        const label nei = mesh.neighbour[f];
        const Vec3& Cn = g.cellCentres[nei];
        if (!(dot(S, Cn - xf) / 3 > 1e-10 * std::abs(g.cellVolumes[nei]))) score = 1000;
        d = Cn - g.cellCentres[own];
        const double cosine = check::nonOrthogonalityCosine(d, S);
        if (cosineOut) *cosineOut = cosine;
        if (!(cosine > floor.cosine))
            score =
                std::max(score, std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / std::numbers::pi);
    }
    else
    {
        const Vec3 n = normalised(S);
        d = n * dot(n, Cpf);
    }
    // check::skewness is at most |sv| / (floorFactor |d|): past that bound only when it can
    // score above the floor.
    const double floorFactor = internal ? 0.2 : 0.4;
    const auto scaled = [&](double skew)
    { return skew / limits.maxSkewness * limits.maxNonOrthogonality; };
    const Vec3 sv = Cpf - (dot(S, Cpf) / (dot(S, d) + ROOTVSMALL)) * d;
    if (scaled(mag(sv) / (floorFactor * mag(d) + ROOTVSMALL)) <= score) return score;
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
               bool firstImprovement)
        : mesh_(mesh), g_(g), limits_(limits), keepFacesSound_(keepFacesSound),
          firstImprovement_(firstImprovement), surfaceFace_(surfaceFaces(mesh)),
          faceStale_(mesh.nFaces(), 0), cellStale_(mesh.nCells(), 0),
          shared_(std::make_shared<SharedRecord>())
    {
        shared_->rowOfPoint.assign(static_cast<std::size_t>(mesh.nPoints()), NO_INDEX);
    }

    // A mover of `primary`'s mesh and geometry sharing its prepared points, their faces and its
    // record of the faces' figures, with its own scratch: for a second thread moving points
    // whose cells, and the cells next to them, no point the primary moves meanwhile has.
    struct Sharing
    {
    };
    PointMover(const PointMover& primary, Sharing)
        : mesh_(primary.mesh_), g_(primary.g_), limits_(primary.limits_),
          keepFacesSound_(primary.keepFacesSound_), firstImprovement_(primary.firstImprovement_),
          surfaceFace_(primary.surfaceFace_), faceStale_(primary.faceStale_.size(), 0),
          cellStale_(primary.cellStale_.size(), 0), shiftOfCell_(primary.shiftOfCell_.size(), 0),
          shared_(primary.shared_)
    {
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

    // The points prepareFor was given last, in its order (the caller's list moved in, not
    // copied: all the dual's points for orthogonalise).
    const std::vector<label>& preparedPoints() const { return shared_->pointsPrepared; }
    // (preparedPoints) the faces of each, ascending.
    const labelCompactList& preparedFaces() const { return shared_->facesOfPoints; }

    // The prepared points reordered by `group` ((preparedPoints) 0, 1 or 2), in place (their
    // faces stay found: the list's memory is not needed twice), each group in its order: the
    // three groups' points.
    std::array<std::span<const label>, 3> groupPrepared(const Mask& group)
    {
        std::vector<label>& points = shared_->pointsPrepared;
        PD_ASSERT(group.size() == points.size());
        std::array<std::size_t, 4> start{};
        for (std::uint8_t g : group) ++start[g + 1];
        for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
        std::array<std::size_t, 3> next{start[0], start[1], start[2]};
        std::vector<label> ordered(points.size());
        for (std::size_t i = 0; i < points.size(); ++i) ordered[next[group[i]]++] = points[i];
        points.swap(ordered);
        const std::span<const label> all(points);
        return {all.subspan(start[0], start[1] - start[0]),
                all.subspan(start[1], start[2] - start[1]),
                all.subspan(start[2], start[3] - start[2])};
    }

    // Moves point p by compass search, within its freedom, to lower its patch's score; true if
    // it moved.
    bool relax(label p, const PointFreedom& freedom)
    {
        collectPatch(p);
        // Most candidates find their patch mended by the moves before them (97 % of the quality
        // stage's on the 2.2M-tet cube at target 35): told by their faces' scores alone, before
        // the search's set-up scores and sorts them all.
        if (patchClearOfLimit()) return false;
        collectSurfaceCorners(p);
        const std::vector<Vec3> directions = directionsFor(freedom);
        double step = 0.1 * shortestEdgeAt(p);
        if (!(step > 0) || directions.empty()) return false;
        const double smallest = step / 64;
        PatchScore current = sortWorstFacesFirst();
        if (keepFacesSound_) recordSoundness();
        const Vec3 start = mesh_.points[p];
        std::size_t lastDirection = 0;
        // Done once every face it moves is below the limit with a degree to spare: a move never
        // lifts a face there above that (betterThan), so going on would only polish.
        for (int iteration = 0; iteration < 200 && step > smallest && !current.clearOfLimit();
             ++iteration)
        {
            const Vec3 here = mesh_.points[p];
            const bool improved =
                firstImprovement_
                    ? stepToFirstBetter(p, here, step, directions, lastDirection, current)
                    : stepToBest(p, here, step, directions, current);
            if (!improved)
            {
                moveTo(p, here);
                step /= 2;
            }
        }
        refreshStale();
        return !(mesh_.points[p] == start);
    }

    // Moves point p, within its freedom, toward the point equidistant from the centres of the
    // cells around it (where every face through p would be orthogonal to the line between its
    // cells' centres, were those centres to stay), as far as that lowers the sum of 1 - cos of
    // the non-orthogonality over the patch's internal faces (checkMesh's average is the arc
    // cosine of the mean cosine) without lifting the patch's worst score above the larger of
    // the limit and its own, keeping the faces sound, turning no face corner back and folding
    // no surface face. True if it moved.
    bool orthogonalise(label p, const PointFreedom& freedom)
    {
        if (freedom.kind == PointFreedom::fixed) return false;
        collectPatch(p);
        Vec3 target;
        if (!equidistantPoint(p, target)) return false;
        Vec3 move = target - mesh_.points[p];
        if (freedom.kind == PointFreedom::inPlane)
            move -= dot(move, freedom.axis) * freedom.axis;
        else if (freedom.kind == PointFreedom::alongLine)
            move = dot(move, freedom.axis) * freedom.axis;
        const double cap = 0.3 * shortestEdgeAt(p);
        if (mag(move) > cap) move *= cap / mag(move);
        if (!(mag(move) > 0)) return false;
        collectSurfaceCorners(p);
        collectFaceCorners(p);
        // The figures of the patch's faces as they are, from the record: a point's move changes
        // those of its patch's faces only, and they are recorded when it is taken.
        double before = 0, worstBefore = 0;
        soundBefore_.clear();
        for (label f : faces_)
        {
            const FaceFigures& figures = shared_->figures[f];
            worstBefore = std::max(worstBefore, figures.score);
            if (f < mesh_.nInternalFaces()) before += figures.misalignment;
            soundBefore_.push_back(figures.soundness);
        }
        const ScoreFloor allowed(std::max(worstBefore, limits_.maxNonOrthogonality));
        const Vec3 start = mesh_.points[p];
        centresBefore_.clear();
        for (label c : cells_) centresBefore_.push_back(g_.cellCentres[c]);
        markFacesOfPoint(p);
        for (double fraction : {1.0, 0.5})
        {
            moveTo(p, start + fraction * move);
            if (foldsSurface(p) || turnsCornersBack()) continue;
            const double after = trialMisalignment(allowed);
            if (!(after < before * (1 - 1e-9))) continue;
            recordCentreShifts();
            const bool sound = !keepFacesSound_ || facesStaySound(&trialFigures_);
            clearCentreShifts();
            if (!sound) continue;
            refreshStale();
            for (std::size_t i = 0; i < faces_.size(); ++i)
                shared_->figures[faces_[i]] = trialFigures_[i];
            return true;
        }
        moveTo(p, start);
        refreshStale();
        return false;
    }

    // faceOfMovedPoint_: for each face of the patch (faces_, ascending), whether p is on it.
    void markFacesOfPoint(label p)
    {
        const auto atP = facesAt(p);
        faceOfMovedPoint_.assign(faces_.size(), 0);
        std::size_t k = 0;
        for (std::size_t i = 0; i < faces_.size() && k < atP.size(); ++i)
        {
            while (k < atP.size() && atP[k] < faces_[i]) ++k;
            if (k < atP.size() && atP[k] == faces_[i]) faceOfMovedPoint_[i] = 1;
        }
    }

    // orthogonalise's record of every face's figures, made from the geometry as it is (up to
    // date: the mesh's own, fresh), before the first point.
    void recordFaceFigures()
    {
        const label nFaces = mesh_.nFaces();
        std::vector<FaceFigures>& figures = shared_->figures;
        figures.resize(static_cast<std::size_t>(nFaces));
        shiftOfCell_.assign(static_cast<std::size_t>(mesh_.nCells()), 0);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nFaces))
        for (label f = 0; f < nFaces; ++f)
            figures[f] = {misalignmentOf(f), faceScore(mesh_, g_, limits_, f, margin_),
                          soundnessOf(f, true)};
    }

  private:
    // The point equidistant (least squares, nearest p where that leaves a choice) from the
    // centres of the cells round p: the circumcentre of the four centres round a primal tet's
    // central point.
    bool equidistantPoint(label p, Vec3& target)
    {
        if (cells_.size() < 2) return false;
        for (label c : cells_) refreshCell(c);
        Vec3 mean;
        double meanSquare = 0;
        for (label c : cells_)
        {
            mean += g_.cellCentres[c];
            meanSquare += dot(g_.cellCentres[c], g_.cellCentres[c]);
        }
        const double n = static_cast<double>(cells_.size());
        mean /= n;
        meanSquare /= n;
        double m[3][3] = {};
        Vec3 rhs;
        for (label c : cells_)
        {
            const Vec3 a = g_.cellCentres[c] - mean;
            const double b = 0.5 * (dot(g_.cellCentres[c], g_.cellCentres[c]) - meanSquare);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) m[i][j] += a[i] * a[j];
            rhs += b * a;
        }
        // A pull toward p itself: where the centres leave a direction free (fewer than four,
        // or nearly coplanar), the point stays put along it.
        const double pull = 1e-3 * (m[0][0] + m[1][1] + m[2][2]) / 3;
        for (int i = 0; i < 3; ++i) m[i][i] += pull;
        rhs += pull * mesh_.points[p];
        return solveSymmetric3(m, rhs, target);
    }

    static bool solveSymmetric3(const double m[3][3], const Vec3& rhs, Vec3& x)
    {
        const auto det3 = [](const double a[3][3])
        {
            return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                   a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                   a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
        };
        const double det = det3(m);
        if (!(std::abs(det) > 0)) return false;
        for (int k = 0; k < 3; ++k)
        {
            double a[3][3];
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) a[i][j] = j == k ? rhs[i] : m[i][j];
            x[k] = det3(a) / det;
        }
        return std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z);
    }

    // 1 - cos of an internal face's non-orthogonality (its geometry and its cells' up to
    // date), 0 for a boundary face.
    double misalignmentOf(label f) const
    {
        if (f >= mesh_.nInternalFaces()) return 0;
        const Vec3 d = g_.cellCentres[mesh_.neighbour[f]] - g_.cellCentres[mesh_.owner[f]];
        const Vec3& S = g_.faceAreas[f];
        return 1 - check::nonOrthogonalityCosine(d, S);
    }

    // After a trial move: the sum over the patch's internal faces of 1 - cos of their
    // non-orthogonality (checkMesh's average is the arc cosine of the mean cosine), the faces'
    // figures in trialFigures_; infinite as soon as a face scores above `allowed` (a trial
    // that lifts a face past what is allowed). The scores recorded are at the margin's floor,
    // as recordFaceFigures makes them: above `allowed` exactly where they are at its floor.
    double trialMisalignment(const ScoreFloor& allowed)
    {
        double sum = 0;
        trialFigures_.resize(faces_.size());
        for (std::size_t i = 0; i < faces_.size(); ++i)
        {
            const label f = faces_[i];
            refreshAround(f);
            FaceFigures& figures = trialFigures_[i];
            double cosine = 1;
            figures.score = faceScore(mesh_, g_, limits_, f, margin_, &cosine);
            if (figures.score > allowed.degrees) return std::numeric_limits<double>::infinity();
            // misalignmentOf(f), from the cosine the score computed.
            figures.misalignment = f < mesh_.nInternalFaces() ? 1 - cosine : 0;
            sum += figures.misalignment;
        }
        return sum;
    }

    // Every corner of each face through p, and how far it turns the face's way now (the sine of
    // its turn about the face's normal): a move must keep a convex corner convex and turn a
    // concave one no further back (checkMesh -allGeometry's concave faces). All of them, since
    // the move turns the face's normal too.
    void collectFaceCorners(label p)
    {
        faceCorners_.clear();
        for (label f : facesAt(p))
        {
            const auto face = mesh_.faces[f];
            const std::size_t n = face.size();
            for (std::size_t i = 0; i < n; ++i)
            {
                FaceCorner c{f, face[(i + n - 1) % n], face[i], face[(i + 1) % n], 0};
                c.lowest = std::min(0.0, turnOf(c));
                faceCorners_.push_back(c);
            }
        }
    }

    struct FaceCorner
    {
        label face, before, at, after;
        double lowest; // the lowest turn allowed: 0 (not included) or the concave turn before
    };

    // The face's geometry up to date.
    double turnOf(const FaceCorner& c) const
    {
        const Vec3& x = mesh_.points[c.at];
        const Vec3 in = x - mesh_.points[c.before];
        const Vec3 out = mesh_.points[c.after] - x;
        const Vec3& area = g_.faceAreas[c.face];
        return dot(cross(in, out), area) / (mag(in) * mag(out) * mag(area) + ROOTVSMALL);
    }

    bool turnsCornersBack()
    {
        return std::any_of(faceCorners_.begin(), faceCorners_.end(),
                           [&](const FaceCorner& c)
                           {
                               refreshFace(c.face);
                               const double turn = turnOf(c);
                               return c.lowest < 0 ? turn < c.lowest : !(turn > 0);
                           });
    }

    // The faces using p (ascending), a point prepareFor was given.
    std::span<const label> facesAt(label p) const
    {
        PD_DEBUG_ASSERT(shared_->rowOfPoint[p] != NO_INDEX);
        return shared_->facesOfPoints[shared_->rowOfPoint[p]];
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
            if (trial && trial->betterThan(current) && (!keepFacesSound_ || facesStaySound()))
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
            if (trial && trial->betterThan(best) && (!keepFacesSound_ || facesStaySound()))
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
    struct Soundness
    {
        Soundness() = default;
        Soundness(bool positive, double flat, double ownerLowest, double neighbourLowest)
            : flatness(flat), ownerHeight(lowerBound(ownerLowest)),
              neighbourHeight(lowerBound(neighbourLowest)), tetsPositive(positive)
        {
        }
        double flatness = 0;
        // The lowest height of the face-tet apexes, the owner's and the neighbour's centre,
        // over their triangles, or less (a lower bound: rounded down to a float, which keeps
        // orthogonalise's record of every face of the 2.2M-tet cube 21 MB smaller, and where
        // orthogonalise kept it without recomputing): a centre that moves by less leaves
        // every tet positive.
        float ownerHeight = 0, neighbourHeight = 0;
        bool tetsPositive = false;

        static float lowerBound(double height)
        {
            const float rounded = static_cast<float>(height);
            return static_cast<double>(rounded) > height
                       ? std::nextafter(rounded, -std::numeric_limits<float>::infinity())
                       : rounded;
        }
    };

    // A face's figures as orthogonalise reads them: its misalignment (misalignmentOf), score
    // at the margin's floor and soundness.
    struct FaceFigures
    {
        double misalignment;
        double score;
        Soundness soundness;
    };

    // With `heights`, the tets' heights too (what orthogonalise's records keep; the target's
    // search does not read them).
    Soundness soundnessOf(label f, bool heights = false) const
    {
        const Vec3& xf = g_.faceCentres[f];
        const Vec3 towardOwner = xf - g_.cellCentres[mesh_.owner[f]];
        const bool internal = f < mesh_.nInternalFaces();
        const Vec3 towardNeighbour = internal ? g_.cellCentres[mesh_.neighbour[f]] - xf : Vec3{};
        const auto face = mesh_.faces[f];
        bool positive = true;
        double sumOfAreas = 0;
        double ownerHeight = std::numeric_limits<double>::infinity();
        double neighbourHeight = internal ? ownerHeight : 0;
        for (std::size_t i = 0; i < face.size(); ++i)
        {
            const Vec3& a = mesh_.points[face[i]];
            const Vec3& b = mesh_.points[face[(i + 1) % face.size()]];
            const Vec3 triangle = cross(a - xf, b - xf);
            const double twiceArea = mag(triangle);
            sumOfAreas += twiceArea;
            const double towardOwnerHeight = dot(triangle, towardOwner);
            if (!(towardOwnerHeight > 0)) positive = false;
            if (heights)
                ownerHeight =
                    std::min(ownerHeight, twiceArea > 0 ? towardOwnerHeight / twiceArea : 0);
            if (!internal) continue;
            const double towardNeighbourHeight = dot(triangle, towardNeighbour);
            if (!(towardNeighbourHeight > 0)) positive = false;
            if (heights)
                neighbourHeight = std::min(neighbourHeight,
                                           twiceArea > 0 ? towardNeighbourHeight / twiceArea : 0);
        }
        // The cross products are twice the triangles' areas; faceAreas holds the area itself.
        const double flatness = sumOfAreas > 0 ? 2 * mag(g_.faceAreas[f]) / sumOfAreas : 0;
        return {positive, flatness, ownerHeight, neighbourHeight};
    }

    // The soundness of the patch's face i after orthogonalise's trial move, from its record
    // where that settles it: a face away from the moved point keeps its points, so its
    // flatness, and its tets stay positive if neither centre moved as far as their heights.
    // The same verdicts as soundnessOf, which the others get.
    Soundness soundnessAfterMove(std::size_t i) const
    {
        const label f = faces_[i];
        const Soundness& before = soundBefore_[i];
        if (faceOfMovedPoint_[i] || !before.tetsPositive) return soundnessOf(f, true);
        const double ownerHeight = before.ownerHeight - centreShift(mesh_.owner[f]);
        const double neighbourHeight =
            f < mesh_.nInternalFaces() ? before.neighbourHeight - centreShift(mesh_.neighbour[f])
                                       : 1;
        if (!(ownerHeight > 0 && neighbourHeight > 0)) return soundnessOf(f, true);
        return {true, before.flatness, ownerHeight, neighbourHeight};
    }

    // How far cell c's centre moved in the trial (0 outside the patch's cells): from
    // recordCentreShifts, which the trial's soundness reads for every face of the patch.
    double centreShift(label c) const
    {
        return shiftOfCell_[c];
    }

    // The trial's centre shifts, its cells' geometry up to date (trialMisalignment refreshed
    // every face of the patch and so every cell).
    void recordCentreShifts()
    {
        for (std::size_t k = 0; k < cells_.size(); ++k)
        {
            PD_DEBUG_ASSERT(!cellStale_[cells_[k]]);
            shiftOfCell_[cells_[k]] = mag(g_.cellCentres[cells_[k]] - centresBefore_[k]);
        }
    }

    void clearCentreShifts()
    {
        for (label c : cells_) shiftOfCell_[c] = 0;
    }

    void recordSoundness()
    {
        soundBefore_.clear();
        for (label f : faces_) soundBefore_.push_back(soundnessOf(f));
    }

    // Whether no face of the patch turned unsound since soundBefore_ was recorded; with
    // `record`, their soundness now goes into it (as far as the test went).
    bool facesStaySound(std::vector<FaceFigures>* record = nullptr)
    {
        constexpr double warpedBelow = 0.8;
        for (std::size_t i = 0; i < faces_.size(); ++i)
        {
            const label f = faces_[i];
            refreshAround(f);
            const Soundness now = record ? soundnessAfterMove(i) : soundnessOf(f);
            if (record) (*record)[i].soundness = now;
            const Soundness& before = soundBefore_[i];
            if (before.tetsPositive && !now.tetsPositive) return false;
            if (now.flatness < std::min(before.flatness, warpedBelow)) return false;
        }
        return true;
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
    const bool firstImprovement_; // else the best of all directions, at each step
    const ScoreFloor margin_{limits_.maxNonOrthogonality - 10};
    Mask surfaceFace_;
    Mask faceStale_, cellStale_;
    std::vector<label> staleFaces_, staleCells_;
    std::vector<label> cells_, faces_;
    std::vector<label> mergeScratch_; // collectPatch's
    std::vector<std::pair<double, label>> scored_;
    std::vector<SurfaceCorner> corners_;
    std::vector<FaceCorner> faceCorners_;   // orthogonalise's
    std::vector<FaceFigures> trialFigures_; // (faces_) a trial's
    std::vector<Vec3> centresBefore_;       // (cells_) before orthogonalise's trials
    std::vector<double> shiftOfCell_;       // (nCells) recordCentreShifts', 0 between trials
    Mask faceOfMovedPoint_;                 // (faces_) markFacesOfPoint
    std::vector<Soundness> soundBefore_;    // (faces_) at the start of the point's search
    // What movers of one mesh share (see the Sharing constructor): the points prepareFor was
    // given, their faces, and orthogonalise's record of every face's figures.
    struct SharedRecord
    {
        std::vector<label> rowOfPoint; // (nPoints) pointsPrepared's row in facesOfPoints
        std::vector<label> pointsPrepared;
        labelCompactList facesOfPoints;
        std::vector<FaceFigures> figures; // (nFaces) recordFaceFigures
    };
    std::shared_ptr<SharedRecord> shared_;
};

// Whether the mesh's cached geometry is what its points give now, bit for bit.
[[maybe_unused]] bool geometryMatchesPoints(const PolyMesh& mesh)
{
    const PolyMesh fresh = mesh.copyWithoutCaches();
    return fresh.faceCentres() == mesh.faceCentres() && fresh.faceAreas() == mesh.faceAreas() &&
           fresh.cellCentres() == mesh.cellCentres() && fresh.cellVolumes() == mesh.cellVolumes();
}

// The points `moved` (nPoints) counted into the report, those on a surface apart.
void countMoved(const Mask& moved, const PointFreedoms& freedom, RelaxReport& report)
{
    for (label p = 0; p < freedom.size(); ++p)
        if (moved[p])
        {
            ++report.movedPoints;
            if (freedom.kind(p) != PointFreedom::free) ++report.movedSurfacePoints;
        }
}

// orthogonalisePoints' groups of `points` (ascending; their faces: (points) facesOfPoints),
// the same for any thread count: 0 for a point whose cells, and the cells next to those, all
// lie in the first half of the cells by index; 1 for one wholly in the second half so; 2 for
// the rest. The dual's cells follow the primal points' space-filling curve (-numbering
// spatial), so the halves are two lumps of the domain and group 2 the points near where they
// meet. A point of group 0 and one of group 1 share no cell and no face, and neither's move
// reads what the other's writes: the two groups can move at once, and then group 2.
Mask sweepGroups(const PolyMesh& mesh, const std::vector<label>& points,
                 const labelCompactList& facesOfPoints)
{
    const label half = mesh.nCells() / 2;
    const auto halfOf = [&](label c) -> std::uint8_t { return c < half ? 0 : 1; };
    Mask nearOtherHalf(mesh.nCells(), 0);
    for (label f = 0; f < mesh.nInternalFaces(); ++f)
        if (halfOf(mesh.owner[f]) != halfOf(mesh.neighbour[f]))
            nearOtherHalf[mesh.owner[f]] = nearOtherHalf[mesh.neighbour[f]] = 1;
    constexpr std::uint8_t none = 3, between = 2;
    Mask group(points.size(), none);
    for (std::size_t i = 0; i < points.size(); ++i)
    {
        for (label f : facesOfPoints[static_cast<label>(i)])
        {
            const label cells[2] = {mesh.owner[f],
                                    f < mesh.nInternalFaces() ? mesh.neighbour[f] : NO_INDEX};
            for (label c : cells)
            {
                if (c == NO_INDEX) continue;
                const std::uint8_t here = nearOtherHalf[c] ? between : halfOf(c);
                group[i] = group[i] == none || group[i] == here ? here : between;
            }
        }
        if (group[i] == none) group[i] = between;
    }
    return group;
}

} // namespace

RelaxReport orthogonalisePoints(PolyMesh& mesh, const PointFreedoms& freedom,
                                const QualityLimits& limits, int sweeps)
{
    RelaxReport report;
    LocalGeometry g = mesh.takeGeometry();
    Mask moved(mesh.nPoints(), false);
    PointMover mover(mesh, g, limits, true, true);
    std::vector<label> movable;
    for (label p = 0; p < mesh.nPoints(); ++p)
        if (freedom.kind(p) != PointFreedom::fixed) movable.push_back(p);
    mover.prepareFor(std::move(movable));
    mover.recordFaceFigures();
    const std::array<std::span<const label>, 3> groups =
        mover.groupPrepared(sweepGroups(mesh, mover.preparedPoints(), mover.preparedFaces()));
    PointMover second(mover, PointMover::Sharing{});
    (void)mesh.cellFaces(); // built here, not by both threads at once
    const auto move = [&](PointMover& by, std::span<const label> points)
    {
        label count = 0;
        for (label p : points)
            if (by.orthogonalise(p, freedom[p])) moved[p] = 1, ++count;
        return count;
    };
    // Both groups at once only where they are worth a region and the process has the threads
    // (a team of its threads: the two sections take two of them).
    const bool inParallel =
        pd::worthThreads(static_cast<std::int64_t>(groups[0].size() + groups[1].size())) &&
        omp_get_max_threads() > 1;
    for (int sweep = 0; sweep < sweeps; ++sweep)
    {
        label first = 0, other = 0;
#pragma omp parallel sections if (inParallel)
        {
#pragma omp section
            first = move(mover, groups[0]);
#pragma omp section
            other = move(second, groups[1]);
        }
        const label between = move(mover, groups[2]);
        ++report.sweeps;
        if (first + other + between == 0) break;
    }
    countMoved(moved, freedom, report);
    mesh.restoreGeometry(std::move(g));
    PD_PARANOID_ASSERT(geometryMatchesPoints(mesh));
    return report;
}

RelaxReport relaxFailingCells(PolyMesh& mesh, const PointFreedoms& freedom,
                              const QualityLimits& limits, int maxSweeps, bool keepFacesSound,
                              CompassStep compassStep)
{
    RelaxReport report;
    LocalGeometry g = mesh.takeGeometry();
    const label nFaces = mesh.nFaces();
    Mask moved(mesh.nPoints(), false);
    PointMover mover(mesh, g, limits, keepFacesSound, compassStep == CompassStep::firstBetter);
    const ScoreFloor atLimit(limits.maxNonOrthogonality);
    Mask onFailingFace(mesh.nPoints(), 0);
    Mask failing(nFaces, 0);
    for (int sweep = 0; sweep < maxSweeps; ++sweep)
    {
        // The points of the cells of the faces that fail, that may move; those of the failing
        // faces themselves first, which turn the faces and mostly mend them, so that the others
        // mostly find their patch mended and stop at once.
        std::vector<label> candidates;
        std::fill(onFailingFace.begin(), onFailingFace.end(), 0);
        {
            PD_PROFILE("find failing faces");
            // Each face's score is read-only work: in parallel, the flags gathered in order.
#pragma omp parallel for schedule(static) if (pd::worthThreads(nFaces))
            for (label f = 0; f < nFaces; ++f)
                failing[f] = failsLimits(faceScore(mesh, g, limits, f, atLimit), limits);
        }
        for (label f = 0; f < nFaces; ++f)
        {
            if (!failing[f]) continue;
            for (label p : mesh.faces[f]) onFailingFace[p] = 1;
            const label cells[2] = {mesh.owner[f],
                                    f < mesh.nInternalFaces() ? mesh.neighbour[f] : NO_INDEX};
            for (label c : cells)
                if (c != NO_INDEX)
                    // Through the cell's faces: cellPoints would be built for the whole mesh.
                    for (label cf : mesh.cellFaces()[c])
                        for (label p : mesh.faces[cf])
                            if (freedom.kind(p) != PointFreedom::fixed) candidates.push_back(p);
        }
        std::sort(candidates.begin(), candidates.end());
        candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
        std::stable_partition(candidates.begin(), candidates.end(),
                              [&](label p) { return onFailingFace[p] != 0; });
        if (candidates.empty()) break;
        bool any = false;
        PD_PROFILE("move points");
        mover.prepareFor(std::move(candidates));
        for (label p : mover.preparedPoints())
            if (mover.relax(p, freedom[p]))
            {
                moved[p] = 1;
                any = true;
            }
        ++report.sweeps;
        if (!any) break;
    }
    countMoved(moved, freedom, report);
    // The geometry is up to date with the points (each search refreshes what it left stale),
    // the same figures a computation from scratch gives: the caller's assessment needs no
    // second one (0.16 s on the 2.2M-tet cube at -qualityTarget 35).
    mesh.restoreGeometry(std::move(g));
    PD_PARANOID_ASSERT(geometryMatchesPoints(mesh));
    return report;
}

} // namespace pd
