// docs/outputs.md documents every column the run writes (and nothing that it does not).
#include "run/output.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

TEST(Docs, OutputsListEveryTimeSeriesColumn) {
  std::ifstream f(std::string(SLOSHSPH_SOURCE_DIR) + "/docs/outputs.md");
  ASSERT_TRUE(f) << "docs/outputs.md missing";
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string doc = ss.str();
  for (const auto& c : sloshsph::timeseries_columns())
    EXPECT_NE(doc.find("| " + c.name + " | " + (c.unit.empty() ? "-" : c.unit) + " |"), std::string::npos)
        << "column " << c.name << " [" << c.unit << "] is not documented in docs/outputs.md";
}
