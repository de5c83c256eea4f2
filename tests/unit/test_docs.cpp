// docs/outputs.md documents every column the run writes (and nothing that it does not), as the
// run's own sidecar table does; docs/case_file.md every case key, as the reader's table has it.
#include "io/case_schema.hpp"
#include "run/output.hpp"
#include "../support/read_text.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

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

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(' ');
  return b == std::string::npos ? "" : s.substr(b, s.find_last_not_of(' ') - b + 1);
}

// The first three columns of a key row, as docs/case_file.md writes them: "| `key` | type | unit |".
std::string row(std::string_view key, std::string_view type, std::string_view unit) {
  return "| `" + std::string(key) + "` | " + std::string(type) + " | " + std::string(unit) +
         (unit.empty() ? "|" : " |");
}

} // namespace

TEST(Docs, CaseFileListsEveryKeyInItsSection) {
  const std::string doc = sloshsph::test_support::read_text(std::string(SLOSHSPH_SOURCE_DIR) + "/docs/case_file.md");
  ASSERT_FALSE(doc.empty()) << "docs/case_file.md missing";
  // The key tables of "## Keys": one per "### Top level" or "### `[section]`" heading, whose header
  // is "| key | type | unit | default | range / meaning |"; "section: | `key` | type | unit |".
  std::vector<std::string> documented;
  std::map<std::string, std::string> default_of; // "section.key" -> its default column
  std::string section;
  bool in_keys = false, in_table = false;
  std::istringstream lines(doc);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("## ", 0) == 0) in_keys = line == "## Keys";
    if (!in_keys) continue;
    if (line.rfind("### ", 0) == 0) {
      const auto b = line.find("`["), e = line.find("]`");
      section = b != std::string::npos && e != std::string::npos ? line.substr(b + 2, e - b - 2) : "";
      in_table = false;
    } else if (line == "| key | type | unit | default | range / meaning |") {
      in_table = true;
    } else if (line.rfind("|", 0) != 0) {
      in_table = false;
    } else if (in_table && line.rfind("|---", 0) != 0) {
      std::vector<std::string> cells;
      for (std::size_t b = 1, e; cells.size() < 4 && (e = line.find('|', b)) != std::string::npos; b = e + 1)
        cells.push_back(trim(line.substr(b, e - b)));
      ASSERT_EQ(cells.size(), 4u) << line;
      ASSERT_TRUE(cells[0].size() > 2 && cells[0].front() == '`' && cells[0].back() == '`') << line;
      const std::string key = cells[0].substr(1, cells[0].size() - 2);
      documented.push_back(section + ": " + row(key, cells[1], cells[2]));
      default_of[section + "." + key] = cells[3];
    }
  }
  // Every key of the reader's table (src/io/case_schema.cpp), in its order, with its type and unit.
  std::vector<std::string> schema;
  for (const sloshsph::CaseKey& k : sloshsph::case_keys())
    schema.push_back(std::string(k.section) + ": " + row(k.name, sloshsph::key_type_name(k.type), k.unit));
  const std::set<std::string> in_doc(documented.begin(), documented.end()), in_schema(schema.begin(), schema.end());
  for (const std::string& r : schema)
    EXPECT_TRUE(in_doc.count(r)) << "docs/case_file.md lacks, or has with another type or unit, the key row\n  " << r;
  for (const std::string& r : documented)
    EXPECT_TRUE(in_schema.count(r)) << "docs/case_file.md documents a key the case file does not have:\n  " << r;
  EXPECT_EQ(documented, schema) << "docs/case_file.md lists the keys of a section in another order than the schema";

  // Where the default column starts with a number or true/false, it is Config's default, as
  // to_toml writes it ("**required**", "from the preset" and the like are not checked).
  const sloshsph::Config defaults;
  for (const sloshsph::CaseKey& k : sloshsph::case_keys()) {
    const std::string cell = default_of[std::string(k.section) + "." + std::string(k.name)];
    const std::optional<std::string> written = k.write(defaults);
    if (!written) continue;
    if (k.type == sloshsph::KeyType::Float || k.type == sloshsph::KeyType::Integer) {
      char* end = nullptr;
      const double documented_value = std::strtod(cell.c_str(), &end);
      if (end != cell.c_str()) {
        EXPECT_EQ(documented_value, std::strtod(written->c_str(), nullptr))
            << k.section << "." << k.name << ": docs/case_file.md gives the default " << cell;
      }
    } else if (k.type == sloshsph::KeyType::Boolean && (cell == "true" || cell == "false")) {
      EXPECT_EQ(cell, *written) << k.section << "." << k.name << ": docs/case_file.md gives the default " << cell;
    }
  }
}
