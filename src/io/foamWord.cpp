#include "io/foamWord.hpp"

#include "io/TextCursor.hpp"

namespace pd
{

std::string foamWord(std::string name)
{
    for (char& c : name)
        if (TextCursor::isSpace(c) || TextCursor::isDelimiter(c) || c == '/' || c == '\\') c = '_';
    return name.empty() ? std::string("unnamed") : name;
}

} // namespace pd
