#pragma once
// KeyGroups: a short run of items grouped by a key from a small range (a point label), the
// groups in ascending key order and each in the items' order, through a marker table: a bucket
// of a few dozen items on a handful of distinct keys is grouped by sorting only those keys.
// One per thread, reused bucket after bucket (each count touches only its own keys' markers).
//   KeyGroups groups(nKeys);       keys 0 .. nKeys-1
//   groups.count(n, keyOf)         keyOf(i) for items i = 0 .. n-1: the groups, counted
//   groups.size()                  how many distinct keys
//   groups.take(key)               the place (0 .. n-1) of the next item of that key
#include "core/Label.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace pd
{

class KeyGroups
{
  public:
    explicit KeyGroups(label nKeys) : rankOf_(static_cast<std::size_t>(nKeys), NO_INDEX) {}

    template <class KeyOf> void count(label n, KeyOf&& keyOf)
    {
        for (label key : keys_) rankOf_[key] = NO_INDEX;
        keys_.clear();
        for (label i = 0; i < n; ++i)
            if (const label key = keyOf(i); rankOf_[key] == NO_INDEX)
            {
                rankOf_[key] = 0;
                keys_.push_back(key);
            }
        std::sort(keys_.begin(), keys_.end());
        const label nGroups = size();
        start_.assign(static_cast<std::size_t>(nGroups) + 1, 0);
        for (label g = 0; g < nGroups; ++g) rankOf_[keys_[g]] = g;
        for (label i = 0; i < n; ++i) ++start_[rankOf_[keyOf(i)] + 1];
        for (label g = 0; g < nGroups; ++g) start_[g + 1] += start_[g];
    }

    label size() const { return static_cast<label>(keys_.size()); }
    label take(label key) { return start_[rankOf_[key]]++; }

  private:
    std::vector<label> rankOf_; // (nKeys) a key's group in the current run, NO_INDEX if absent
    std::vector<label> keys_;   // the current run's distinct keys, ascending
    std::vector<label> start_;  // (size() + 1) each group's next place
};

} // namespace pd
