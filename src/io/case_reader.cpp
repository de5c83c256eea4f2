// The case file's TOML side: parse, apply the command-line overrides, find keys and read them
// typed, name file, line and key in every error.
#include "io/case_reader.hpp"

#include "core/printable.hpp"
#include "io/toml_text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace sloshsph {
namespace {
std::string type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "floating-point number";
    case toml::node_type::boolean:
      return "boolean";
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
    default:
      return "nothing";
  }
}

// Lower case, without '_' and '-': "C_S" and "cs" are the same key to a reader.
std::string loose(std::string_view s) {
  std::string out;
  for (const char ch : s)
    if (ch != '_' && ch != '-') out += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return out;
}

// Edit distance between the loose forms, for "did you mean".
std::size_t distance(std::string_view a_, std::string_view b_) {
  const std::string a = loose(a_), b = loose(b_);
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = a[i - 1] == b[j - 1];
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string suggestion(std::string_view key, const std::vector<std::string_view>& known) {
  std::string_view best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (std::string_view k : known) {
    const std::size_t d = distance(key, k);
    if (d < best_d) best_d = d, best = k;
  }
  if (best.empty() || best_d > 2 || best_d >= std::max(key.size(), best.size())) return "";
  return "; did you mean '" + std::string(best) + "'?";
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

bool is_bare_key(std::string_view k) {
  if (k.empty()) return false;
  return std::all_of(k.begin(), k.end(),
                     [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'; });
}

bool contains(const std::vector<std::string_view>& v, std::string_view x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

} // namespace

CaseReader::CaseReader(std::string_view text, std::string source, const std::vector<std::string>& overrides)
    : source_(std::move(source)) {
  try {
    root_ = toml::parse(text, source_);
  } catch (const toml::parse_error& e) {
    throw CaseError(at(e.source().begin) + "TOML syntax error: " + std::string(e.description()));
  }
  for (const std::string& o : overrides) apply_override(o);
}

std::string CaseReader::at(toml::source_position p) const {
  if (p.line == 0) return source_ + ": ";
  return source_ + ":" + std::to_string(p.line) + ":" + std::to_string(p.column) + ": ";
}

std::string CaseReader::where(const std::string& key, toml::source_position p) const {
  const std::string base = key.substr(0, key.find('['));
  if (auto o = override_of_.find(base); o != override_of_.end())
    return "command-line override '" + printable(o->second) + "': ";
  // A key inside a table that an override created.
  for (std::size_t d = 0; d != std::string::npos;) {
    d = base.find('.', d + 1);
    if (auto c = created_by_.find(base.substr(0, d)); c != created_by_.end())
      return "command-line override '" + printable(c->second) + "': ";
  }
  return at(p);
}

void CaseReader::fail(const CaseItem& it, const std::string& what) const {
  throw CaseError(where(it.key, it.pos) + "key '" + it.key + "': " + what);
}

void CaseReader::fail_value(const CaseItem& it, const std::string& value, const std::string& rule) const {
  throw CaseError(where(it.key, it.pos) + "key '" + it.key + "' = " + value + ": " + rule);
}

void CaseReader::fail_type(const CaseItem& it, std::string_view expected) const {
  std::string got = type_name(it.node->type());
  if (const auto* s = it.node->as_string()) got += " " + quote(s->get());
  fail(it, "expected " + std::string(expected) + ", got " + got);
}

void CaseReader::fail_missing(std::string_view section, std::string_view key, const std::string& why) const {
  const std::string dotted = section.empty() ? std::string(key) : std::string(section) + "." + std::string(key);
  toml::source_position p{1, 1};
  std::string note = why;
  if (!section.empty()) {
    const toml::table* t = table(section);
    if (t && t->source().begin.line > 0) p = t->source().begin;
    else if (!t && note.empty()) note = " (there is no [" + std::string(section) + "] table)";
  }
  throw CaseError(at(p) + "missing required key '" + dotted + "'" + note);
}

void CaseReader::fail_override(const std::string& o, const std::string& what) {
  throw CaseError("command-line override '" + printable(o) + "': " + what);
}

void CaseReader::check(const CaseItem& it, double v, bool ok, const std::string& rule) const {
  if (!ok) fail_value(it, num(v), rule);
}

// ---- overrides ----

void CaseReader::apply_override(const std::string& o) {
  const auto eq = o.find('=');
  if (eq == std::string::npos) fail_override(o, "expected 'section.key=value'");
  const std::string key = trim(std::string_view(o).substr(0, eq));
  const std::string value = trim(std::string_view(o).substr(eq + 1));
  std::vector<std::string> parts;
  for (std::size_t b = 0;;) {
    const auto d = key.find('.', b);
    parts.push_back(key.substr(b, d == std::string::npos ? std::string::npos : d - b));
    if (d == std::string::npos) break;
    b = d + 1;
  }
  for (const std::string& p : parts)
    if (!is_bare_key(p)) fail_override(o, "'" + key + "' is not a key of the form 'section.key'");
  if (value.empty()) fail_override(o, "no value after '='");

  toml::table* t = &root_;
  std::string path;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    path += (i ? "." : "") + parts[i];
    toml::node* n = t->get(parts[i]);
    if (!n) {
      t->insert(parts[i], toml::table{});
      n = t->get(parts[i]);
      created_by_.emplace(path, o);
    }
    t = n->as_table();
    if (!t) fail_override(o, "key '" + path + "' is not a table");
  }
  const std::string& last = parts.back();

  // The value as a TOML value; anything else is a plain string (fluid.preset=water).
  bool inserted = false;
  if (value.find_first_of("\r\n") == std::string::npos) {
    try {
      const std::string doc = "v = " + value + "\n";
      toml::table v = toml::parse(std::string_view(doc), std::string_view("<command line>"));
      if (toml::node* n = v.get("v"); n && v.size() == 1) {
        n->visit([&](auto& x) { t->insert_or_assign(last, std::move(x)); });
        inserted = true;
      }
    } catch (const toml::parse_error&) {
    }
  }
  if (!inserted) t->insert_or_assign(last, value);

  // end_time and end_periods exclude each other: an override of one replaces the other.
  if (key == "end_time") root_.erase("end_periods");
  if (key == "end_periods") root_.erase("end_time");
  override_of_[key] = o;
  override_raw_[key] = value;
}

// ---- lookup ----

const toml::table* CaseReader::table(std::string_view section) const {
  if (section.empty()) return &root_;
  return root_.get_as<toml::table>(section);
}

CaseItem CaseReader::item(std::string_view section, std::string_view key) const {
  CaseItem it;
  it.key = section.empty() ? std::string(key) : std::string(section) + "." + std::string(key);
  if (const toml::table* t = table(section)) {
    if (auto f = t->find(key); f != t->end()) {
      it.node = &f->second;
      it.pos = f->first.source().begin;
      if (it.pos.line == 0) it.pos = f->second.source().begin;
    }
  }
  return it;
}

void CaseReader::check_keys() const {
  struct Bad {
    toml::source_position pos;
    std::string message;
  };
  std::vector<Bad> bad;
  auto order = [](toml::source_position p) {
    return std::pair(p.line == 0 ? std::numeric_limits<std::uint32_t>::max() : p.line, p.column);
  };
  const std::vector<std::string_view>& top = case_key_names("");
  std::vector<std::string_view> tables(case_sections().begin() + 1, case_sections().end());
  std::vector<std::string_view> all_top = top;
  all_top.insert(all_top.end(), tables.begin(), tables.end());

  for (auto&& [k, v] : root_) {
    const std::string name(k.str());
    toml::source_position kp = k.source().begin.line ? k.source().begin : v.source().begin;
    // A table header: point at its '['.
    if (v.is_table() && v.source().begin.line == kp.line) kp = v.source().begin;
    if (contains(tables, name)) {
      const std::vector<std::string_view>& keys = case_key_names(name);
      const toml::table* t = v.as_table();
      if (!t) {
        CaseItem it{name, &v, kp};
        fail_type(it, "a table ([" + name + "])");
      }
      for (auto&& [sk, sv] : *t) {
        const std::string sub(sk.str());
        if (contains(keys, sub)) continue;
        const std::string dotted = name + "." + sub;
        const toml::source_position sp = sk.source().begin.line ? sk.source().begin : sv.source().begin;
        const std::string hint =
            contains(top, sub) ? "; top-level keys go before the first [table] header" : suggestion(sub, keys);
        bad.push_back({sp, where(dotted, sp) + "unknown key '" + dotted + "' (known keys in [" + name +
                               "]: " + join(keys, ", ") + hint + ")"});
      }
    } else if (!contains(top, name)) {
      std::string tlist;
      for (std::string_view t : tables) tlist += (tlist.empty() ? "[" : ", [") + std::string(t) + "]";
      bad.push_back({kp, where(name, kp) + "unknown key '" + name + "' (known top-level keys: " + join(top, ", ") +
                             "; tables: " + tlist + suggestion(name, all_top) + ")"});
    }
  }
  if (bad.empty()) return;
  const auto first =
      std::min_element(bad.begin(), bad.end(), [&](const Bad& a, const Bad& b) { return order(a.pos) < order(b.pos); });
  throw CaseError(first->message);
}

// ---- typed reads ----

bool CaseReader::get(const CaseItem& it, double& out) const {
  if (!it) return false;
  if (const auto* f = it.node->as_floating_point()) out = f->get();
  else if (const auto* i = it.node->as_integer()) out = static_cast<double>(i->get());
  else fail_type(it, "a floating-point number");
  if (!std::isfinite(out)) fail_value(it, num(out), "must be finite");
  return true;
}

bool CaseReader::get(const CaseItem& it, int& out) const {
  if (!it) return false;
  const auto* i = it.node->as_integer();
  if (!i) fail_type(it, "an integer");
  const std::int64_t v = i->get();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    fail_value(it, std::to_string(v), "does not fit in a 32-bit integer");
  out = static_cast<int>(v);
  return true;
}

bool CaseReader::get(const CaseItem& it, bool& out) const {
  if (!it) return false;
  const auto* b = it.node->as_boolean();
  if (!b) fail_type(it, "a boolean (true or false)");
  out = b->get();
  return true;
}

bool CaseReader::get(const CaseItem& it, std::string& out) const {
  if (!it) return false;
  if (const auto* s = it.node->as_string()) {
    out = s->get();
  } else if (auto r = override_raw_.find(it.key);
             r != override_raw_.end() && !it.node->is_table() && !it.node->is_array()) {
    out = r->second; // name=123 on the command line: a string key takes the text as given
  } else {
    fail_type(it, "a string");
  }
  // Every string is written back by to_toml (case.toml, checkpoints) and must read back equal:
  // TOML strings are UTF-8; a NUL would cut a file name or a message short.
  if (!is_utf8(out)) fail_value(it, "\"" + printable(out) + "\"", "is not valid UTF-8");
  if (out.find('\0') != std::string::npos)
    fail_value(it, "\"" + printable(out) + "\"", "must not contain a NUL character");
  return true;
}

bool CaseReader::get(const CaseItem& it, std::vector<double>& out) const {
  if (!it) return false;
  const auto* a = it.node->as_array();
  if (!a) fail_type(it, "an array of numbers");
  out.clear();
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    CaseItem ei{it.key + "[" + std::to_string(i) + "]", &e, e.source().begin};
    if (ei.pos.line == 0) ei.pos = it.pos;
    double v = 0;
    get(ei, v);
    out.push_back(v);
  }
  return true;
}

bool CaseReader::get(const CaseItem& it, std::vector<std::string>& out) const {
  if (!it) return false;
  const auto* a = it.node->as_array();
  if (!a) fail_type(it, "an array of strings");
  out.clear();
  for (std::size_t i = 0; i < a->size(); ++i) {
    std::string v;
    get(element(it, i), v);
    out.push_back(v);
  }
  return true;
}

CaseItem CaseReader::element(const CaseItem& array, std::size_t i) const {
  const toml::node& e = *array.node->as_array()->get(i);
  CaseItem ei{array.key + "[" + std::to_string(i) + "]", &e, e.source().begin};
  if (ei.pos.line == 0) ei.pos = array.pos;
  return ei;
}

// ---- the whole case ----

Config CaseReader::read() const {
  check_keys();
  Config c;
  c.case_file = source_;
  for (const CaseKey& k : case_keys()) k.read(*this, item(k.section, k.name), c);
  report(validate(c));
  return c;
}

void CaseReader::report(const std::vector<CaseProblem>& problems) const {
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const CaseProblem& p = problems[i];
    // "section.key[k]" or "key": the item, and the element it names.
    std::string dotted = p.key, member; // member: ".k" after the element of an array of tables
    std::size_t index = std::string::npos;
    if (const auto b = dotted.find('['); b != std::string::npos) {
      index = std::stoul(dotted.substr(b + 1));
      if (const auto e = dotted.find("].", b); e != std::string::npos) member = dotted.substr(e + 2);
      dotted.resize(b);
    }
    const auto dot = dotted.find('.');
    CaseItem it = dot == std::string::npos ? item("", dotted) : item(dotted.substr(0, dot), dotted.substr(dot + 1));
    if (!it && i + 1 < problems.size()) continue;
    if (const toml::array* a = it ? it.node->as_array() : nullptr) {
      if (index == std::string::npos && !p.value.empty()) // the first element of that value
        for (std::size_t k = 0; k < a->size() && index == std::string::npos; ++k)
          if (const auto* e = a->get(k)->as_string(); e && quote(e->get()) == p.value) index = k;
      if (index < a->size()) it = element(it, index);
      if (const toml::table* t = it.node->as_table(); t && !member.empty()) // tank.baffles[k].thickness
        if (auto f = t->find(member); f != t->end()) {
          it.key += "." + member;
          it.node = &f->second;
          if (f->first.source().begin.line > 0) it.pos = f->first.source().begin;
        }
    }
    if (p.value.empty()) fail(it, p.rule);
    fail_value(it, p.value, p.rule);
  }
}

} // namespace sloshsph
