#include "io/foamWord.hpp"

#include <gtest/gtest.h>

using namespace pd;

// What OpenFOAM's words cannot hold becomes '_'; a name without characters gets one.
TEST(foamWord, replacesBlanksDelimitersAndSlashes)
{
    EXPECT_EQ(foamWord("inlet"), "inlet");
    EXPECT_EQ(foamWord("left wall"), "left_wall");
    EXPECT_EQ(foamWord("a;b{c}d\"e/f\\g"), "a_b_c_d_e_f_g");
    EXPECT_EQ(foamWord("tab\there"), "tab_here");
    EXPECT_EQ(foamWord(""), "unnamed");
}
