#pragma once
// foamWord: a name as an OpenFOAM word (patch, zone and region names from the input formats).
#include <string>

namespace pd
{

// OpenFOAM words cannot hold blanks, quotes, braces, semicolons or slashes: each becomes '_';
// an empty name becomes "unnamed".
std::string foamWord(std::string name);

} // namespace pd
