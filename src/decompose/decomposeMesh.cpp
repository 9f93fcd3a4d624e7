#include "decompose/decomposeMesh.hpp"
#include "core/PackedId.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace pd
{

MeshDecomposition::MeshDecomposition(const PolyMesh& mesh, std::vector<label> cellProc,
                                     label nProcs)
    : mesh_(mesh), nProcs_(nProcs), cellProc_(std::move(cellProc))
{
    const label nCells = mesh.nCells();
    if (static_cast<label>(cellProc_.size()) != nCells)
        throw std::invalid_argument("MeshDecomposition: one processor per cell expected");
    std::vector<label> counts(nProcs, 0);
    localCell_.resize(nCells);
    for (label c = 0; c < nCells; ++c)
    {
        const label p = cellProc_[c];
        if (p < 0 || p >= nProcs) throw std::invalid_argument("MeshDecomposition: bad processor");
        localCell_[c] = counts[p]++;
    }
    // Each face in the row of its owner's processor, and of its neighbour's when that differs.
    CompactListBuilder<label> builder(nProcs);
    const label nInternal = mesh.nInternalFaces();
    auto visit = [&](auto&& add)
    {
        for (label f = 0; f < mesh.nFaces(); ++f)
        {
            const label po = cellProc_[mesh.owner[f]];
            add(po, f);
            if (f < nInternal && cellProc_[mesh.neighbour[f]] != po)
                add(cellProc_[mesh.neighbour[f]], f);
        }
    };
    visit([&](label p, label) { builder.count(p); });
    builder.startFill();
    visit([&](label p, label f) { builder.fill(p, f); });
    procFaces_ = builder.finish();
    for (label f = 0; f < nInternal; ++f)
        processorFaces_ += cellProc_[mesh.owner[f]] != cellProc_[mesh.neighbour[f]];
}

std::vector<label> MeshDecomposition::processorCells() const
{
    std::vector<label> counts(nProcs_, 0);
    for (label p : cellProc_) ++counts[p];
    return counts;
}

namespace
{

// The processor patches' faces of p: (neighbour processor, face), by neighbour, then face.
std::vector<std::pair<label, label>> interProcessorFaces(const PolyMesh& mesh,
                                                         const std::vector<label>& cellProc,
                                                         std::span<const label> faces, label p)
{
    std::vector<std::pair<label, label>> out;
    for (label f : faces)
    {
        if (f >= mesh.nInternalFaces()) continue;
        const label po = cellProc[mesh.owner[f]], pn = cellProc[mesh.neighbour[f]];
        if (po != pn) out.emplace_back(po == p ? pn : po, f);
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    return out;
}

Patch processorPatch(label p, label q, label start, label size)
{
    Patch patch;
    patch.name = fmt::format("procBoundary{}to{}", p, q);
    patch.type = "processor";
    patch.start = start;
    patch.size = size;
    patch.inGroups = {"processor"};
    patch.entries = {{"matchTolerance", "0.0001"},
                     {"transform", "unknown"},
                     {"myProcNo", std::to_string(p)},
                     {"neighbProcNo", std::to_string(q)}};
    return patch;
}

// The zones of the whole mesh restricted to one processor (every zone kept, empty ones too).
void decomposeZones(const PolyMesh& mesh, const std::vector<label>& cellProc,
                    const std::vector<label>& localCell, label p, ProcessorMesh& out)
{
    for (const Zone& zone : mesh.cellZones)
    {
        Zone local{zone.name, {}, {}};
        for (label c : zone.labels)
            if (cellProc[c] == p) local.labels.push_back(localCell[c]);
        out.mesh.cellZones.push_back(std::move(local));
    }
    if (mesh.faceZones.empty()) return;
    // Local face i and whether it is reversed (OrientedIndex codes); labelMax where p does not
    // hold it.
    std::vector<label> localFace(mesh.nFaces(), labelMax);
    for (std::size_t i = 0; i < out.faceProcAddressing.size(); ++i)
    {
        const label a = out.faceProcAddressing[i];
        localFace[std::abs(a) - 1] = OrientedIndex::of(static_cast<label>(i), a < 0).code;
    }
    for (const Zone& zone : mesh.faceZones)
    {
        Zone local{zone.name, {}, {}};
        for (std::size_t i = 0; i < zone.labels.size(); ++i)
        {
            const label l = localFace[zone.labels[i]];
            if (l == labelMax) continue;
            const bool flip = i < zone.flipMap.size() && zone.flipMap[i];
            const OrientedIndex face{l};
            local.labels.push_back(face.index());
            local.flipMap.push_back(face.reversed() ? !flip : flip);
        }
        out.mesh.faceZones.push_back(std::move(local));
    }
}

} // namespace

ProcessorMesh MeshDecomposition::processor(label p) const
{
    const PolyMesh& mesh = mesh_;
    const label nInternal = mesh.nInternalFaces();
    const std::span<const label> faces = procFaces_[p];
    ProcessorMesh out;
    PolyMesh& local = out.mesh;
    for (label c = 0; c < mesh.nCells(); ++c)
        if (cellProc_[c] == p) out.cellProcAddressing.push_back(c);

    std::vector<label> localPoint(mesh.nPoints(), NO_INDEX);
    auto addFace = [&](label f, bool reversed, label ownerCell)
    {
        const auto v = mesh.faces[f];
        for (label point : v) localPoint[point] = 0;
        local.faces.values.insert(local.faces.values.end(), v.begin(), v.end());
        // The same first point, the other sense (OpenFOAM's face::reverseFace).
        if (reversed)
            std::reverse(local.faces.values.end() - (v.size() - 1), local.faces.values.end());
        local.faces.offsets.push_back(static_cast<label>(local.faces.values.size()));
        local.owner.push_back(ownerCell);
        out.faceProcAddressing.push_back(reversed ? -(f + 1) : f + 1);
    };
    for (label f : faces)
        if (f < nInternal && cellProc_[mesh.owner[f]] == p && cellProc_[mesh.neighbour[f]] == p)
        {
            addFace(f, false, localCell_[mesh.owner[f]]);
            local.neighbour.push_back(localCell_[mesh.neighbour[f]]);
        }
    local.patches = emptyPatches(mesh.patches);
    for (std::size_t i = 0; i < mesh.patches.size(); ++i)
    {
        Patch& patch = local.patches[i];
        patch.start = local.nFaces();
        const Patch& whole = mesh.patches[i];
        const auto first = std::lower_bound(faces.begin(), faces.end(), whole.start);
        for (auto it = first; it != faces.end() && *it < whole.start + whole.size; ++it)
            addFace(*it, false, localCell_[mesh.owner[*it]]);
        patch.size = local.nFaces() - patch.start;
        out.boundaryProcAddressing.push_back(static_cast<label>(i));
    }
    const auto shared = interProcessorFaces(mesh, cellProc_, faces, p);
    for (std::size_t i = 0; i < shared.size();)
    {
        const label q = shared[i].first, start = local.nFaces();
        for (; i < shared.size() && shared[i].first == q; ++i)
        {
            const label f = shared[i].second;
            const bool owned = cellProc_[mesh.owner[f]] == p;
            addFace(f, !owned, localCell_[owned ? mesh.owner[f] : mesh.neighbour[f]]);
        }
        local.patches.push_back(processorPatch(p, q, start, local.nFaces() - start));
        out.boundaryProcAddressing.push_back(NO_INDEX);
    }

    for (label point = 0; point < mesh.nPoints(); ++point)
        if (localPoint[point] == 0)
        {
            localPoint[point] = static_cast<label>(out.pointProcAddressing.size());
            out.pointProcAddressing.push_back(point);
            local.points.push_back(mesh.points[point]);
        }
    for (label& v : local.faces.values) v = localPoint[v];
    decomposeZones(mesh, cellProc_, localCell_, p, out);
    return out;
}

} // namespace pd
