#include "mesh/orderFaces.hpp"

#include "core/Assert.hpp"
#include "core/Threads.hpp"

#include <algorithm>
#include <numeric>

namespace pd
{

PolyMesh orderFaces(std::vector<Vec3> points, FaceSet&& set, std::vector<Patch> patches)
{
    const label nFaces = set.faces.size();
    PD_ASSERT(static_cast<label>(set.backCell.size()) == nFaces);
    PD_ASSERT(static_cast<label>(set.frontCell.size()) == nFaces);

    // Orient internal faces from the lower cell to the higher (faces are independent).
    label nInternal = 0;
    label nCells = 0;
#pragma omp parallel for schedule(static) reduction(+ : nInternal) reduction(max : nCells) if (pd::worthThreads(nFaces))
    for (label f = 0; f < nFaces; ++f)
    {
        nCells = std::max({nCells, set.backCell[f] + 1, set.frontCell[f] + 1});
        if (set.frontCell[f] == NO_INDEX) continue;
        ++nInternal;
        if (set.frontCell[f] < set.backCell[f])
        {
            std::swap(set.frontCell[f], set.backCell[f]);
            auto loop = set.faces[f];
            std::reverse(loop.begin() + 1, loop.end()); // keep the first vertex first
        }
    }

    // New position of every face: internal faces by (owner, neighbour) via a counting sort on
    // the owner and a small stable sort per owner; boundary faces by patch, stable.
    std::vector<label> order(nFaces);
    {
        std::vector<label> ownerStart(nCells + 1, 0);
        for (label f = 0; f < nFaces; ++f)
            if (set.frontCell[f] != NO_INDEX) ++ownerStart[set.backCell[f] + 1];
        for (label c = 0; c < nCells; ++c) ownerStart[c + 1] += ownerStart[c];
        {
            std::vector<label> cursor(ownerStart.begin(), ownerStart.end() - 1);
            for (label f = 0; f < nFaces; ++f)
                if (set.frontCell[f] != NO_INDEX) order[cursor[set.backCell[f]]++] = f;
        }
        // Rows hold a handful of faces (and usually arrive sorted, as from the dual builder):
        // an insertion sort is stable and allocation-free where std::stable_sort would take a
        // temporary buffer per row.
        const auto* front = set.frontCell.data();
#pragma omp parallel for schedule(static, 4096) if (pd::worthThreads(nCells))
        for (label c = 0; c < nCells; ++c)
        {
            label* first = order.data() + ownerStart[c];
            label* last = order.data() + ownerStart[c + 1];
            if (last - first > 32)
            {
                std::stable_sort(first, last,
                                 [front](label a, label b) { return front[a] < front[b]; });
                continue;
            }
            for (label* i = first + 1; i < last; ++i)
            {
                const label f = *i;
                const label key = front[f];
                label* j = i;
                for (; j > first && front[j[-1]] > key; --j) *j = j[-1];
                *j = f;
            }
        }

        const label nPatches = static_cast<label>(patches.size());
        std::vector<label> patchStart(nPatches + 1, 0);
        for (label f = 0; f < nFaces; ++f)
            if (set.frontCell[f] == NO_INDEX)
            {
                PD_ASSERT(set.patch[f] >= 0 && set.patch[f] < nPatches);
                ++patchStart[set.patch[f] + 1];
            }
        for (label p = 0; p < nPatches; ++p) patchStart[p + 1] += patchStart[p];
        std::vector<label> patchCursor(patchStart.begin(), patchStart.end() - 1);
        for (label f = 0; f < nFaces; ++f)
            if (set.frontCell[f] == NO_INDEX) order[nInternal + patchCursor[set.patch[f]]++] = f;
        for (label p = 0; p < nPatches; ++p)
        {
            patches[p].start = nInternal + patchStart[p];
            patches[p].size = patchStart[p + 1] - patchStart[p];
        }
    }
    std::vector<label>().swap(set.patch);

    PolyMesh mesh;
    mesh.points = std::move(points);
    // The dual builder emits its internal faces in order already (edge by edge, edges sorted
    // by their points): then only the boundary faces move, and the loops are not copied.
    bool internalInPlace = true;
#pragma omp parallel for schedule(static) reduction(&& : internalInPlace) if (pd::worthThreads(nInternal))
    for (label i = 0; i < nInternal; ++i) internalInPlace = internalInPlace && order[i] == i;
    if (internalInPlace)
    {
        const label firstValue = set.faces.offsets[nInternal];
        const RawVector<label> tail(set.faces.values.begin() + firstValue, set.faces.values.end());
        const RawVector<label> tailOffsets(set.faces.offsets.begin() + nInternal,
                                           set.faces.offsets.end());
        const std::vector<label> tailOwner(set.backCell.begin() + nInternal, set.backCell.end());
        label at = firstValue;
        for (label i = nInternal; i < nFaces; ++i)
        {
            const label f = order[i] - nInternal;
            for (label k = tailOffsets[f]; k < tailOffsets[f + 1]; ++k)
                set.faces.values[at++] = tail[k - firstValue];
            set.faces.offsets[i + 1] = at;
            set.backCell[i] = tailOwner[f];
        }
        mesh.faces = std::move(set.faces);
        mesh.owner = std::move(set.backCell);
        mesh.neighbour = std::move(set.frontCell);
        mesh.neighbour.resize(nInternal);
        mesh.patches = std::move(patches);
        set = FaceSet{};
        return mesh;
    }
    mesh.faces.offsets.resize(nFaces + 1);
    mesh.faces.offsets[0] = 0;
    for (label i = 0; i < nFaces; ++i)
        mesh.faces.offsets[i + 1] = mesh.faces.offsets[i] + set.faces.rowSize(order[i]);
    mesh.faces.values.resize(mesh.faces.offsets.back());
    // Faces first, then the unordered loops are dropped before owner and neighbour are made,
    // so the peak holds one copy of the loops, not two plus the cell lists.
#pragma omp parallel for schedule(static) if (pd::worthThreads(nFaces))
    for (label i = 0; i < nFaces; ++i)
    {
        const auto loop = set.faces[order[i]];
        std::copy(loop.begin(), loop.end(), mesh.faces.values.begin() + mesh.faces.offsets[i]);
    }
    set.faces = labelCompactList{};
    mesh.owner.resize(nFaces);
    mesh.neighbour.resize(nInternal);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nFaces))
    for (label i = 0; i < nFaces; ++i)
    {
        const label f = order[i];
        mesh.owner[i] = set.backCell[f];
        if (i < nInternal) mesh.neighbour[i] = set.frontCell[f];
    }
    mesh.patches = std::move(patches);
    set = FaceSet{};
    return mesh;
}

} // namespace pd
