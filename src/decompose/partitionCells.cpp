#include "decompose/partitionCells.hpp"

#include "core/Profile.hpp"
#include "decompose/cellGraph.hpp"
#include "mesh/SpatialOrder.hpp"

#include <metis.h>
#include <stdexcept>

namespace pd
{

namespace
{

std::vector<label> mortonPartition(const PolyMesh& mesh, label nProcs)
{
    const std::vector<label> order = mortonOrder(mesh.cellCentres());
    const long nCells = static_cast<long>(order.size());
    std::vector<label> part(order.size());
    for (long k = 0; k < nCells; ++k) part[order[k]] = static_cast<label>(k * nProcs / nCells);
    return part;
}

std::vector<label> metisPartition(const PolyMesh& mesh, label nProcs)
{
    static_assert(sizeof(idx_t) == sizeof(label), "METIS built with 32-bit idx_t expected");
    CellGraph graph = cellGraph(mesh);
    idx_t nVertices = mesh.nCells(), nConstraints = 1, nParts = nProcs, cut = 0;
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_SEED] = 1; // fixed: the same partition on every run
    std::vector<label> part(mesh.nCells());
    const int status = METIS_PartGraphKway(&nVertices, &nConstraints, graph.offsets.data(),
                                           graph.neighbours.data(), nullptr, nullptr, nullptr,
                                           &nParts, nullptr, nullptr, options, &cut, part.data());
    if (status != METIS_OK) throw std::runtime_error("METIS_PartGraphKway failed");
    return part;
}

} // namespace

std::string graphPartitionerName()
{
    return "metis";
}

std::vector<label> partitionCells(const PolyMesh& mesh, label nProcs, PartitionMethod method)
{
    PD_PROFILE("partition cells");
    if (nProcs < 1) throw std::invalid_argument("partitionCells: nProcs < 1");
    if (nProcs == 1 || mesh.nCells() == 0) return std::vector<label>(mesh.nCells(), 0);
    if (method == PartitionMethod::morton) return mortonPartition(mesh, nProcs);
    return metisPartition(mesh, nProcs);
}

} // namespace pd
