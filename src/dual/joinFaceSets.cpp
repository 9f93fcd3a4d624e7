// joinFaceSets and recordPointOrigins: the stages' face sets as one, and where each dual point
// comes from.   out: (sum of the sets' faces); report.pointOrigins: (dual nPoints)
#include "dual/DualAssembly.hpp"

namespace pd::assembly
{

// Every set's place in the joined one is known up front: copied in parallel, in order, after
// `first` (the simple rings, already in place, with room reserved for the rest).
FaceSet joinFaceSets(FaceSet&& first, const std::vector<FaceSet*>& parts,
                     const std::vector<label>& edgeMidpoint)
{
    FaceSet set = std::move(first);
    std::vector<std::size_t> faceStart(parts.size() + 1, set.backCell.size()),
        valueStart(parts.size() + 1, set.faces.values.size());
    for (std::size_t i = 0; i < parts.size(); ++i)
    {
        faceStart[i + 1] = faceStart[i] + parts[i]->backCell.size();
        valueStart[i + 1] = valueStart[i] + parts[i]->faces.values.size();
    }
    set.faces.offsets.resize(faceStart.back() + 1);
    set.faces.values.resize(valueStart.back());
    set.backCell.resize(faceStart.back());
    set.frontCell.resize(faceStart.back());
    set.patch.resize(faceStart.back());
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t i = 0; i < parts.size(); ++i)
    {
        FaceSet& c = *parts[i];
        const std::size_t f0 = faceStart[i], v0 = valueStart[i];
        for (std::size_t k = 1; k < c.faces.offsets.size(); ++k)
            set.faces.offsets[f0 + k] = static_cast<label>(v0) + c.faces.offsets[k];
        // The edge rings' placeholders become the midpoints allocated since.
        for (std::size_t k = 0; k < c.faces.values.size(); ++k)
        {
            const label v = c.faces.values[k];
            set.faces.values[v0 + k] =
                PendingMidpoint::holds(v) ? edgeMidpoint[PendingMidpoint::of(v).index] : v;
        }
        std::copy(c.backCell.begin(), c.backCell.end(), set.backCell.begin() + f0);
        std::copy(c.frontCell.begin(), c.frontCell.end(), set.frontCell.begin() + f0);
        std::copy(c.patch.begin(), c.patch.end(), set.patch.begin() + f0);
        c = FaceSet{};
    }
    return set;
}

void recordPointOrigins(const DualPoints& points, const std::vector<Edge>& edges, label nCells,
                        label nInternalFaces, label nBoundaryFaces, DualReport& report)
{
    std::vector<DualPointOrigin>& origins = report.pointOrigins;
    origins.assign(points.points.size(),
                   DualPointOrigin{DualPointKind::cellCentre, NO_INDEX, NO_INDEX});
    for (label c = 0; c < nCells; ++c) origins[c] = {DualPointKind::cellCentre, c, NO_INDEX};
    for (label b = 0; b < nBoundaryFaces; ++b)
        origins[points.boundaryFaceBase + b] = {DualPointKind::faceCentre, nInternalFaces + b,
                                                NO_INDEX};
    for (label e = 0; e < static_cast<label>(points.edgeMidpoint.size()); ++e)
        if (points.edgeMidpoint[e] != NO_INDEX)
            origins[points.edgeMidpoint[e]] = {DualPointKind::edgeMidpoint, edges[e].start,
                                               edges[e].end};
    for (label p = 0; p < static_cast<label>(points.keptPoint.size()); ++p)
        if (points.keptPoint[p] != NO_INDEX)
            origins[points.keptPoint[p]] = {DualPointKind::primalPoint, p, NO_INDEX};
    for (label f = 0; f < static_cast<label>(points.faceCentrePoint.size()); ++f)
        if (points.faceCentrePoint[f] != NO_INDEX)
            origins[points.faceCentrePoint[f]] = {DualPointKind::faceCentre, f, NO_INDEX};
}

} // namespace pd::assembly
