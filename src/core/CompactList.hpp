#pragma once
// CompactList<T>: a list of variable-length rows stored flat (CSR).
//   offsets: (nRows+1), offsets[0] = 0;  values: (offsets[nRows]).
// Row i is values[offsets[i] .. offsets[i+1]). Built by count-then-fill (see CompactListBuilder).
// Both arrays are RawVectors: resize() leaves new entries unset (every builder writes them all),
// so the big lists are first touched by the (parallel) passes that fill them.
#include "core/Assert.hpp"
#include "core/Label.hpp"
#include "core/RawVector.hpp"

#include <span>
#include <vector>

namespace pd
{

template <class T> class CompactList
{
  public:
    RawVector<label> offsets{0};
    RawVector<T> values;

    CompactList() = default;
    CompactList(RawVector<label> offs, RawVector<T> vals)
        : offsets(std::move(offs)), values(std::move(vals))
    {
        PD_ASSERT(!offsets.empty() && offsets.front() == 0);
        PD_ASSERT(static_cast<std::size_t>(offsets.back()) == values.size());
    }

    label size() const { return static_cast<label>(offsets.size()) - 1; }
    bool empty() const { return size() == 0; }
    label rowSize(label i) const { return offsets[i + 1] - offsets[i]; }

    std::span<const T> operator[](label i) const
    {
        PD_DEBUG_ASSERT(i >= 0 && i < size());
        return {values.data() + offsets[i], static_cast<std::size_t>(offsets[i + 1] - offsets[i])};
    }
    std::span<T> operator[](label i)
    {
        PD_DEBUG_ASSERT(i >= 0 && i < size());
        return {values.data() + offsets[i], static_cast<std::size_t>(offsets[i + 1] - offsets[i])};
    }

    void clear()
    {
        offsets.assign(1, 0);
        values.clear();
    }
    void reserve(label nRows, std::size_t nValues)
    {
        offsets.reserve(nRows + 1);
        values.reserve(nValues);
    }
    // Appends one row (for builders that know each row when they emit it).
    template <class It> void appendRow(It first, It last)
    {
        values.insert(values.end(), first, last);
        offsets.push_back(static_cast<label>(values.size()));
    }
    void appendRow(std::span<const T> row) { appendRow(row.begin(), row.end()); }

    bool operator==(const CompactList&) const = default;
};

// Count-then-fill construction of a CompactList: count(row) for every entry, then
// startFill(), then fill(row, value) for the same entries; rows keep their fill order.
template <class T> class CompactListBuilder
{
  public:
    explicit CompactListBuilder(label nRows) : counts_(nRows + 1, 0) {}
    void count(label row, label n = 1) { counts_[row + 1] += n; }
    void startFill()
    {
        for (std::size_t i = 1; i < counts_.size(); ++i) counts_[i] += counts_[i - 1];
        list_.values.resize(counts_.back());
        list_.offsets.assign(counts_.begin(), counts_.end());
        cursor_.assign(counts_.begin(), counts_.end() - 1);
        counts_.clear();
        counts_.shrink_to_fit();
    }
    void fill(label row, const T& value) { list_.values[cursor_[row]++] = value; }
    CompactList<T> finish()
    {
        cursor_.clear();
        return std::move(list_);
    }

  private:
    std::vector<label> counts_;
    std::vector<label> cursor_;
    CompactList<T> list_;
};

using labelCompactList = CompactList<label>;

} // namespace pd
