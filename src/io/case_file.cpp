// The TOML case file (docs/case_file.md): parse, apply command-line overrides, validate, and
// write the effective parameters back.
#include "io/case_file.hpp"

#include "core/printable.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>
#include <utility>

namespace sloshsph {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// The layout: which keys each table may hold. "" is the top level.

struct Section {
  std::string_view name;
  std::vector<std::string_view> keys;
};

const std::vector<std::string_view>& top_level_keys() {
  static const std::vector<std::string_view> k = {"name", "dim", "end_time", "end_periods", "threads"};
  return k;
}

const std::vector<Section>& sections() {
  static const std::vector<Section> s = {
      {"tank", {"length", "width", "height"}},
      {"fill", {"height", "contact_angle", "meniscus", "block", "block_min", "block_max"}},
      {"fluid", {"preset", "rho0", "nu", "surface_tension"}},
      {"resolution", {"N"}},
      {"motion",
       {"law", "acceleration", "frequency", "t_release", "amplitude", "envelope", "decay_time", "file", "column",
        "after_table", "mass", "mass_ratio", "stiffness", "damping_ratio", "friction"}},
      {"walls", {"type", "periodic"}},
      {"initial", {"flow", "amplitude"}},
      {"scheme",
       {"c0",
        "kernel_radius",
        "C_S",
        "C_delta",
        "mu_T_cap",
        "delta_cap",
        "R_shift",
        "n_shift",
        "U_max",
        "shifting",
        "density_diffusion",
        "les",
        "cfl_viscous",
        "cfl_acceleration",
        "cfl_sound",
        "cfl_diffusion",
        "ghost_tension_at_surface",
        "wall_suction",
        "min_pressure",
        "no_slip_continuity",
        "ale_divergence",
        "shifting_per_step",
        "dt_max",
        "neighbour_skin",
        "gravity",
        "fs_lambda_surface",
        "fs_lambda_interior",
        "fs_lambda_freeze",
        "fs_normal_angle",
        "fs_freeze_outside",
        "fs_keep_inward"}},
      {"output",
       {"directory", "timeseries_interval", "snapshot_interval", "progress_interval", "checkpoint_interval",
        "checkpoint_wall_interval", "particle_powers"}},
  };
  return s;
}

const Section* find_section(std::string_view name) {
  for (const Section& s : sections())
    if (s.name == name) return &s;
  return nullptr;
}

bool contains(const std::vector<std::string_view>& v, std::string_view x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// Names of the enumerations, as written in the case file.
template <class E> struct Named {
  std::string_view text;
  E value;
};
constexpr Named<MotionLawKind> kLaws[] = {{"rest", MotionLawKind::Rest},
                                          {"constant", MotionLawKind::Constant},
                                          {"release", MotionLawKind::Release},
                                          {"table", MotionLawKind::Table},
                                          {"spring_mass", MotionLawKind::SpringMass}};
constexpr Named<EnvelopeKind> kEnvelopes[] = {{"exponential", EnvelopeKind::Exponential},
                                              {"linear", EnvelopeKind::Linear}};
constexpr Named<TableColumn> kColumns[] = {{"displacement", TableColumn::Displacement},
                                           {"acceleration", TableColumn::Acceleration}};
constexpr Named<InitialFlow> kFlows[] = {{"rest", InitialFlow::Rest},
                                         {"taylor_green", InitialFlow::TaylorGreen},
                                         {"shear", InitialFlow::Shear},
                                         {"standing_wave", InitialFlow::StandingWave}};
constexpr Named<WallType> kWalls[] = {{"free_slip", WallType::FreeSlip}, {"no_slip", WallType::NoSlip}};
constexpr Named<TableEnd> kTableEnds[] = {{"error", TableEnd::Error}, {"hold", TableEnd::Hold}};
constexpr Named<AleDivergence> kAleDivergences[] = {{"sum", AleDivergence::Sum},
                                                    {"difference", AleDivergence::Difference}};
// The liquids a case can name (fluid.preset), as data: the paper's water and oil, and the wall
// condition the paper uses with each. "custom" takes fluid.rho0 and fluid.nu from the case.
struct FluidPreset {
  std::string_view name;
  double rho0, nu, surface_tension; // kg/m^3, m^2/s, N/m
  WallType walls;
};
constexpr FluidPreset kFluidPresets[] = {
    {"water", 1000.0, 1e-6, 0.072, WallType::FreeSlip},
    {"oil", 900.0, 5e-5, 0.03, WallType::NoSlip},
};
const FluidPreset* find_preset(std::string_view name) {
  for (const FluidPreset& f : kFluidPresets)
    if (f.name == name) return &f;
  return nullptr;
}

template <class E, std::size_t K> std::string_view name_of(const Named<E> (&names)[K], E v) {
  for (const auto& n : names)
    if (n.value == v) return n.text;
  return "?";
}

// ---------------------------------------------------------------------------------------------
// Formatting.

// Shortest text that reads back to the same double ("0.1", "-1", "5e-05").
std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A TOML float literal that reads back to exactly `v`: "40.0", "0.0154", "5e-5", "inf".
std::string toml_float(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = num(v);
  const auto e = s.find('e');
  if (e == std::string::npos) {
    if (s.find('.') == std::string::npos) s += ".0";
    return s;
  }
  // Tidy the exponent: "1e-06" -> "1e-6", "1e+20" -> "1e20".
  std::string mant = s.substr(0, e), exp = s.substr(e + 1);
  std::string sign;
  if (!exp.empty() && (exp[0] == '-' || exp[0] == '+')) {
    if (exp[0] == '-') sign = "-";
    exp.erase(0, 1);
  }
  const auto nz = exp.find_first_not_of('0');
  exp = nz == std::string::npos ? "0" : exp.substr(nz);
  return mant + "e" + sign + exp;
}

// A TOML basic string.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (u < 0x20 || u == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04X", static_cast<unsigned>(u));
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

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

std::string join(const std::vector<std::string_view>& v, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += sep;
    out += v[i];
  }
  return out;
}

template <class E, std::size_t K> std::string choices(const Named<E> (&names)[K]) {
  std::string out;
  for (std::size_t i = 0; i < K; ++i) out += (i ? ", " : "") + quote(names[i].text);
  return out;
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

// ---------------------------------------------------------------------------------------------
// Reading.

// One key of the document: its full dotted name, its node (null when absent) and where it is.
struct Item {
  std::string key;
  const toml::node* node = nullptr;
  toml::source_position pos{}; // line 0: not in the file
  explicit operator bool() const { return node != nullptr; }
};

class Reader {
 public:
  Reader(std::string_view text, std::string source, const std::vector<std::string>& overrides)
      : source_(std::move(source)) {
    try {
      root_ = toml::parse(text, source_);
    } catch (const toml::parse_error& e) {
      throw CaseError(at(e.source().begin) + "TOML syntax error: " + std::string(e.description()));
    }
    for (const std::string& o : overrides) apply_override(o);
  }

  Config read();

 private:
  std::string source_;
  toml::table root_;
  std::map<std::string, std::string> override_of_;  // dotted key -> the override that set it
  std::map<std::string, std::string> override_raw_; // dotted key -> its value text, as given
  std::map<std::string, std::string> created_by_;   // table made by an override -> that override

  // ---- locations and errors ----

  std::string at(toml::source_position p) const {
    if (p.line == 0) return source_ + ": ";
    return source_ + ":" + std::to_string(p.line) + ":" + std::to_string(p.column) + ": ";
  }

  // "file:line:col: " or "command-line override '...': " for the key (array indices ignored).
  std::string where(const std::string& key, toml::source_position p) const {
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

  [[noreturn]] void fail(const Item& it, const std::string& what) const {
    throw CaseError(where(it.key, it.pos) + "key '" + it.key + "': " + what);
  }
  [[noreturn]] void fail_value(const Item& it, const std::string& value, const std::string& rule) const {
    throw CaseError(where(it.key, it.pos) + "key '" + it.key + "' = " + value + ": " + rule);
  }
  [[noreturn]] void fail_type(const Item& it, std::string_view expected) const {
    std::string got = type_name(it.node->type());
    if (const auto* s = it.node->as_string()) got += " " + quote(s->get());
    fail(it, "expected " + std::string(expected) + ", got " + got);
  }
  // A required key is absent: name the table's line, or line 1 when there is no such table.
  [[noreturn]] void fail_missing(std::string_view section, std::string_view key, const std::string& why) const {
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
  [[noreturn]] static void fail_override(const std::string& o, const std::string& what) {
    throw CaseError("command-line override '" + printable(o) + "': " + what);
  }

  // ---- overrides ----

  void apply_override(const std::string& o) {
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

  const toml::table* table(std::string_view section) const {
    if (section.empty()) return &root_;
    return root_.get_as<toml::table>(section);
  }

  Item item(std::string_view section, std::string_view key) const {
    Item it;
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

  // Unknown keys, and known sections that are not tables. Reports the first in the file.
  void check_keys() const {
    struct Bad {
      toml::source_position pos;
      std::string message;
    };
    std::vector<Bad> bad;
    auto order = [](toml::source_position p) {
      return std::pair(p.line == 0 ? std::numeric_limits<std::uint32_t>::max() : p.line, p.column);
    };
    std::vector<std::string_view> all_top = top_level_keys();
    for (const Section& s : sections()) all_top.push_back(s.name);

    for (auto&& [k, v] : root_) {
      const std::string name(k.str());
      toml::source_position kp = k.source().begin.line ? k.source().begin : v.source().begin;
      // A table header: point at its '['.
      if (v.is_table() && v.source().begin.line == kp.line) kp = v.source().begin;
      if (const Section* s = find_section(name)) {
        const toml::table* t = v.as_table();
        if (!t) {
          Item it{name, &v, kp};
          fail_type(it, "a table ([" + name + "])");
        }
        for (auto&& [sk, sv] : *t) {
          const std::string sub(sk.str());
          if (contains(s->keys, sub)) continue;
          const std::string dotted = name + "." + sub;
          const toml::source_position sp = sk.source().begin.line ? sk.source().begin : sv.source().begin;
          const std::string hint = contains(top_level_keys(), sub)
                                       ? "; top-level keys go before the first [table] header"
                                       : suggestion(sub, s->keys);
          bad.push_back({sp, where(dotted, sp) + "unknown key '" + dotted + "' (known keys in [" + name +
                                 "]: " + join(s->keys, ", ") + hint + ")"});
        }
      } else if (!contains(top_level_keys(), name)) {
        std::string tlist;
        for (const Section& sec : sections()) tlist += (tlist.empty() ? "[" : ", [") + std::string(sec.name) + "]";
        bad.push_back({kp, where(name, kp) + "unknown key '" + name + "' (known top-level keys: " +
                               join(top_level_keys(), ", ") + "; tables: " + tlist + suggestion(name, all_top) + ")"});
      }
    }
    if (bad.empty()) return;
    const auto first = std::min_element(bad.begin(), bad.end(),
                                        [&](const Bad& a, const Bad& b) { return order(a.pos) < order(b.pos); });
    throw CaseError(first->message);
  }

  // ---- typed reads: false when the key is absent; the output is left alone then ----

  bool get(const Item& it, double& out) const {
    if (!it) return false;
    if (const auto* f = it.node->as_floating_point()) out = f->get();
    else if (const auto* i = it.node->as_integer()) out = static_cast<double>(i->get());
    else fail_type(it, "a floating-point number");
    if (!std::isfinite(out)) fail_value(it, num(out), "must be finite");
    return true;
  }

  bool get(const Item& it, int& out) const {
    if (!it) return false;
    const auto* i = it.node->as_integer();
    if (!i) fail_type(it, "an integer");
    const std::int64_t v = i->get();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      fail_value(it, std::to_string(v), "does not fit in a 32-bit integer");
    out = static_cast<int>(v);
    return true;
  }

  bool get(const Item& it, bool& out) const {
    if (!it) return false;
    const auto* b = it.node->as_boolean();
    if (!b) fail_type(it, "a boolean (true or false)");
    out = b->get();
    return true;
  }

  bool get(const Item& it, std::string& out) const {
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

  template <class E, std::size_t K> bool get_enum(const Item& it, const Named<E> (&names)[K], E& out) const {
    std::string s;
    if (!get(it, s)) return false;
    for (const auto& n : names)
      if (n.text == s) {
        out = n.value;
        return true;
      }
    fail_value(it, quote(s), "must be one of " + choices(names));
  }

  bool get(const Item& it, std::vector<double>& out) const {
    if (!it) return false;
    const auto* a = it.node->as_array();
    if (!a) fail_type(it, "an array of numbers");
    out.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      Item ei{it.key + "[" + std::to_string(i) + "]", &e, e.source().begin};
      if (ei.pos.line == 0) ei.pos = it.pos;
      double v = 0;
      get(ei, v);
      out.push_back(v);
    }
    return true;
  }

  bool get(const Item& it, std::vector<std::string>& out) const {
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

  Item element(const Item& array, std::size_t i) const {
    const toml::node& e = *array.node->as_array()->get(i);
    Item ei{array.key + "[" + std::to_string(i) + "]", &e, e.source().begin};
    if (ei.pos.line == 0) ei.pos = array.pos;
    return ei;
  }

  // ---- range checks ----

  void check(const Item& it, double v, bool ok, const std::string& rule) const {
    if (!ok) fail_value(it, num(v), rule);
  }
  void positive(const Item& it, double v) const { check(it, v, v > 0, "must be > 0"); }
  void non_negative(const Item& it, double v) const { check(it, v, v >= 0, "must be >= 0"); }

  // Reads a float key of `section` that must be > 0 (or >= 0).
  void pos_key(std::string_view section, std::string_view key, double& out) const {
    const Item it = item(section, key);
    if (get(it, out)) positive(it, out);
  }
  void nonneg_key(std::string_view section, std::string_view key, double& out) const {
    const Item it = item(section, key);
    if (get(it, out)) non_negative(it, out);
  }
};

Config Reader::read() {
  check_keys();
  Config c;
  c.case_file = source_;

  // ---- top level ----
  const Item dim = item("", "dim");
  if (!get(dim, c.dim)) fail_missing("", "dim", " (2 or 3)");
  if (c.dim != 2 && c.dim != 3) fail_value(dim, std::to_string(c.dim), "must be 2 or 3");

  const Item name = item("", "name");
  if (get(name, c.name)) {
    if (c.name.empty()) fail_value(name, "\"\"", "must not be empty");
  } else {
    c.name = fs::path(source_).stem().string();
    if (c.name.empty()) c.name = "case";
  }

  const Item threads = item("", "threads");
  if (get(threads, c.threads)) check(threads, c.threads, c.threads >= 0, "must be >= 0 (0 = OpenMP default)");

  // ---- fluid and walls ----
  const Item preset = item("fluid", "preset");
  std::string p = c.fluid.preset;
  if (get(preset, p) && find_preset(p) == nullptr && p != "custom") {
    std::string names;
    for (const FluidPreset& f : kFluidPresets) names += quote(f.name) + ", ";
    fail_value(preset, quote(p), "must be one of " + names + "\"custom\"");
  }
  c.fluid.preset = p;
  const FluidPreset* fluid = find_preset(p); // nullptr: custom
  if (fluid) {
    c.fluid.rho0 = fluid->rho0;
    c.fluid.nu = fluid->nu;
    c.fluid.surface_tension = fluid->surface_tension;
  }
  const std::string custom_note = " (required when fluid.preset = \"custom\")";
  const Item rho0 = item("fluid", "rho0");
  if (get(rho0, c.fluid.rho0)) positive(rho0, c.fluid.rho0);
  else if (p == "custom") fail_missing("fluid", "rho0", custom_note);
  const Item nu = item("fluid", "nu");
  if (get(nu, c.fluid.nu)) non_negative(nu, c.fluid.nu);
  else if (p == "custom") fail_missing("fluid", "nu", custom_note);
  nonneg_key("fluid", "surface_tension", c.fluid.surface_tension);

  c.walls = fluid ? fluid->walls : WallType::NoSlip;
  get_enum(item("walls", "type"), kWalls, c.walls);

  // ---- tank ----
  pos_key("tank", "length", c.tank.length);
  pos_key("tank", "height", c.tank.height);
  const Item width = item("tank", "width");
  if (get(width, c.tank.width)) positive(width, c.tank.width);
  else if (c.dim == 3) fail_missing("tank", "width", " (required when dim = 3)");

  // ---- fill ----
  const Item H = item("fill", "height");
  if (!get(H, c.fill.height)) fail_missing("fill", "height", "");
  positive(H, c.fill.height);
  check(H, c.fill.height, c.fill.height <= c.tank.height,
        "must be <= tank.height = " + num(c.tank.height) + " (the liquid must fit in the tank)");
  const Item angle = item("fill", "contact_angle");
  if (get(angle, c.fill.contact_angle))
    check(angle, c.fill.contact_angle, c.fill.contact_angle > 0 && c.fill.contact_angle <= 90,
          "must be in (0, 90] degrees");
  get(item("fill", "meniscus"), c.fill.meniscus);
  get(item("fill", "block"), c.fill.block);
  const Item bmin = item("fill", "block_min"), bmax = item("fill", "block_max");
  get(bmin, c.fill.block_min);
  get(bmax, c.fill.block_max);
  if (c.fill.block) {
    const std::string note = " (required when fill.block = true)";
    if (!bmin) fail_missing("fill", "block_min", note);
    if (!bmax) fail_missing("fill", "block_max", note);
    const std::vector<double> extent = c.dim == 3 ? std::vector{c.tank.length, c.tank.width, c.tank.height}
                                                  : std::vector{c.tank.length, c.tank.height};
    const std::vector<std::string_view> axis =
        c.dim == 3 ? std::vector<std::string_view>{"x", "y", "z"} : std::vector<std::string_view>{"x", "z"};
    const std::vector<std::string_view> extent_key =
        c.dim == 3 ? std::vector<std::string_view>{"tank.length", "tank.width", "tank.height"}
                   : std::vector<std::string_view>{"tank.length", "tank.height"};
    const std::string expect =
        "expected " + std::to_string(c.dim) + " numbers (" + join(axis, ", ") + ") for dim = " + std::to_string(c.dim);
    if (c.fill.block_min.size() != static_cast<std::size_t>(c.dim))
      fail(bmin, expect + ", got " + std::to_string(c.fill.block_min.size()));
    if (c.fill.block_max.size() != static_cast<std::size_t>(c.dim))
      fail(bmax, expect + ", got " + std::to_string(c.fill.block_max.size()));
    for (std::size_t k = 0; k < extent.size(); ++k) {
      const std::string inside = " (the block must lie inside the tank, 0 <= " + std::string(axis[k]) +
                                 " <= " + std::string(extent_key[k]) + " = " + num(extent[k]) + ")";
      const double lo = c.fill.block_min[k], hi = c.fill.block_max[k];
      check(element(bmin, k), lo, lo >= 0, "must be >= 0" + inside);
      check(element(bmax, k), hi, hi <= extent[k], "must be <= " + num(extent[k]) + inside);
      check(element(bmax, k), hi, hi > lo, "must be > fill.block_min[" + std::to_string(k) + "] = " + num(lo));
    }
  }

  // ---- resolution ----
  const Item N = item("resolution", "N");
  if (!get(N, c.N)) fail_missing("resolution", "N", "");
  check(N, c.N, c.N >= 4, "must be >= 4 (N = fill.height / dr)");

  // ---- periodic axes: the liquid must fill the period with a whole number of lattice spacings ----
  const Item periodic = item("walls", "periodic");
  std::vector<std::string> axes;
  if (get(periodic, axes)) {
    const std::vector<std::string_view> names =
        c.dim == 3 ? std::vector<std::string_view>{"x", "y", "z"} : std::vector<std::string_view>{"x", "z"};
    const std::vector<double> extent = c.dim == 3 ? std::vector{c.tank.length, c.tank.width, c.tank.height}
                                                  : std::vector{c.tank.length, c.tank.height};
    c.periodic = 0;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const auto a = std::find(names.begin(), names.end(), axes[k]) - names.begin();
      if (a == std::ptrdiff_t(names.size()))
        fail_value(element(periodic, k), quote(axes[k]),
                   "must be one of " + join(names, ", ") + " for dim = " + std::to_string(c.dim));
      c.periodic |= 1u << a;
      const double cells = extent[a] / c.dr();
      if (std::abs(cells - std::round(cells)) > 1e-6 * cells)
        fail_value(element(periodic, k), quote(axes[k]),
                   "the period " + num(extent[a]) + " m is not a whole number of spacings dr = " + num(c.dr()) +
                       " m (" + num(cells) + "); change resolution.N or the tank size");
      const bool vertical = a == c.dim - 1;
      const double lo = c.fill.block ? c.fill.block_min[a] : 0.0;
      const double hi = c.fill.block ? c.fill.block_max[a] : (vertical ? c.fill.height : extent[a]);
      if (lo > 1e-9 * extent[a] || hi < extent[a] * (1 - 1e-9))
        fail_value(
            element(periodic, k), quote(axes[k]),
            "the liquid must fill the whole period along " + axes[k] + " (fill from 0 to " + num(extent[a]) + " m)");
      if (vertical && c.fill.meniscus && !c.fill.block)
        fail_value(element(periodic, k), quote(axes[k]), "needs fill.meniscus = false");
    }
  }

  // ---- motion ----
  MotionConfig& m = c.motion;
  const Item law = item("motion", "law");
  get_enum(law, kLaws, m.law);
  const Item acc = item("motion", "acceleration");
  get(acc, m.acceleration);
  pos_key("motion", "frequency", m.frequency);
  nonneg_key("motion", "t_release", m.t_release);
  // spring_mass: 2 A_r = 1.14 L is the first stroke of the undamped rig (docs/motion_laws.md).
  if (m.law == MotionLawKind::SpringMass) m.amplitude = 0.057;
  nonneg_key("motion", "amplitude", m.amplitude);
  get_enum(item("motion", "envelope"), kEnvelopes, m.envelope);
  pos_key("motion", "decay_time", m.decay_time);
  get_enum(item("motion", "column"), kColumns, m.table_column);
  get_enum(item("motion", "after_table"), kTableEnds, m.after_table);
  const Item mass = item("motion", "mass"), stiffness = item("motion", "stiffness");
  if (get(mass, m.mass)) non_negative(mass, m.mass);
  if (get(stiffness, m.stiffness)) non_negative(stiffness, m.stiffness);
  if (m.mass > 0 && m.stiffness > 0)
    fail(stiffness, "give motion.mass or motion.stiffness, not both (the other follows from motion.frequency)");
  const Item ratio = item("motion", "mass_ratio");
  if (get(ratio, m.mass_ratio))
    check(ratio, m.mass_ratio, m.mass_ratio > 1, "must be > 1 (total moving mass / liquid mass)");
  nonneg_key("motion", "damping_ratio", m.damping_ratio);
  nonneg_key("motion", "friction", m.friction);
  const Item file = item("motion", "file");
  std::string file_text;
  if (get(file, file_text) && !file_text.empty()) {
    fs::path f(file_text);
    if (f.is_relative()) f = fs::path(source_).parent_path() / f;
    std::error_code ec;
    fs::path abs = fs::absolute(f, ec);
    m.table_file = (ec ? f : abs).lexically_normal().string();
  } else {
    m.table_file.clear();
  }
  if (m.law == MotionLawKind::Table) {
    if (m.table_file.empty()) fail_missing("motion", "file", " (required when motion.law = \"table\")");
    std::error_code ec;
    const fs::file_type type = fs::status(m.table_file, ec).type();
    if (type != fs::file_type::regular)
      fail_value(
          file, quote(file_text),
          (type == fs::file_type::not_found || ec
               ? "no such file '" + printable(m.table_file) + "' (relative paths are read from the case file's folder)"
               : "'" + printable(m.table_file) + "' is not a regular file (a device, a FIFO, a socket or a folder)"));
    if (!is_utf8(m.table_file)) // the case file's folder may not be UTF-8
      fail_value(file, quote(file_text), "the path '" + printable(m.table_file) + "' is not valid UTF-8");
  }

  // ---- end time ----
  const Item end_time = item("", "end_time"), end_periods = item("", "end_periods");
  if (end_time && end_periods)
    fail(end_periods, "give either end_time or end_periods, not both (end_time is on line " +
                          std::to_string(end_time.pos.line) + ")");
  if (get(end_time, c.end_time)) {
    positive(end_time, c.end_time);
  } else if (double periods = 0; get(end_periods, periods)) {
    positive(end_periods, periods);
    c.end_time = periods / m.frequency;
  } else {
    fail_missing("", "end_time", " (or end_periods)");
  }

  // ---- scheme ----
  SchemeConfig& s = c.scheme;
  pos_key("scheme", "c0", s.c0);
  const Item kr = item("scheme", "kernel_radius");
  if (get(kr, s.kernel_radius))
    check(kr, s.kernel_radius, s.kernel_radius == 0 || s.kernel_radius > 1,
          "must be 0 (the default: 2.7 in 3D, 4 in 2D) or > 1 (l / dr)");
  nonneg_key("scheme", "C_S", s.C_S);
  nonneg_key("scheme", "C_delta", s.C_delta);
  pos_key("scheme", "mu_T_cap", s.mu_T_cap);
  pos_key("scheme", "delta_cap", s.delta_cap);
  nonneg_key("scheme", "R_shift", s.R_shift);
  pos_key("scheme", "n_shift", s.n_shift);
  pos_key("scheme", "U_max", s.U_max);
  get(item("scheme", "shifting"), s.shifting);
  get(item("scheme", "density_diffusion"), s.density_diffusion);
  get(item("scheme", "les"), s.les);
  get(item("scheme", "ghost_tension_at_surface"), s.ghost_tension_at_surface);
  get(item("scheme", "wall_suction"), s.wall_suction);
  if (const Item pm = item("scheme", "min_pressure"); get(pm, s.min_pressure)) {
    check(pm, s.min_pressure, s.min_pressure <= 0,
          "must be <= 0 Pa (a cut of the tension; a positive value would cut the hydrostatic pressure)");
    if (!s.wall_suction)
      check(pm, s.min_pressure, false,
            "and scheme.wall_suction = false are two different cuts of the wall tension: give one");
  }
  get(item("scheme", "no_slip_continuity"), s.no_slip_continuity);
  get_enum(item("scheme", "ale_divergence"), kAleDivergences, s.ale_divergence);
  get(item("scheme", "shifting_per_step"), s.shifting_per_step);
  pos_key("scheme", "cfl_viscous", s.cfl_viscous);
  pos_key("scheme", "cfl_acceleration", s.cfl_acceleration);
  pos_key("scheme", "cfl_sound", s.cfl_sound);
  nonneg_key("scheme", "cfl_diffusion", s.cfl_diffusion);
  nonneg_key("scheme", "dt_max", s.dt_max);
  const Item skin = item("scheme", "neighbour_skin");
  if (get(skin, s.neighbour_skin))
    check(skin, s.neighbour_skin, s.neighbour_skin >= 0 && s.neighbour_skin <= 1,
          "must be in [0, 1] (a fraction of l)");
  nonneg_key("scheme", "gravity", s.gravity);
  nonneg_key("scheme", "fs_lambda_surface", s.fs_lambda_surface);
  nonneg_key("scheme", "fs_lambda_interior", s.fs_lambda_interior);
  nonneg_key("scheme", "fs_lambda_freeze", s.fs_lambda_freeze);
  if (s.fs_lambda_surface > s.fs_lambda_interior) {
    const Item li = item("scheme", "fs_lambda_interior");
    if (li) check(li, s.fs_lambda_interior, false, "must be >= scheme.fs_lambda_surface = " + num(s.fs_lambda_surface));
    check(item("scheme", "fs_lambda_surface"), s.fs_lambda_surface, false,
          "must be <= scheme.fs_lambda_interior = " + num(s.fs_lambda_interior));
  }
  const Item angle_n = item("scheme", "fs_normal_angle");
  if (get(angle_n, s.fs_normal_angle))
    check(angle_n, s.fs_normal_angle, s.fs_normal_angle > 0 && s.fs_normal_angle <= 180, "must be in (0, 180] degrees");
  get(item("scheme", "fs_freeze_outside"), s.fs_freeze_outside);
  get(item("scheme", "fs_keep_inward"), s.fs_keep_inward);

  if ((c.periodic >> (c.dim - 1)) & 1u) {
    if (s.gravity != 0 || m.law != MotionLawKind::Rest)
      fail(periodic, "a periodic z axis needs scheme.gravity = 0 and motion.law = \"rest\" (no weight along a period)");
  }

  // ---- initial flow ----
  get_enum(item("initial", "flow"), kFlows, c.initial.flow);
  const Item amp = item("initial", "amplitude");
  get(amp, c.initial.amplitude);
  // The Taylor-Green field is continued exactly by periodic copies and by free-slip mirrors alike.
  if (c.initial.flow == InitialFlow::Shear && (c.periodic & (1u | (1u << (c.dim - 1)))) != (1u | (1u << (c.dim - 1))))
    fail_value(item("initial", "flow"), "\"shear\"",
               "needs walls.periodic = [\"x\", \"z\"] (the flow is periodic in x and z)");
  if (c.initial.flow == InitialFlow::TaylorGreen && std::abs(c.tank.length - c.tank.height) > 1e-12 * c.tank.length)
    fail_value(item("initial", "flow"), "\"taylor_green\"", "needs a square box: tank.length = tank.height");

  // ---- output ----
  OutputConfig& o = c.output;
  const Item dir = item("output", "directory");
  if (get(dir, o.directory)) {
    if (o.directory.empty()) fail_value(dir, "\"\"", "must not be empty");
  } else {
    o.directory = "runs/" + c.name;
  }
  nonneg_key("output", "timeseries_interval", o.timeseries_interval);
  nonneg_key("output", "snapshot_interval", o.snapshot_interval);
  pos_key("output", "progress_interval", o.progress_interval);
  nonneg_key("output", "checkpoint_interval", o.checkpoint_interval);
  nonneg_key("output", "checkpoint_wall_interval", o.checkpoint_wall_interval);
  get(item("output", "particle_powers"), o.particle_powers);
  return c;
}

// ---------------------------------------------------------------------------------------------
// Writing.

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
  void kv(std::string_view key, double v, std::string_view note = {}) { kv(key, toml_float(v), note); }
  void kv(std::string_view key, int v, std::string_view note = {}) { kv(key, std::to_string(v), note); }
  void kv(std::string_view key, bool v, std::string_view note = {}) {
    kv(key, std::string(v ? "true" : "false"), note);
  }
  void kv(std::string_view key, const std::vector<double>& v, std::string_view note = {}) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + toml_float(v[i]);
    kv(key, s + "]", note);
  }
  std::string str() const { return os_.str(); }

 private:
  std::ostringstream os_;
};

} // namespace

Config parse_case(std::string_view toml_text, const std::string& source_name,
                  const std::vector<std::string>& overrides) {
  return Reader(toml_text, source_name, overrides).read();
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
  w.kv("name", quote(c.name));
  w.kv("dim", c.dim, "2 (x-z plane) or 3");
  w.kv("end_time", c.end_time, "s");
  w.kv("threads", c.threads, "OpenMP threads, 0 = runtime default");

  w.section("tank");
  w.kv("length", c.tank.length, "m, x extent L");
  w.kv("width", c.tank.width, "m, y extent W (3D only)");
  w.kv("height", c.tank.height, "m, z extent D");

  w.section("fill");
  w.kv("height", c.fill.height, "m, liquid depth H");
  w.kv("contact_angle", c.fill.contact_angle, "deg");
  w.kv("meniscus", c.fill.meniscus);
  w.kv("block", c.fill.block, "true: fill the box [block_min, block_max]");
  w.kv("block_min", c.fill.block_min, "m");
  w.kv("block_max", c.fill.block_max, "m");

  w.section("fluid");
  w.kv("preset", quote(c.fluid.preset), "\"water\", \"oil\" or \"custom\"");
  w.kv("rho0", c.fluid.rho0, "kg/m^3");
  w.kv("nu", c.fluid.nu, "m^2/s");
  w.kv("surface_tension", c.fluid.surface_tension, "N/m");

  w.section("resolution");
  w.kv("N", c.N, "H / dr");

  const MotionConfig& m = c.motion;
  w.section("motion");
  w.kv("law", quote(name_of(kLaws, m.law)), "\"rest\", \"constant\", \"release\", \"table\" or \"spring_mass\"");
  w.kv("acceleration", m.acceleration, "m/s^2 (constant law)");
  w.kv("frequency", m.frequency, "Hz (release, spring_mass)");
  w.kv("t_release", m.t_release, "s (release, spring_mass)");
  w.kv("amplitude", m.amplitude, "m (release, spring_mass)");
  w.kv("envelope", quote(name_of(kEnvelopes, m.envelope)), "\"exponential\" or \"linear\"");
  w.kv("decay_time", m.decay_time, "s (release law)");
  w.kv("file", quote(m.table_file), "table law");
  w.kv("column", quote(name_of(kColumns, m.table_column)), "\"displacement\" or \"acceleration\"");
  w.kv("after_table", quote(name_of(kTableEnds, m.after_table)),
       "table ending before end_time: \"error\" or \"hold\" (at rest)");
  w.kv("mass", m.mass, "kg (kg/m in 2D), spring_mass: total moving mass, 0 = derived");
  w.kv("mass_ratio", m.mass_ratio, "spring_mass: total moving mass / liquid mass");
  w.kv("stiffness", m.stiffness, "N/m (per m in 2D), spring_mass, 0 = M (2 pi f0)^2");
  w.kv("damping_ratio", m.damping_ratio, "spring_mass: c = 2 zeta_s M 2 pi f0");
  w.kv("friction", m.friction, "spring_mass: Coulomb force F_c = friction M g");

  w.section("walls");
  w.kv("type", quote(name_of(kWalls, c.walls)), "\"free_slip\" or \"no_slip\"");
  {
    const std::vector<std::string_view> names =
        c.dim == 3 ? std::vector<std::string_view>{"x", "y", "z"} : std::vector<std::string_view>{"x", "z"};
    std::string list = "[";
    for (int a = 0; a < c.dim; ++a)
      if ((c.periodic >> a) & 1u) list += (list.size() > 1 ? ", " : "") + quote(names[a]);
    w.kv("periodic", list + "]", "axes without walls");
  }

  w.section("initial");
  w.kv("flow", quote(name_of(kFlows, c.initial.flow)), "\"rest\", \"taylor_green\", \"shear\" or \"standing_wave\"");
  w.kv("amplitude", c.initial.amplitude, "m/s (taylor_green, shear) or m (standing_wave)");

  const SchemeConfig& s = c.scheme;
  w.section("scheme");
  w.kv("c0", s.c0, "m/s");
  w.kv("kernel_radius", s.kernel_radius, "l / dr, 0 = 2.7 in 3D, 4 in 2D");
  w.kv("C_S", s.C_S);
  w.kv("C_delta", s.C_delta);
  w.kv("mu_T_cap", s.mu_T_cap);
  w.kv("delta_cap", s.delta_cap);
  w.kv("R_shift", s.R_shift);
  w.kv("n_shift", s.n_shift);
  w.kv("U_max", s.U_max, "m/s");
  w.kv("shifting", s.shifting);
  w.kv("density_diffusion", s.density_diffusion);
  w.kv("les", s.les);
  w.kv("ghost_tension_at_surface", s.ghost_tension_at_surface);
  w.kv("wall_suction", s.wall_suction);
  if (std::isfinite(s.min_pressure)) // absent = the paper's uncut (3)
    w.kv("min_pressure", s.min_pressure, "Pa, cut of the state equation (3), a diagnostic");
  w.kv("no_slip_continuity", s.no_slip_continuity);
  w.kv("ale_divergence", quote(name_of(kAleDivergences, s.ale_divergence)),
       "\"sum\" (eq. 5) or \"difference\" (diagnostic)");
  w.kv("shifting_per_step", s.shifting_per_step);
  w.kv("cfl_viscous", s.cfl_viscous);
  w.kv("cfl_acceleration", s.cfl_acceleration);
  w.kv("cfl_sound", s.cfl_sound);
  w.kv("cfl_diffusion", s.cfl_diffusion, "0 = off (eq. 10 alone)");
  w.kv("dt_max", s.dt_max, "s, 0 = none");
  w.kv("neighbour_skin", s.neighbour_skin, "fraction of l; 0 = neighbour list rebuilt at every RK stage");
  w.kv("gravity", s.gravity, "m/s^2");
  w.kv("fs_lambda_surface", s.fs_lambda_surface);
  w.kv("fs_lambda_interior", s.fs_lambda_interior);
  w.kv("fs_lambda_freeze", s.fs_lambda_freeze);
  w.kv("fs_normal_angle", s.fs_normal_angle, "deg");
  w.kv("fs_freeze_outside", s.fs_freeze_outside);
  w.kv("fs_keep_inward", s.fs_keep_inward, "diagnostic: the earlier rule, not for results");

  const OutputConfig& o = c.output;
  w.section("output");
  w.kv("directory", quote(o.directory));
  w.kv("timeseries_interval", o.timeseries_interval, "s, 0 = every step");
  w.kv("snapshot_interval", o.snapshot_interval, "s, 0 = no snapshots");
  w.kv("progress_interval", o.progress_interval, "s of wall time");
  w.kv("checkpoint_interval", o.checkpoint_interval, "s of simulated time, 0 = none");
  w.kv("checkpoint_wall_interval", o.checkpoint_wall_interval, "s of wall time, 0 = none");
  w.kv("particle_powers", o.particle_powers, "snapshots carry per-particle powers");
  return w.str();
}

} // namespace sloshsph
