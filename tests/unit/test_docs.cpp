// docs/outputs.md documents every column the run writes (and nothing that it does not), as the
// run's own sidecar table does.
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
  // The section's table is the one the run writes (timeseries.columns.md), row for row: a column
  // added to series_table() (src/run/output.cpp) must be documented there, word for word.
  const std::string table = sloshsph::TimeSeriesWriter::markdown_table(sloshsph::timeseries_columns());
  EXPECT_NE(doc.find("## Columns of `timeseries.csv`\n\n" + table), std::string::npos)
      << "docs/outputs.md's column table differs from the run's; it should read:\n"
      << table;
}
