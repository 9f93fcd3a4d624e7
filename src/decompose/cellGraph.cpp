#include "decompose/cellGraph.hpp"

namespace pd
{

CellGraph cellGraph(const PolyMesh& mesh)
{
    const label nCells = mesh.nCells(), nInternal = mesh.nInternalFaces();
    CellGraph graph;
    graph.offsets.assign(nCells + 1, 0);
    for (label f = 0; f < nInternal; ++f)
    {
        ++graph.offsets[mesh.owner[f] + 1];
        ++graph.offsets[mesh.neighbour[f] + 1];
    }
    for (label c = 0; c < nCells; ++c) graph.offsets[c + 1] += graph.offsets[c];
    graph.neighbours.resize(graph.offsets.back());
    std::vector<label> cursor(graph.offsets.begin(), graph.offsets.end() - 1);
    for (label f = 0; f < nInternal; ++f)
    {
        graph.neighbours[cursor[mesh.owner[f]]++] = mesh.neighbour[f];
        graph.neighbours[cursor[mesh.neighbour[f]]++] = mesh.owner[f];
    }
    return graph;
}

} // namespace pd
