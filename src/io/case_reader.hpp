#pragma once
// The reading side of the case file: the TOML document with the command-line overrides applied,
// its keys with where they are, typed reads and the errors that name file, line and key. What
// each key means is the schema's (io/case_schema.hpp); this knows only TOML.
#include "io/case_file.hpp"
#include "io/case_schema.hpp"

#include <toml++/toml.h>

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace sloshsph {

// One key of the document: its full dotted name, its node (null when absent) and where it is.
struct CaseItem {
  std::string key;
  const toml::node* node = nullptr;
  toml::source_position pos{}; // line 0: not in the file
  explicit operator bool() const { return node != nullptr; }
};

class CaseReader {
 public:
  CaseReader(std::string_view text, std::string source, const std::vector<std::string>& overrides);

  // Every key of the schema, then the cross-key rules (validate); Config::case_file = the source.
  Config read() const;

  const std::string& source() const { return source_; }
  CaseItem item(std::string_view section, std::string_view key) const;
  CaseItem element(const CaseItem& array, std::size_t i) const;

  // ---- typed reads: false when the key is absent; the output is left alone then ----
  bool get(const CaseItem& it, double& out) const;
  bool get(const CaseItem& it, int& out) const;
  bool get(const CaseItem& it, bool& out) const;
  bool get(const CaseItem& it, std::string& out) const;
  bool get(const CaseItem& it, std::vector<double>& out) const;
  bool get(const CaseItem& it, std::vector<std::string>& out) const;

  // ---- errors ----
  [[noreturn]] void fail(const CaseItem& it, const std::string& what) const;
  [[noreturn]] void fail_value(const CaseItem& it, const std::string& value, const std::string& rule) const;
  // A required key is absent: name the table's line, or line 1 when there is no such table.
  [[noreturn]] void fail_missing(std::string_view section, std::string_view key, const std::string& why) const;
  void check(const CaseItem& it, double v, bool ok, const std::string& rule) const;
  void positive(const CaseItem& it, double v) const { check(it, v, v > 0, "must be > 0"); }

 private:
  std::string source_;
  toml::table root_;
  std::map<std::string, std::string> override_of_;  // dotted key -> the override that set it
  std::map<std::string, std::string> override_raw_; // dotted key -> its value text, as given
  std::map<std::string, std::string> created_by_;   // table made by an override -> that override

  std::string at(toml::source_position p) const;
  // "file:line:col: " or "command-line override '...': " for the key (array indices ignored).
  std::string where(const std::string& key, toml::source_position p) const;
  [[noreturn]] void fail_type(const CaseItem& it, std::string_view expected) const;
  [[noreturn]] static void fail_override(const std::string& o, const std::string& what);
  void apply_override(const std::string& o);
  const toml::table* table(std::string_view section) const;
  // Unknown keys, and known sections that are not tables. Reports the first in the file.
  void check_keys() const;
  // Throws the error of validate's first problem whose key is given (or of its last).
  void report(const std::vector<CaseProblem>& problems) const;
};

} // namespace sloshsph
