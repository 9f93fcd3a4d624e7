// pointFreedoms: how each point of a mesh may move and leave its boundary and faceZone surfaces
// as they are.
#include "dual/DualQuality.hpp"

#include "core/Assert.hpp"
#include "core/Threads.hpp"
#include "geometry/Polygon.hpp"

#include "core/Mask.hpp"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace pd
{

Mask surfaceFaces(const PolyMesh& mesh)
{
    Mask surface(mesh.nFaces(), 0);
    for (label f = mesh.nInternalFaces(); f < mesh.nFaces(); ++f) surface[f] = 1;
    for (const Zone& z : mesh.faceZones)
        for (label f : z.labels) surface[f] = 1;
    return surface;
}

PointFreedom PointFreedoms::operator[](label p) const
{
    const PointFreedom::Kind k = kind_[p];
    if (k != PointFreedom::inPlane && k != PointFreedom::alongLine) return {k, {}};
    const auto at = std::lower_bound(axisPoint_.begin(), axisPoint_.end(), p);
    PD_ASSERT(at != axisPoint_.end() && *at == p);
    return {k, axis_[at - axisPoint_.begin()]};
}

void PointFreedoms::set(label p, const PointFreedom& freedom)
{
    kind_[p] = freedom.kind;
    if (freedom.kind != PointFreedom::inPlane && freedom.kind != PointFreedom::alongLine) return;
    PD_ASSERT(axisPoint_.empty() || axisPoint_.back() < p);
    axisPoint_.push_back(p);
    axis_.push_back(freedom.axis);
}

PointFreedoms interiorPointFreedoms(const PolyMesh& mesh)
{
    PointFreedoms freedom(mesh.nPoints());
    const Mask surface = surfaceFaces(mesh);
    for (label f = 0; f < mesh.nFaces(); ++f)
        if (surface[f])
            for (label p : mesh.faces[f]) freedom.fix(p);
    return freedom;
}

namespace
{

// Patches whose faces another mesh or patch must match point for point: their points stay.
bool matchedPatch(const Patch& patch)
{
    const std::string_view type = patch.type;
    return type.starts_with("mapped") || type.starts_with("cyclic") ||
           type.starts_with("processor");
}

bool planarThrough(const std::span<const label> face, const std::vector<Vec3>& points,
                   const Vec3& origin, const Vec3& normal)
{
    double size = 0, offPlane = 0;
    for (label v : face)
    {
        size = std::max(size, mag(points[v] - origin));
        offPlane = std::max(offPlane, std::abs(dot(points[v] - origin, normal)));
    }
    return offPlane <= 1e-10 * size;
}

// The surface faces (boundary, faceZones) and the points that must stay: those of matched
// patches, and the rims of faceZones inside the volume (a surface edge with one zone face).
struct Surfaces
{
    Mask face, pinned;
};

Surfaces surfacesOf(const PolyMesh& mesh)
{
    Surfaces s{surfaceFaces(mesh), Mask(mesh.nPoints(), 0)};
    for (const Patch& patch : mesh.patches)
        if (matchedPatch(patch))
            for (label f = patch.start; f < patch.start + patch.size; ++f)
                for (label p : mesh.faces[f]) s.pinned[p] = 1;
    for (const Zone& z : mesh.faceZones)
    {
        std::vector<std::pair<label, label>> edges;
        for (label f : z.labels)
        {
            const auto face = mesh.faces[f];
            for (std::size_t i = 0; i < face.size(); ++i)
            {
                const label a = face[i], b = face[(i + 1) % face.size()];
                edges.emplace_back(std::min(a, b), std::max(a, b));
            }
        }
        std::sort(edges.begin(), edges.end());
        for (std::size_t i = 0; i < edges.size();)
        {
            std::size_t j = i;
            while (j < edges.size() && edges[j] == edges[i]) ++j;
            if (j - i == 1)
            {
                // Plain names, not a structured binding: clang 14 cannot capture one.
                const label a = edges[i].first, b = edges[i].second;
                const bool onBoundary = [&]
                {
                    for (label f : mesh.pointFaces()[a])
                        if (f >= mesh.nInternalFaces()) return true;
                    return false;
                }();
                if (!onBoundary) s.pinned[a] = s.pinned[b] = 1;
            }
            i = j;
        }
    }
    return s;
}

// The freedom of a point on surface faces: the distinct planes of those faces (parallel
// normals through the point are one plane), each face planar and not folded at the point.
PointFreedom freedomOnSurfaces(const PolyMesh& mesh, const Surfaces& surfaces, label p)
{
    const PointFreedom fixed{PointFreedom::fixed, {}};
    std::vector<Vec3> planes;
    for (label f : mesh.pointFaces()[p])
    {
        if (!surfaces.face[f]) continue;
        Vec3 centre, area;
        faceCentreAndArea(mesh.faces[f], mesh.points, centre, area);
        const Vec3 normal = normalised(area);
        const auto [before, after] = neighboursInLoop(mesh.faces[f], p);
        const Vec3& x = mesh.points[p];
        if (!(mag(normal) > 0.5) || !planarThrough(mesh.faces[f], mesh.points, x, normal) ||
            !(dot(cross(mesh.points[after] - x, mesh.points[before] - x), normal) > 0))
            return fixed;
        const bool known = std::any_of(planes.begin(), planes.end(),
                                       [&](const Vec3& n) { return mag(cross(n, normal)) < 1e-9; });
        if (!known) planes.push_back(normal);
        if (planes.size() > 2) return fixed;
    }
    if (planes.empty()) return {PointFreedom::free, {}};
    if (planes.size() == 1) return {PointFreedom::inPlane, planes[0]};
    return {PointFreedom::alongLine, normalised(cross(planes[0], planes[1]))};
}

} // namespace

PointFreedoms pointFreedoms(const PolyMesh& mesh)
{
    const Surfaces surfaces = surfacesOf(mesh);
    // Only the points of surface faces (a few percent of a volume mesh's) have anything to
    // analyse; the others are free. Their freedoms are found in parallel, then set in order.
    Mask onSurface(mesh.nPoints(), 0);
    for (label f = 0; f < mesh.nFaces(); ++f)
        if (surfaces.face[f])
            for (label p : mesh.faces[f]) onSurface[p] = 1;
    std::vector<label> surfacePoints;
    for (label p = 0; p < mesh.nPoints(); ++p)
        if (onSurface[p] || surfaces.pinned[p]) surfacePoints.push_back(p);
    (void)mesh.pointFaces(); // built before the threads read it
    const auto nSurface = static_cast<std::int64_t>(surfacePoints.size());
    std::vector<PointFreedom> found(surfacePoints.size());
#pragma omp parallel for schedule(dynamic, 256) if (pd::worthThreads(nSurface))
    for (std::int64_t i = 0; i < nSurface; ++i)
    {
        const label p = surfacePoints[i];
        found[i] = surfaces.pinned[p] ? PointFreedom{PointFreedom::fixed, {}}
                                      : freedomOnSurfaces(mesh, surfaces, p);
    }
    PointFreedoms freedom(mesh.nPoints());
    for (std::int64_t i = 0; i < nSurface; ++i) freedom.set(surfacePoints[i], found[i]);
    return freedom;
}

} // namespace pd
