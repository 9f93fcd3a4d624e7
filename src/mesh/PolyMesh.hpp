#pragma once
// PolyMesh: the finite-volume solver's view of a mesh, exactly OpenFOAM's polyMesh.
//   points     (nPoints)            coordinates
//   faces      (nFaces) CSR         vertex loops, normal (right-hand rule) from owner to neighbour
//   owner      (nFaces)             cell on the face's back side
//   neighbour  (nInternalFaces)     cell on the front side; internal faces come first
//   patches                         contiguous boundary face ranges after the internal faces
// Everything else (edges, point-cell addressing, geometry) is derived on demand and cached;
// any change to the primary arrays must be followed by clearDerived().
#include "core/CompactList.hpp"
#include "core/Label.hpp"
#include "core/Vec3.hpp"

#include "core/Mask.hpp"
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace pd
{

struct Patch
{
    std::string name;
    std::string type = "patch"; // patch, wall, symmetry, empty, ...
    label start = 0;            // first face
    label size = 0;             // number of faces
    std::vector<std::string> inGroups;
    // Further boundary-file entries, written as they are (e.g. a mappedWall's sampleRegion).
    std::vector<std::pair<std::string, std::string>> entries;
    bool operator==(const Patch&) const = default;
};

// The same patches (names, types, groups, entries) with no faces yet: for a mesh being rebuilt.
inline std::vector<Patch> emptyPatches(const std::vector<Patch>& patches)
{
    std::vector<Patch> out(patches);
    for (Patch& p : out) p.start = p.size = 0;
    return out;
}

struct Zone
{
    std::string name;
    std::vector<label> labels; // cell (cellZone) or face (faceZone) ids
    Mask flipMap;              // faceZones only: one entry per face
    bool operator==(const Zone&) const = default;
};

// An edge as its two point ids, start < end.
struct Edge
{
    label start, end;
    bool operator==(const Edge&) const = default;
    auto operator<=>(const Edge&) const = default;
};

class PolyMesh
{
  public:
    std::vector<Vec3> points;
    labelCompactList faces;
    std::vector<label> owner;
    std::vector<label> neighbour;
    std::vector<Patch> patches;
    std::vector<Zone> cellZones;
    std::vector<Zone> faceZones;

    PolyMesh();
    ~PolyMesh();
    PolyMesh(PolyMesh&&) noexcept;
    PolyMesh& operator=(PolyMesh&&) noexcept;
    PolyMesh(const PolyMesh&) = delete;
    PolyMesh& operator=(const PolyMesh&) = delete;
    // A copy of the mesh itself (the primary arrays, patches and zones), without its caches:
    // copies are rare and explicit.
    PolyMesh copyWithoutCaches() const;

    label nPoints() const { return static_cast<label>(points.size()); }
    label nFaces() const { return faces.size(); }
    label nInternalFaces() const { return static_cast<label>(neighbour.size()); }
    label nBoundaryFaces() const { return nFaces() - nInternalFaces(); }
    label nCells() const;
    bool isInternalFace(label f) const { return f < nInternalFaces(); }
    // Patch index of a boundary face (binary search over the patch starts), NO_INDEX if internal.
    label patchOfFace(label f) const;
    // For each boundary face (f - nInternalFaces) its patch index.
    std::vector<label> boundaryFacePatch() const;

    // Derived addressing (built on first use, cached).
    const std::vector<Edge>& edges() const;     // (nEdges) sorted lexicographically
    const labelCompactList& faceEdges() const;  // (nFaces) edge of (v_i, v_{i+1})
    const labelCompactList& edgeFaces() const;  // (nEdges) faces using the edge
    const labelCompactList& pointEdges() const; // (nPoints) edges at the point
    const labelCompactList& pointFaces() const; // (nPoints) faces using the point
    const labelCompactList& pointCells() const; // (nPoints) cells using the point
    const labelCompactList& cellFaces() const;  // (nCells) faces of the cell
    const labelCompactList& cellPoints() const; // (nCells) points of the cell

    // Derived geometry (OpenFOAM's formulas: primitiveMeshFaceCentresAndAreas and
    // primitiveMeshCellCentresAndVols).
    const std::vector<Vec3>& faceCentres() const;   // (nFaces)
    const std::vector<Vec3>& faceAreas() const;     // (nFaces) area vectors
    const std::vector<Vec3>& cellCentres() const;   // (nCells)
    const std::vector<double>& cellVolumes() const; // (nCells)
    double totalVolume() const;
    // The four above, moved out of the cache (computed first where they are not there): for
    // a caller that changes them as it moves points (and clears the cache after), without a
    // second copy of the biggest arrays.
    struct Geometry
    {
        std::vector<Vec3> faceCentres, faceAreas, cellCentres;
        std::vector<double> cellVolumes;
    };
    Geometry takeGeometry();
    // Puts back geometry taken and kept up to date with the points by the caller (the
    // topology's caches stay: moving points does not change them).
    void restoreGeometry(Geometry geometry);

    // Sets the cellPoints cache from a source that already knows it (a mesh made from element
    // shapes): each row sorted and unique, exactly what cellPoints() would build.
    void primeCellPoints(labelCompactList cellPoints) const;
    // The same for the edges (a builder that sorts the face sides anyway, see buildEdgeLinks).
    void primeEdges(std::vector<Edge> edges) const;
    bool hasEdges() const;

    // Drops every cached derived quantity (call after changing the primary arrays).
    void clearDerived();
    // Drops every cache to lower the peak memory (the dual builder calls it on the primal it
    // was given as const once it has read all it needs). The mesh itself is unchanged, so the
    // const holds for what the mesh is; it does not hold for what the getters handed out:
    // references obtained before the call dangle after it, and the call must not run while
    // another thread uses the mesh.
    void releaseDerived() const;
    // The same for the cellPoints cache alone (rebuilt on demand), with the same caveats: the
    // central points read it once, and the dual's assembly, the run's peak, does not.
    void releaseCellPoints() const;

  private:
    struct Derived;
    // Mutable because the caches are not the mesh: the const getters fill them on first use and
    // releaseDerived() empties them, neither changing a primary array.
    mutable std::unique_ptr<Derived> derived_;
    Derived& derived() const;
};

} // namespace pd
