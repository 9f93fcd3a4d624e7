#pragma once
// Mask: one on/off flag per item, (n) bytes, 0 or 1. Bytes rather than vector<bool>'s packed
// bits: parallel chunks set neighbouring flags without a data race, and a flag is one load.
#include <cstdint>
#include <vector>

namespace pd
{

using Mask = std::vector<std::uint8_t>;

} // namespace pd
