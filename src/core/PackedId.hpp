#pragma once
// Packed ids: a label field that carries an index of one kind, or of a second kind coded below
// NO_INDEX, or a (cell, local face) pair, read and written through these small typed handles
// (in the style of OpenVolumeMesh's) instead of arithmetic repeated by hand in each file.
//   NegativeCode<Tag>  index i of kind Tag coded as -2 - i (<= -2), so the field's values >= 0
//                      stay the first kind and NO_INDEX (-1) still means neither
//   CellFace           local face f (< 8) of cell c as 8 * c + f, sorting by cell, then face
//   OrientedIndex      index i and whether it is reversed: i, or -1 - i when reversed
#include "core/Label.hpp"

namespace pd
{

template <class Tag> struct NegativeCode
{
    label index;
    constexpr label code() const { return -2 - index; }
    static constexpr bool holds(label code) { return code <= -2; }
    static constexpr NegativeCode of(label code) { return {-2 - code}; }
};

struct CellFace
{
    label code;
    static constexpr int maxFaces = 8; // a hex has 6
    static constexpr CellFace of(label cell, int face) { return {maxFaces * cell + face}; }
    constexpr label cell() const { return code / maxFaces; }
    constexpr int face() const { return static_cast<int>(code % maxFaces); }
};

struct OrientedIndex
{
    label code;
    static constexpr OrientedIndex of(label index, bool reversed)
    {
        return {reversed ? -1 - index : index};
    }
    constexpr label index() const { return code >= 0 ? code : -1 - code; }
    constexpr bool reversed() const { return code < 0; }
};

} // namespace pd
