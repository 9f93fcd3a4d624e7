#include "mesh/PolyMesh.hpp"
#include "core/Profile.hpp"

#include "mesh/Addressing.hpp"
#include "mesh/meshGeometry.hpp"

#include <algorithm>
#include <optional>

namespace pd
{

struct PolyMesh::Derived
{
    std::optional<label> nCells;
    std::optional<std::vector<Edge>> edges;
    std::optional<labelCompactList> faceEdges;
    std::optional<labelCompactList> edgeFaces;
    std::optional<labelCompactList> pointEdges;
    std::optional<labelCompactList> pointFaces;
    std::optional<labelCompactList> pointCells;
    std::optional<labelCompactList> cellFaces;
    std::optional<labelCompactList> cellPoints;
    std::optional<std::vector<Vec3>> faceCentres;
    std::optional<std::vector<Vec3>> faceAreas;
    std::optional<std::vector<Vec3>> cellCentres;
    std::optional<std::vector<double>> cellVolumes;
};

PolyMesh::PolyMesh() = default;
PolyMesh::~PolyMesh() = default;
PolyMesh::PolyMesh(PolyMesh&&) noexcept = default;
PolyMesh& PolyMesh::operator=(PolyMesh&&) noexcept = default;

PolyMesh::Derived& PolyMesh::derived() const
{
    if (!derived_) derived_ = std::make_unique<Derived>();
    return *derived_;
}

void PolyMesh::clearDerived()
{
    derived_.reset();
}

void PolyMesh::releaseDerived() const
{
    derived_.reset();
}

void PolyMesh::releaseCellPoints() const
{
    if (derived_) derived_->cellPoints.reset();
}

void PolyMesh::primeEdges(std::vector<Edge> edges) const
{
    PD_ASSERT(!derived().edges);
    derived().edges = std::move(edges);
}

bool PolyMesh::hasEdges() const
{
    return derived().edges.has_value();
}

void PolyMesh::primeCellPoints(labelCompactList cellPoints) const
{
    PD_ASSERT(cellPoints.size() == nCells());
    derived().cellPoints = std::move(cellPoints);
}

label PolyMesh::nCells() const
{
    auto& d = derived();
    if (!d.nCells)
    {
        label n = 0;
        for (label c : owner) n = std::max(n, c + 1);
        for (label c : neighbour) n = std::max(n, c + 1);
        d.nCells = n;
    }
    return *d.nCells;
}

label PolyMesh::patchOfFace(label f) const
{
    if (f < nInternalFaces()) return NO_INDEX;
    auto it = std::upper_bound(patches.begin(), patches.end(), f,
                               [](label face, const Patch& p) { return face < p.start; });
    if (it == patches.begin()) return NO_INDEX;
    const label pi = static_cast<label>(it - patches.begin()) - 1;
    return f < patches[pi].start + patches[pi].size ? pi : NO_INDEX;
}

std::vector<label> PolyMesh::boundaryFacePatch() const
{
    std::vector<label> result(nBoundaryFaces(), NO_INDEX);
    const label nInternal = nInternalFaces();
    for (label pi = 0; pi < static_cast<label>(patches.size()); ++pi)
        for (label f = patches[pi].start; f < patches[pi].start + patches[pi].size; ++f)
            if (f >= nInternal && f < nFaces()) result[f - nInternal] = pi;
    return result;
}

const std::vector<Edge>& PolyMesh::edges() const
{
    auto& d = derived();
    if (!d.edges)
    {
        PD_PROFILE("edges");
        d.edges.emplace();
        d.faceEdges.emplace();
        buildEdges(faces, nPoints(), *d.edges, *d.faceEdges);
    }
    return *d.edges;
}

const labelCompactList& PolyMesh::faceEdges() const
{
    auto& d = derived();
    if (!d.faceEdges)
    {
        // Edges already built (or primed) stay: references to them must not dangle.
        PD_PROFILE("faceEdges");
        std::vector<Edge> edges;
        d.faceEdges.emplace();
        buildEdges(faces, nPoints(), edges, *d.faceEdges);
        if (!d.edges) d.edges = std::move(edges);
    }
    return *d.faceEdges;
}

const labelCompactList& PolyMesh::edgeFaces() const
{
    auto& d = derived();
    if (!d.edgeFaces)
    {
        PD_PROFILE("edgeFaces");
        d.edgeFaces = invertCompactList(faceEdges(), static_cast<label>(edges().size()));
    }
    return *d.edgeFaces;
}

const labelCompactList& PolyMesh::pointEdges() const
{
    auto& d = derived();
    if (!d.pointEdges) d.pointEdges = buildPointEdges(edges(), nPoints());
    return *d.pointEdges;
}

const labelCompactList& PolyMesh::pointFaces() const
{
    auto& d = derived();
    if (!d.pointFaces)
    {
        PD_PROFILE("pointFaces");
        d.pointFaces = invertCompactList(faces, nPoints());
    }
    return *d.pointFaces;
}

const labelCompactList& PolyMesh::pointCells() const
{
    auto& d = derived();
    if (!d.pointCells)
    {
        PD_PROFILE("pointCells");
        d.pointCells = buildPointCells(cellFaces(), faces, nPoints());
    }
    return *d.pointCells;
}

const labelCompactList& PolyMesh::cellFaces() const
{
    auto& d = derived();
    if (!d.cellFaces)
    {
        PD_PROFILE("cellFaces");
        d.cellFaces = buildCellFaces(owner, neighbour, nCells());
    }
    return *d.cellFaces;
}

const labelCompactList& PolyMesh::cellPoints() const
{
    auto& d = derived();
    if (!d.cellPoints)
    {
        PD_PROFILE("cellPoints");
        d.cellPoints = buildCellPoints(cellFaces(), faces, nPoints());
    }
    return *d.cellPoints;
}

const std::vector<Vec3>& PolyMesh::faceCentres() const
{
    auto& d = derived();
    if (!d.faceCentres)
    {
        PD_PROFILE("face geometry");
        d.faceCentres.emplace();
        d.faceAreas.emplace();
        computeFaceGeometry(faces, points, *d.faceCentres, *d.faceAreas);
    }
    return *d.faceCentres;
}

const std::vector<Vec3>& PolyMesh::faceAreas() const
{
    faceCentres();
    return *derived().faceAreas;
}

const std::vector<Vec3>& PolyMesh::cellCentres() const
{
    auto& d = derived();
    if (!d.cellCentres)
    {
        PD_PROFILE("cell geometry");
        d.cellCentres.emplace();
        d.cellVolumes.emplace();
        computeCellGeometry(owner, cellFaces(), faceCentres(), faceAreas(), *d.cellCentres,
                            *d.cellVolumes);
    }
    return *d.cellCentres;
}

const std::vector<double>& PolyMesh::cellVolumes() const
{
    cellCentres();
    return *derived().cellVolumes;
}

PolyMesh::Geometry PolyMesh::takeGeometry()
{
    cellVolumes(); // all four computed
    Derived& d = derived();
    Geometry g{std::move(*d.faceCentres), std::move(*d.faceAreas), std::move(*d.cellCentres),
               std::move(*d.cellVolumes)};
    d.faceCentres.reset();
    d.faceAreas.reset();
    d.cellCentres.reset();
    d.cellVolumes.reset();
    return g;
}

PolyMesh PolyMesh::copyWithoutCaches() const
{
    PolyMesh copy;
    copy.points = points;
    copy.faces = faces;
    copy.owner = owner;
    copy.neighbour = neighbour;
    copy.patches = patches;
    copy.cellZones = cellZones;
    copy.faceZones = faceZones;
    return copy;
}

void PolyMesh::restoreGeometry(Geometry geometry)
{
    PD_ASSERT(static_cast<label>(geometry.faceCentres.size()) == nFaces() &&
              static_cast<label>(geometry.faceAreas.size()) == nFaces() &&
              static_cast<label>(geometry.cellCentres.size()) == nCells() &&
              static_cast<label>(geometry.cellVolumes.size()) == nCells());
    Derived& d = derived();
    d.faceCentres = std::move(geometry.faceCentres);
    d.faceAreas = std::move(geometry.faceAreas);
    d.cellCentres = std::move(geometry.cellCentres);
    d.cellVolumes = std::move(geometry.cellVolumes);
}

double PolyMesh::totalVolume() const
{
    double v = 0;
    for (double x : cellVolumes()) v += x;
    return v;
}

} // namespace pd
