#include "check/checks.hpp"

#include "core/Mask.hpp"
#include <algorithm>

namespace pd::check
{

namespace
{

// The shared vertices of `face` as one contiguous cyclic run, in face order; empty when they
// are not contiguous.
std::vector<label> sharedRun(std::span<const label> face, std::span<const label> other)
{
    const std::size_t n = face.size();
    Mask shared(n);
    std::size_t nShared = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        shared[i] = std::find(other.begin(), other.end(), face[i]) != other.end();
        nShared += shared[i];
    }
    // Start of the run: a shared vertex whose predecessor is not shared.
    std::size_t start = n;
    for (std::size_t i = 0; i < n; ++i)
        if (shared[i] && !shared[(i + n - 1) % n])
        {
            start = i;
            break;
        }
    if (start == n) return {};
    std::vector<label> run;
    for (std::size_t k = 0; k < n && shared[(start + k) % n]; ++k)
        run.push_back(face[(start + k) % n]);
    if (run.size() != nShared) return {};
    return run;
}

} // namespace

FaceFacesReport checkFaceFaces(const PolyMesh& mesh)
{
    FaceFacesReport r;
    const labelCompactList& pointFaces = mesh.pointFaces();
    std::vector<std::pair<label, label>> common; // (other face, shared points)
    std::vector<label> bad;
    for (label f = 0; f < mesh.nFaces(); ++f)
    {
        const auto face = mesh.faces[f];
        common.clear();
        for (label p : face)
            for (label g : pointFaces[p])
                if (g > f) common.push_back({g, 1});
        std::sort(common.begin(), common.end());
        std::vector<std::pair<label, label>> counted;
        for (const auto& [g, one] : common)
        {
            if (!counted.empty() && counted.back().first == g)
                ++counted.back().second;
            else
                counted.push_back({g, one});
        }
        bool duplicate = false, disordered = false;
        for (const auto& [g, nCommon] : counted)
        {
            const auto other = mesh.faces[g];
            const label nf = static_cast<label>(face.size()), ng = static_cast<label>(other.size());
            if (nCommon == nf || nCommon == ng)
            {
                if (nf != ng)
                    duplicate = true;
                else
                    ++r.nBaffleFaces;
                bad.push_back(f);
                bad.push_back(g);
            }
            else if (nCommon >= 2)
            {
                const std::vector<label> a = sharedRun(face, other);
                std::vector<label> b = sharedRun(other, face);
                bool ok = !a.empty() && a.size() == b.size();
                if (ok && a != b)
                {
                    std::reverse(b.begin(), b.end());
                    ok = a == b;
                }
                if (!ok)
                {
                    disordered = true;
                    bad.push_back(f);
                    bad.push_back(g);
                }
            }
        }
        r.nDuplicate += duplicate;
        r.nNonConsecutive += disordered;
    }
    std::sort(bad.begin(), bad.end());
    bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
    r.faces = std::move(bad);
    return r;
}

} // namespace pd::check
