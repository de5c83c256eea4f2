#pragma once
// The TOML case file: reading (with command-line overrides and validation) and writing the
// effective parameters back. The layout, every key with its unit, default and range, is in
// docs/case_file.md; the keys themselves are one table, io/case_schema.hpp.
#include "core/config.hpp"

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sloshsph {

// Any problem with a case: unreadable file, TOML syntax, unknown key, missing required key, wrong
// type, value out of range, inconsistent case, bad command-line override. what() is one line of
// the form "<file>:<line>:<column>: key '<section.key>': <problem>", or
// "command-line override '<text>': key '<section.key>': <problem>" when an override is at fault.
struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads the TOML case file `path`, applies the command-line overrides ("section.key=value" or
// "key=value" for the top-level keys; the value is read as a TOML value, and taken as a plain
// string when it is not one, so fluid.preset=water works), validates and returns the Config.
// Config::case_file is set to `path`; a relative motion.file is resolved against the case file's
// folder and stored as an absolute path.
Config load_case(const std::string& path, const std::vector<std::string>& overrides = {});

// Same, from the text of a case. `source_name` names it in messages, provides the default case
// name (its stem), the folder motion.file is relative to, and Config::case_file.
Config parse_case(std::string_view toml_text, const std::string& source_name,
                  const std::vector<std::string>& overrides = {});

// The effective parameters as a TOML case file: every key, defaults included, with its unit in a
// comment; end_time is written (never end_periods). load_case/parse_case read it back into an
// equal Config (all fields but case_file).
std::string to_toml(const Config& cfg);

// `s` as a TOML basic string, quotes included: what an override "key=" + toml_string(s) needs
// for the key to read back as `s` whatever it holds (quotes, backslashes, newlines).
std::string toml_string(std::string_view s);

// load_case refuses larger files (and any file that is not a regular file: a FIFO, /dev/zero).
constexpr std::size_t max_case_file_bytes = std::size_t(4) << 20;

} // namespace sloshsph
