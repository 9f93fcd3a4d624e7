#pragma once
// Fixed chunks of an index range, for parallel loops whose result must not depend on the number
// of threads: chunk k of nChunks over n items is [chunkBegin(n, k, nChunks), chunkBegin(n, k + 1,
// nChunks)).
#include "core/Label.hpp"

namespace pd
{

inline label chunkBegin(label n, int k, int nChunks)
{
    return static_cast<label>(static_cast<long>(n) * k / nChunks);
}

} // namespace pd
