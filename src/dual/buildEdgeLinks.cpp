#include "dual/EdgeLinks.hpp"

#include "core/Profile.hpp"

#include <atomic>

namespace pd
{

EdgeLinks buildEdgeLinks(const PolyMesh& mesh)
{
    PD_PROFILE("edge links");
    const auto& faces = mesh.faces;
    const auto& faceEdges = mesh.faceEdges();
    const label nEdges = static_cast<label>(mesh.edges().size());
    const label nFaces = mesh.nFaces();
    const label nInternal = mesh.nInternalFaces();
    const auto& owner = mesh.owner;
    const auto& neighbour = mesh.neighbour;
    auto bump = [](label& x) { return std::atomic_ref<label>(x).fetch_add(1, std::memory_order_relaxed); };

    EdgeLinks result;
    result.offsets.assign(nEdges + 1, 0);
#pragma omp parallel for schedule(static)
    for (label f = 0; f < nFaces; ++f)
        for (label e : faceEdges[f]) bump(result.offsets[e + 1]);
    for (label e = 0; e < nEdges; ++e) result.offsets[e + 1] += result.offsets[e];
    result.links.resize(result.offsets.back());

    std::vector<label> cursor(result.offsets.begin(), result.offsets.end() - 1);
#pragma omp parallel for schedule(static)
    for (label f = 0; f < nFaces; ++f)
    {
        const auto loop = faces[f];
        const auto fe = faceEdges[f];
        const label back = owner[f];
        const label front = f < nInternal ? neighbour[f] : outsideCode(f - nInternal);
        const std::size_t k = loop.size();
        for (std::size_t i = 0; i < k; ++i)
        {
            // Edges run from the lower point to the higher: the face's side v_i -> v_i+1 runs
            // with its edge when v_i is the lower, and then the walk crosses from back to front.
            const bool along = loop[i] < loop[i + 1 < k ? i + 1 : 0];
            result.links[bump(cursor[fe[i]])] = along ? EdgeLink{back, front} : EdgeLink{front, back};
        }
    }
    return result;
}

} // namespace pd
