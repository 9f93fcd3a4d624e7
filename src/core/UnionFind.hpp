#pragma once
// UnionFind: disjoint sets of 0..n-1 with path halving; unite(a, b) hangs a's set under b's
// root, so a set's representative is deterministic for a given sequence of unions.
#include "core/Label.hpp"

#include <numeric>
#include <vector>

namespace pd
{

class UnionFind
{
  public:
    explicit UnionFind(std::size_t n) : parent_(n) { reset(); }
    void reset() { std::iota(parent_.begin(), parent_.end(), label{0}); }
    label find(label x)
    {
        while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
        return x;
    }
    void unite(label a, label b) { parent_[find(a)] = find(b); }

  private:
    std::vector<label> parent_;
};

} // namespace pd
