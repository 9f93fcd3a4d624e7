// The measurement behind polyDual -decompose's graph partitioner (bench/DECOMPOSE.md): METIS
// k-way, METIS recursive bisection and Scotch on the cell graph of a polyMesh, N parts each;
// prints each one's time, processor faces (cut edges) and largest part. Not part of the build
// (it links Scotch, which polyDual does not); bench/partitioners/run.sh compiles and runs it.
#include "decompose/cellGraph.hpp"
#include "io/foamMesh.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <metis.h>
#include <scotch/scotch.h>
#include <string>
#include <vector>

using namespace pd;

namespace
{

double seconds(const std::function<void()>& run)
{
    const auto start = std::chrono::steady_clock::now();
    run();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void report(const char* name, double time, const CellGraph& graph, const std::vector<label>& part,
            label nParts)
{
    long cut = 0;
    for (label c = 0; c + 1 < static_cast<label>(graph.offsets.size()); ++c)
        for (label k = graph.offsets[c]; k < graph.offsets[c + 1]; ++k)
            cut += part[c] != part[graph.neighbours[k]];
    std::vector<long> sizes(nParts, 0);
    for (label p : part) ++sizes[p];
    const double average = static_cast<double>(part.size()) / nParts;
    std::printf("%-16s %8.3f s  processor faces %8ld  largest part %+.2f %%\n", name, time, cut / 2,
                100.0 * (*std::max_element(sizes.begin(), sizes.end()) / average - 1));
}

std::vector<label> metis(const CellGraph& graph, label nParts, bool recursive)
{
    idx_t n = static_cast<idx_t>(graph.offsets.size()) - 1, ncon = 1, parts = nParts, cut = 0;
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_SEED] = 1;
    std::vector<label> part(n);
    auto* xadj = const_cast<idx_t*>(graph.offsets.data());
    auto* adj = const_cast<idx_t*>(graph.neighbours.data());
    (recursive ? METIS_PartGraphRecursive
               : METIS_PartGraphKway)(&n, &ncon, xadj, adj, nullptr, nullptr, nullptr, &parts,
                                      nullptr, nullptr, options, &cut, part.data());
    return part;
}

std::vector<label> scotch(const CellGraph& graph, label nParts)
{
    const SCOTCH_Num n = static_cast<SCOTCH_Num>(graph.offsets.size()) - 1;
    std::vector<SCOTCH_Num> verts(graph.offsets.begin(), graph.offsets.end());
    std::vector<SCOTCH_Num> edges(graph.neighbours.begin(), graph.neighbours.end());
    SCOTCH_Graph g;
    SCOTCH_graphInit(&g);
    SCOTCH_graphBuild(&g, 0, n, verts.data(), nullptr, nullptr, nullptr,
                      static_cast<SCOTCH_Num>(edges.size()), edges.data(), nullptr);
    SCOTCH_Strat strat;
    SCOTCH_stratInit(&strat);
    SCOTCH_stratGraphMapBuild(&strat, SCOTCH_STRATDEFAULT, nParts, 0.01);
    std::vector<SCOTCH_Num> part(n);
    SCOTCH_graphPart(&g, nParts, &strat, part.data());
    SCOTCH_stratExit(&strat);
    SCOTCH_graphExit(&g);
    return {part.begin(), part.end()};
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 3)
    {
        std::fprintf(stderr, "usage: comparePartitioners CASE N\n");
        return 2;
    }
    const PolyMesh mesh = readFoamMesh(argv[1]);
    const label nParts = std::atoi(argv[2]);
    CellGraph graph;
    const double graphTime = seconds([&] { graph = cellGraph(mesh); });
    std::printf("%d cells, %d internal faces, %d parts; cell graph %.3f s\n", mesh.nCells(),
                mesh.nInternalFaces(), nParts, graphTime);
    std::vector<label> part;
    double t = seconds([&] { part = metis(graph, nParts, false); });
    report("metis kway", t, graph, part, nParts);
    t = seconds([&] { part = metis(graph, nParts, true); });
    report("metis recursive", t, graph, part, nParts);
    t = seconds([&] { part = scotch(graph, nParts); });
    report("scotch", t, graph, part, nParts);
}
