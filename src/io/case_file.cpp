// The TOML case file (docs/case_file.md): read (io/case_reader.hpp, by the table of
// io/case_schema.hpp) and written back from the same table.
#include "io/case_file.hpp"

#include "core/printable.hpp"
#include "io/case_reader.hpp"
#include "io/case_schema.hpp"
#include "io/toml_text.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace sloshsph {
namespace {

namespace fs = std::filesystem;

class Writer {
 public:
  // A name or path in a comment must not end the line (a newline) or leave the document invalid.
  void comment(std::string_view text) { os_ << "# " << printable(text) << '\n'; }
  void section(std::string_view name) { os_ << "\n[" << name << "]\n"; }
  void kv(std::string_view key, const std::string& value, std::string_view note = {}) {
    std::string line = std::string(key) + " = " + value;
    if (!note.empty()) {
      if (line.size() < 32) line.resize(32, ' ');
      line += " # " + std::string(note);
    }
    os_ << line << '\n';
  }
  // The key, then those written after it (CaseKey::written_after).
  void key(const CaseKey& k, const std::vector<const CaseKey*>& section, const Config& c) {
    if (const std::optional<std::string> v = k.write(c)) kv(k.name, *v, k.comment);
    for (const CaseKey* next : section)
      if (next->written_after == k.name) key(*next, section, c);
  }
  std::string str() const { return os_.str(); }
  void raw(const std::string& text) { os_ << text; }

 private:
  std::ostringstream os_;
};

} // namespace

Config parse_case(std::string_view toml_text, const std::string& source_name,
                  const std::vector<std::string>& overrides) {
  return CaseReader(toml_text, source_name, overrides).read();
}

Config load_case(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string shown = printable(path);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) throw CaseError(shown + ": is a folder, not a case file");
  // Only regular files: /dev/zero never ends, and opening a FIFO waits for a writer forever.
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw CaseError(shown + ": is not a regular file (a device, a FIFO or a socket); give the case file itself");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(shown + ": cannot read the case file" + (fs::exists(st) ? "" : " (no such file)"));
  // A case file is a few KB; the limit keeps a wrong file (a log, a data file) from being read whole.
  std::string text(max_case_file_bytes + 1, '\0');
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(in.gcount()));
  if (in.bad()) throw CaseError(shown + ": error while reading the case file");
  if (text.size() > max_case_file_bytes)
    throw CaseError(shown + ": larger than " + std::to_string(max_case_file_bytes >> 20) +
                    " MiB, too large for a case file (a case file is a few KB)");
  return parse_case(text, path, overrides);
}

std::string toml_string(std::string_view s) { return quote(s); }

std::string to_toml(const Config& c) {
  Writer w;
  w.comment("sloshsph case '" + c.name + "': the effective parameters, every key (defaults included).");
  if (!c.case_file.empty()) w.comment("Read from " + c.case_file + ".");
  w.comment("Units: SI. Layout and ranges: docs/case_file.md.");
  for (const std::string_view s : case_sections()) {
    std::vector<const CaseKey*> keys;
    for (const CaseKey& k : case_keys())
      if (k.section == s) keys.push_back(&k);
    Writer section; // a section none of whose keys is written (a law not used) is left out
    for (const CaseKey* k : keys)
      if (k->written_after.empty()) section.key(*k, keys, c);
    if (section.str().empty()) continue;
    if (!s.empty()) w.section(s);
    w.raw(section.str());
  }
  return w.str();
}

} // namespace sloshsph
