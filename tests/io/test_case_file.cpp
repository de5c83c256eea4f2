#include "io/case_file.hpp"
#include <gtest/gtest.h>
TEST(CaseFile, Smoke) { EXPECT_EQ(1, 1); }
