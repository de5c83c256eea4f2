#pragma once
// The case file's schema: every key once, with its section, the Config member it sets, its type,
// unit, range and the comment case.toml gives it. The reader (the known keys, the plain values and
// their ranges), to_toml and the docs test (docs/case_file.md) all walk this one table; the
// defaults are Config's own (core/config.hpp), or a key's `otherwise` where they follow from other
// keys. Adding a plain key: its field in Config, one line in case_keys() (case_schema.cpp) and its
// row in docs/case_file.md (test Docs.CaseFileListsEveryKeyInItsSection).
#include "core/config.hpp"

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sloshsph {

class CaseReader; // io/case_reader.hpp
struct CaseItem;

// The type column of docs/case_file.md.
enum class KeyType { Float, Integer, Boolean, String, FloatArray, StringArray, TableArray };
std::string_view key_type_name(KeyType t);

// The values a number may take: refused unless ok(v), with "must be <rule>"; ok = nullptr: any.
struct Range {
  bool (*ok)(double) = nullptr;
  std::string_view rule;
};

// When a key must be given, and its default when it need not be and is not.
struct Need {
  bool (*when)(const Config&) = nullptr; // required where this holds (`always`: required)
  std::string_view note;                 // ends the "missing required key" message
  void (*otherwise)(Config&) = nullptr;  // a default that follows from the keys read before
};
bool always(const Config&);

struct CaseKey {
  std::string_view section; // "" = the top level
  std::string_view name;
  KeyType type;
  std::string_view unit;    // as docs/case_file.md's unit column
  std::string_view comment; // what to_toml writes after the value
  // Reads the key, given or not, into the Config; the keys before it in the table are read.
  std::function<void(const CaseReader&, const CaseItem&, Config&)> read = {};
  // The value as TOML text; nullopt: not written.
  std::function<std::optional<std::string>(const Config&)> write = {};
  // case.toml writes the key after this one of its section (the order it always had).
  std::string_view written_after = {};
};

// Every key, in the order of docs/case_file.md: the top level, then the sections.
const std::vector<CaseKey>& case_keys();
const CaseKey& case_key(std::string_view section, std::string_view name);
// The sections in table order, "" (the top level) first, and the names of each one's keys.
const std::vector<std::string_view>& case_sections();
const std::vector<std::string_view>& case_key_names(std::string_view section);

// A rule between keys that the Config breaks, as the reader reports it: "key 'K' = V: rule", or
// "key 'K': rule" without a value. K may name an element, "fill.block_min[1]"; an array key with
// a value names its first element of that value.
struct CaseProblem {
  std::string key, value, rule;
};
// The cross-key rules, after every key is read. Empty: consistent; else the first broken rule,
// reported at the first of its problems whose key the case gives (the last if it gives none).
std::vector<CaseProblem> validate(const Config& c);

} // namespace sloshsph
