#include "check/checks.hpp"

#include "core/Mask.hpp"
#include <algorithm>

namespace pd::check
{

namespace
{

// Faces around `point` of a closed patch fall into one fan when they are connected through
// the patch edges at the point (PrimitivePatch::checkPointManifold).
bool isPointManifold(label point, const std::vector<label>& facesAtPoint, const PolyMesh& mesh)
{
    if (facesAtPoint.size() <= 1) return true;
    // The two edge neighbours of `point` in each face; faces sharing one are connected.
    std::vector<std::array<label, 2>> ends(facesAtPoint.size());
    for (std::size_t i = 0; i < facesAtPoint.size(); ++i)
    {
        const auto face = mesh.faces[facesAtPoint[i]];
        const std::size_t n = face.size();
        const std::size_t k =
            static_cast<std::size_t>(std::find(face.begin(), face.end(), point) - face.begin());
        ends[i] = {face[(k + 1) % n], face[(k + n - 1) % n]};
    }
    Mask reached(facesAtPoint.size(), 0);
    std::vector<std::size_t> stack{0};
    reached[0] = 1;
    std::size_t nReached = 1;
    while (!stack.empty())
    {
        const std::size_t i = stack.back();
        stack.pop_back();
        for (std::size_t j = 0; j < facesAtPoint.size(); ++j)
        {
            if (reached[j]) continue;
            bool touching = false;
            for (label a : ends[i])
                for (label b : ends[j]) touching = touching || a == b;
            if (touching)
            {
                reached[j] = 1;
                ++nReached;
                stack.push_back(j);
            }
        }
    }
    return nReached == facesAtPoint.size();
}

} // namespace

std::vector<PatchTopology> checkPatchTopology(const PolyMesh& mesh)
{
    std::vector<PatchTopology> result;
    std::vector<label> patchPoints;
    std::vector<Edge> sides;
    for (const Patch& patch : mesh.patches)
    {
        PatchTopology t;
        t.name = patch.name;
        t.nFaces = patch.size;
        patchPoints.clear();
        sides.clear();
        for (label f = patch.start; f < patch.start + patch.size; ++f)
        {
            const auto face = mesh.faces[f];
            for (std::size_t i = 0; i < face.size(); ++i)
            {
                patchPoints.push_back(face[i]);
                const label a = face[i], b = face[(i + 1) % face.size()];
                sides.push_back({std::min(a, b), std::max(a, b)});
            }
        }
        std::sort(patchPoints.begin(), patchPoints.end());
        patchPoints.erase(std::unique(patchPoints.begin(), patchPoints.end()), patchPoints.end());
        t.nPoints = static_cast<label>(patchPoints.size());
        if (!patchPoints.empty())
        {
            t.boundMin = t.boundMax = mesh.points[patchPoints[0]];
            for (label p : patchPoints)
                for (int k = 0; k < 3; ++k)
                {
                    t.boundMin[k] = std::min(t.boundMin[k], mesh.points[p][k]);
                    t.boundMax[k] = std::max(t.boundMax[k], mesh.points[p][k]);
                }
        }
        // PrimitivePatch::surfaceType: ILLEGAL if an edge has > 2 faces, OPEN if some has 1.
        std::sort(sides.begin(), sides.end());
        bool open = false, illegal = false;
        for (std::size_t i = 0; i < sides.size();)
        {
            std::size_t j = i;
            while (j < sides.size() && sides[j] == sides[i]) ++j;
            open = open || j - i == 1;
            illegal = illegal || j - i > 2;
            i = j;
        }
        if (patch.size == 0)
            t.topology = "ok (empty)";
        else if (illegal)
            t.topology = "multiply connected (shared edge)";
        else if (open)
            t.topology = "ok (non-closed singly connected)";
        else
        {
            bool manifold = true;
            std::vector<label> facesAtPoint;
            for (label p : patchPoints)
            {
                facesAtPoint.clear();
                for (label f : mesh.pointFaces()[p])
                    if (f >= patch.start && f < patch.start + patch.size) facesAtPoint.push_back(f);
                if (!isPointManifold(p, facesAtPoint, mesh))
                {
                    manifold = false;
                    break;
                }
            }
            t.topology =
                manifold ? "ok (closed singly connected)" : "multiply connected (shared point)";
        }
        result.push_back(std::move(t));
    }
    return result;
}

} // namespace pd::check
