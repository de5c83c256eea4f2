// The table of case keys (docs/case_file.md), the few keys that need their own reading, and the
// rules between keys (validate).
#include "io/case_schema.hpp"

#include "core/printable.hpp"
#include "io/case_reader.hpp"
#include "io/toml_text.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <system_error>
#include <type_traits>

namespace sloshsph {
namespace {

namespace fs = std::filesystem;
using sv = std::string_view;
template <class T> using Member = T& (*)(Config&);

// Names of the enumerations, as written in the case file.
template <class E> struct Named {
  sv text;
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
constexpr Named<WallModelKind> kWallModels[] = {
    {"mirror", WallModelKind::Mirror}, {"dummy", WallModelKind::Dummy}, {"image", WallModelKind::Image}};
constexpr Named<TankShape> kShapes[] = {
    {"box", TankShape::Box}, {"cylinder", TankShape::Cylinder}, {"mesh", TankShape::Mesh}};
constexpr Named<AxisLawKind> kLateralLaws[] = {
    {"rest", AxisLawKind::Rest}, {"harmonic", AxisLawKind::Harmonic}, {"table", AxisLawKind::Table}};
constexpr Named<TableEnd> kTableEnds[] = {{"error", TableEnd::Error}, {"hold", TableEnd::Hold}};
constexpr Named<PairPrecision> kPrecisions[] = {{"single", PairPrecision::Single}, {"double", PairPrecision::Double}};
constexpr Named<AleDivergence> kAleDivergences[] = {{"sum", AleDivergence::Sum},
                                                    {"difference", AleDivergence::Difference}};

// The liquids a case can name (fluid.preset), as data: the paper's water and oil, and the wall
// condition the paper uses with each. "custom" takes fluid.rho0 and fluid.nu from the case.
struct FluidPreset {
  sv name;
  double rho0, nu, surface_tension; // kg/m^3, m^2/s, N/m
  WallType walls;
};
constexpr FluidPreset kFluidPresets[] = {
    {"water", 1000.0, 1e-6, 0.072, WallType::FreeSlip},
    {"oil", 900.0, 5e-5, 0.03, WallType::NoSlip},
};
const FluidPreset* find_preset(sv name) {
  for (const FluidPreset& f : kFluidPresets)
    if (f.name == name) return &f;
  return nullptr;
}

std::vector<sv> axis_names(int dim) { return dim == 3 ? std::vector<sv>{"x", "y", "z"} : std::vector<sv>{"x", "z"}; }
std::vector<double> extents(const Config& c) {
  return c.dim == 3 ? std::vector{c.tank.length, c.tank.width, c.tank.height}
                    : std::vector{c.tank.length, c.tank.height};
}

// ---- the kinds of keys: how each reads (its range, when it is required) and writes ----

void when_absent(const CaseReader& r, sv section, sv name, const Need& need, Config& c) {
  if (need.when && need.when(c)) r.fail_missing(section, name, std::string(need.note));
  if (need.otherwise) need.otherwise(c);
}
void in_range(const CaseReader& r, const CaseItem& it, double v, const Range& range) {
  if (range.ok) r.check(it, v, range.ok(v), "must be " + std::string(range.rule));
}
// The writers read through the same member function as the reader; they do not change `c`.
template <class T> const T& value(Member<T> m, const Config& c) { return m(const_cast<Config&>(c)); }

// A key that CaseReader::get reads into the member, refused outside `range` (numbers); `text`
// writes it.
template <class T> CaseKey plain(sv section, sv name, KeyType type, sv unit, sv comment, Member<T> m, Range range,
                                 Need need, std::string (*text)(const T&)) {
  auto read = [=](const CaseReader& r, const CaseItem& it, Config& c) {
    if (!r.get(it, m(c))) return when_absent(r, section, name, need, c);
    if constexpr (std::is_arithmetic_v<T>) in_range(r, it, static_cast<double>(m(c)), range);
  };
  auto write = [=](const Config& c) -> std::optional<std::string> { return text(value(m, c)); };
  return {section, name, type, unit, comment, read, write};
}

CaseKey real(sv section, sv name, sv unit, sv comment, Member<double> m, Range range = {}, Need need = {}) {
  return plain<double>(section, name, KeyType::Float, unit, comment, m, range, need,
                       [](const double& v) { return toml_float(v); });
}
CaseKey integer(sv section, sv name, sv comment, Member<int> m, Range range, Need need = {}) {
  return plain<int>(section, name, KeyType::Integer, "", comment, m, range, need,
                    [](const int& v) { return std::to_string(v); });
}
CaseKey flag(sv section, sv name, sv comment, Member<bool> m, Need need = {}) {
  return plain<bool>(section, name, KeyType::Boolean, "", comment, m, {}, need,
                     [](const bool& v) { return std::string(v ? "true" : "false"); });
}
CaseKey reals(sv section, sv name, sv unit, sv comment, Member<std::vector<double>> m, Need need) {
  return plain<std::vector<double>>(section, name, KeyType::FloatArray, unit, comment, m, {}, need,
                                    [](const std::vector<double>& v) {
                                      std::string s = "[";
                                      for (const double x : v) s += (s.size() > 1 ? ", " : "") + toml_float(x);
                                      return s + "]";
                                    });
}

// A string; `check` gives the rule it breaks, "" when it keeps them.
CaseKey text(sv section, sv name, sv comment, Member<std::string> m, std::string (*check)(const std::string&),
             Need need = {}) {
  const CaseKey k = plain<std::string>(section, name, KeyType::String, "", comment, m, {}, need,
                                       [](const std::string& v) { return quote(v); });
  auto read = [=, read = k.read](const CaseReader& r, const CaseItem& it, Config& c) {
    read(r, it, c);
    if (const std::string rule = it ? check(m(c)) : ""; !rule.empty()) r.fail_value(it, quote(m(c)), rule);
  };
  return {section, name, KeyType::String, "", comment, read, k.write};
}

// An enumeration, by its names.
template <class E, std::size_t K> CaseKey choice(sv section, sv name, sv comment, std::type_identity_t<Member<E>> m,
                                                 const Named<E> (&names)[K], Need need = {}) {
  auto read = [=, &names](const CaseReader& r, const CaseItem& it, Config& c) {
    std::string s;
    if (!r.get(it, s)) return when_absent(r, section, name, need, c);
    for (const auto& n : names)
      if (n.text == s) return void(m(c) = n.value);
    std::string list;
    for (std::size_t i = 0; i < K; ++i) list += (i ? ", " : "") + quote(names[i].text);
    r.fail_value(it, quote(s), "must be one of " + list);
  };
  auto write = [=, &names](const Config& c) -> std::optional<std::string> {
    for (const auto& n : names)
      if (n.value == value(m, c)) return quote(n.text);
    return quote("?");
  };
  return {section, name, KeyType::String, "", comment, read, write};
}

CaseKey written_after(CaseKey k, sv previous) {
  k.written_after = previous;
  return k;
}

// ---- the keys with their own reading ----

void read_end_time(const CaseReader& r, const CaseItem& t, Config& c) {
  const CaseItem p = r.item("", "end_periods");
  if (t && p)
    r.fail(p, "give either end_time or end_periods, not both (end_time is on line " + std::to_string(t.pos.line) + ")");
  if (r.get(t, c.end_time)) r.positive(t, c.end_time);
  else if (!p) r.fail_missing("", "end_time", " (or end_periods)");
}

void read_end_periods(const CaseReader& r, const CaseItem& p, Config& c) {
  double periods = 0;
  if (!r.get(p, periods)) return;
  r.positive(p, periods);
  case_key("motion", "frequency").read(r, r.item("motion", "frequency"), c); // the period
  c.end_time = periods / c.motion.frequency;
}

// A file key (motion.file, tank.mesh): its path resolved against the case file's folder, empty
// when the key is absent or empty; `file_text` is the value as given.
std::string case_file_path(const CaseReader& r, const CaseItem& file, std::string& file_text) {
  if (!r.get(file, file_text) || file_text.empty()) return {};
  fs::path f(file_text);
  if (f.is_relative()) f = fs::path(r.source()).parent_path() / f;
  std::error_code ec;
  const fs::path abs = fs::absolute(f, ec);
  return (ec ? f : abs).lexically_normal().string();
}

// The file of such a key must be a regular file with a UTF-8 path (the case's folder may not be).
void require_regular_file(const CaseReader& r, const CaseItem& file, const std::string& file_text,
                          const std::string& path) {
  std::error_code ec;
  const fs::file_type type = fs::status(path, ec).type();
  if (type != fs::file_type::regular)
    r.fail_value(file, quote(file_text),
                 (type == fs::file_type::not_found || ec
                      ? "no such file '" + printable(path) + "' (relative paths are read from the case file's folder)"
                      : "'" + printable(path) + "' is not a regular file (a device, a FIFO, a socket or a folder)"));
  if (!is_utf8(path)) r.fail_value(file, quote(file_text), "the path '" + printable(path) + "' is not valid UTF-8");
}

// A table law needs its file.
void read_motion_file(const CaseReader& r, const CaseItem& file, Config& c) {
  std::string file_text;
  c.motion.table_file = case_file_path(r, file, file_text);
  if (c.motion.law != MotionLawKind::Table) return;
  if (c.motion.table_file.empty()) r.fail_missing("motion", "file", " (required when motion.law = \"table\")");
  require_regular_file(r, file, file_text, c.motion.table_file);
}

// The axes of the rigid motion besides the vertical one, K = 0..4: x, y, roll, pitch, yaw.
constexpr sv kAxisSections[] = {"motion_x", "motion_y", "motion_roll", "motion_pitch", "motion_yaw"};
template <int K> AxisLawConfig& axis_law(Config& c) {
  if constexpr (K < 2) return c.motion.lateral[K];
  else return c.motion.rotation[K - 2];
}
template <int K> const AxisLawConfig& axis_law(const Config& c) { return axis_law<K>(const_cast<Config&>(c)); }

// motion_<axis>.file, the table of that axis's table law.
template <int K> void read_axis_file(const CaseReader& r, const CaseItem& file, Config& c) {
  AxisLawConfig& m = axis_law<K>(c);
  const sv section = kAxisSections[K];
  std::string file_text;
  m.table_file = case_file_path(r, file, file_text);
  if (m.law != AxisLawKind::Table) return;
  if (m.table_file.empty())
    r.fail_missing(section, "file", " (required when " + std::string(section) + ".law = \"table\")");
  require_regular_file(r, file, file_text, m.table_file);
}

// motion.pivot: the point a turning tank turns about, in the tank (written only then).
void read_pivot(const CaseReader& r, const CaseItem& it, Config& c) {
  for (const sv axis : {"motion_roll", "motion_pitch", "motion_yaw"}) // read before their sections: required?
    case_key(axis, "law").read(r, r.item(axis, "law"), c);
  if (!r.get(it, c.motion.pivot)) {
    if (c.motion.rotates())
      r.fail_missing("motion", "pivot", " (required when the tank turns: the point it turns about)");
    return;
  }
  if (c.motion.pivot.size() != std::size_t(c.dim))
    r.fail(it, "expected " + std::to_string(c.dim) + " numbers, the point's " + join(axis_names(c.dim), ", ") + " (m)");
  for (int a = 0; a < c.dim; ++a)
    if (!std::isfinite(c.motion.pivot[a])) r.fail(r.element(it, a), "must be finite");
}

// tank.mesh, the STL file of tank.shape = "mesh" (and only of it). Its contents are read and
// checked when the tank is built (read_stl).
void read_tank_mesh(const CaseReader& r, const CaseItem& file, Config& c) {
  std::string file_text;
  c.tank.mesh_file = case_file_path(r, file, file_text);
  if (c.tank.shape != TankShape::Mesh) {
    if (!c.tank.mesh_file.empty()) r.fail(file, "is for tank.shape = \"mesh\"");
    return;
  }
  if (c.tank.mesh_file.empty()) r.fail_missing("tank", "mesh", " (required when tank.shape = \"mesh\")");
  require_regular_file(r, file, file_text, c.tank.mesh_file);
}

void read_periodic(const CaseReader& r, const CaseItem& it, Config& c) {
  std::vector<std::string> axes;
  if (!r.get(it, axes)) return;
  const std::vector<sv> names = axis_names(c.dim);
  c.periodic = 0;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const auto a = std::find(names.begin(), names.end(), axes[k]) - names.begin();
    if (a == std::ptrdiff_t(names.size()))
      r.fail_value(r.element(it, k), quote(axes[k]),
                   "must be one of " + join(names, ", ") + " for dim = " + std::to_string(c.dim));
    c.periodic |= 1u << a;
  }
}

std::optional<std::string> write_periodic(const Config& c) {
  const std::vector<sv> names = axis_names(c.dim);
  std::string list = "[";
  for (int a = 0; a < c.dim; ++a)
    if ((c.periodic >> a) & 1u) list += (list.size() > 1 ? ", " : "") + quote(names[a]);
  return list + "]";
}

// [[tank.baffles]]: an array of tables, each a plate with its sub-keys, checked here against the
// tank read before it (the rules that need the resolution are validate's).
constexpr sv kBaffleKeys[] = {"x", "thickness", "hole_z", "hole_y"};

void read_baffles(const CaseReader& r, const CaseItem& it, Config& c) {
  c.tank.baffles.clear();
  if (!it) return;
  const toml::array* a = it.node->as_array();
  if (!a || (!a->empty() && !a->is_array_of_tables()))
    r.fail(it, "expected an array of tables ([[tank.baffles]] headers)");
  const double L = c.tank.length, W = c.tank.width, D = c.tank.height;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const CaseItem e = r.element(it, i);
    const toml::table& t = *e.node->as_table();
    auto sub = [&](sv name) {
      CaseItem s{e.key + "." + std::string(name), nullptr, e.pos};
      if (auto f = t.find(name); f != t.end()) {
        s.node = &f->second;
        if (f->first.source().begin.line > 0) s.pos = f->first.source().begin;
      }
      return s;
    };
    for (auto&& [k, v] : t)
      if (std::find(std::begin(kBaffleKeys), std::end(kBaffleKeys), k.str()) == std::end(kBaffleKeys))
        r.fail(sub(k.str()), "unknown key (known keys of a baffle: x, thickness, hole_z, hole_y)");
    BaffleConfig b;
    const CaseItem x = sub("x"), thick = sub("thickness"), hz = sub("hole_z"), hy = sub("hole_y");
    if (!r.get(x, b.x)) r.fail(e, "missing required key 'x' (the plate's mid-plane, m)");
    if (!r.get(thick, b.thickness)) r.fail(e, "missing required key 'thickness' (m)");
    r.positive(thick, b.thickness);
    r.check(x, b.x, b.x - 0.5 * b.thickness > 0 && b.x + 0.5 * b.thickness < L,
            "must leave the plate inside the tank, thickness / 2 < x < tank.length - thickness / 2 = " +
                num(L - 0.5 * b.thickness));
    if (!c.tank.baffles.empty()) {
      const BaffleConfig& before = c.tank.baffles.back();
      r.check(x, b.x, b.x - 0.5 * b.thickness > before.x + 0.5 * before.thickness,
              "must put the plate after the one before it (x = " + num(before.x) +
                  ", thickness = " + num(before.thickness) + "), apart from it");
    }
    // An opening [lo, hi] along an axis of extent `extent`.
    auto opening = [&](const CaseItem& h, std::vector<double>& out, sv axis, sv extent_key, double extent) {
      if (!r.get(h, out)) return;
      if (out.size() != 2) r.fail(h, "expected 2 numbers [" + std::string(axis) + "_lo, " + std::string(axis) + "_hi]");
      const std::string inside = " (0 <= " + std::string(axis) + "_lo < " + std::string(axis) +
                                 "_hi <= " + std::string(extent_key) + " = " + num(extent) + ")";
      r.check(r.element(h, 0), out[0], out[0] >= 0 && out[0] < extent, "must be >= 0 and < " + num(extent) + inside);
      r.check(r.element(h, 1), out[1], out[1] > out[0] && out[1] <= extent,
              "must be > " + num(out[0]) + " and <= " + num(extent) + inside);
    };
    opening(hz, b.hole_z, "z", "tank.height", D);
    if (hy && c.dim != 3) r.fail(hy, "is for dim = 3 (in 2D the opening is hole_z alone)");
    if (hy && !hz) r.fail(hy, "needs hole_z (the opening's extent in z)");
    opening(hy, b.hole_y, "y", "tank.width", W);
    c.tank.baffles.push_back(b);
  }
}

std::optional<std::string> write_baffles(const Config& c) {
  auto pair = [](const std::vector<double>& v) { return "[" + toml_float(v[0]) + ", " + toml_float(v[1]) + "]"; };
  std::string s = "[";
  for (const BaffleConfig& b : c.tank.baffles) {
    s += (s.size() > 1 ? ", " : "") + std::string("{x = ") + toml_float(b.x) +
         ", thickness = " + toml_float(b.thickness);
    if (b.hole_z.size() == 2) s += ", hole_z = " + pair(b.hole_z);
    if (b.hole_y.size() == 2) s += ", hole_y = " + pair(b.hole_y);
    s += "}";
  }
  return s + "]";
}

bool plain_box(const Config& c) { return c.tank.shape == TankShape::Box && c.tank.baffles.empty(); }

// The Config member a key sets (a member of a nested struct has no pointer-to-member of Config).
#define AT(member) \
  [](Config & c) -> auto& { return c.member; }

constexpr Range kPositive{[](double v) { return v > 0; }, "> 0"};
constexpr Range kNonNegative{[](double v) { return v >= 0; }, ">= 0"};
std::string non_empty(const std::string& s) { return s.empty() ? "must not be empty" : ""; }
std::string a_preset(const std::string& s) {
  if (find_preset(s) || s == "custom") return "";
  std::string names;
  for (const FluidPreset& f : kFluidPresets) names += quote(f.name) + ", ";
  return "must be one of " + names + "\"custom\"";
}
bool custom_fluid(const Config& c) { return c.fluid.preset == "custom"; }
constexpr sv kCustomNote = " (required when fluid.preset = \"custom\")";
constexpr sv kBlockNote = " (required when fill.block = true)";
// The preset's value unless the case gives one ("custom": Config's default).
template <double FluidPreset::*field, double FluidConfig::*out> void from_preset(Config& c) {
  if (const FluidPreset* f = find_preset(c.fluid.preset)) c.fluid.*out = f->*field;
}

// The keys of motion_<axis> (kAxisSections[K]). Written only when the tank moves along that axis:
// the effective case of every other run, which tools/validate.py keys its runs by, stays as it was.
#define AXIS(member) \
  [](Config & c) -> auto& { return axis_law<K>(c).member; }
template <int K> std::vector<CaseKey> axis_keys() {
  const sv section = kAxisSections[K];
  constexpr bool angle = K >= 2;
  constexpr Range kCycles{[](double v) { return v >= 0 && 2 * v == std::round(2 * v); },
                          "0 (to the end of the run) or a multiple of 1/2 (the tank ends at rest)"};
  std::vector<CaseKey> keys = {
      choice(section, "law", "\"rest\", \"harmonic\" or \"table\"", AXIS(law), kLateralLaws),
      real(section, "amplitude", angle ? "deg" : "m",
           angle ? "deg, harmonic: A of A (1 - cos(2 pi f (t - t_start)))"
                 : "m, harmonic: A of A (1 - cos(2 pi f (t - t_start)))",
           AXIS(amplitude)),
      real(section, "frequency", "Hz", "Hz, harmonic", AXIS(frequency), kPositive),
      real(section, "t_start", "s", "s, harmonic", AXIS(t_start), kNonNegative),
      real(section, "cycles", "periods", "periods, harmonic; 0 = to the end", AXIS(cycles), kCycles),
      {section, "file", KeyType::String, "", "table law", read_axis_file<K>,
       [](const Config& c) -> std::optional<std::string> { return quote(axis_law<K>(c).table_file); }},
      choice(section, "column",
             angle ? "\"displacement\" (deg) or \"acceleration\" (deg/s^2)" : "\"displacement\" or \"acceleration\"",
             AXIS(table_column), kColumns),
      choice(section, "after_table", "\"error\" or \"hold\"", AXIS(after_table), kTableEnds),
  };
  for (CaseKey& k : keys)
    k.write = [w = k.write](const Config& c) -> std::optional<std::string> {
      if (axis_law<K>(c).law == AxisLawKind::Rest) return std::nullopt;
      return w(c);
    };
  return keys;
}
#undef AXIS

std::vector<CaseKey> make_keys() {
  // clang-format off
  std::vector<CaseKey> keys = {
    text("", "name", "", AT(name), non_empty, {nullptr, "", [](Config& c) {
      c.name = fs::path(c.case_file).stem().string();
      if (c.name.empty()) c.name = "case";
    }}),
    integer("", "dim", "2 (x-z plane) or 3", AT(dim), {[](double v) { return v == 2 || v == 3; }, "2 or 3"}, {always, " (2 or 3)"}),
    {"", "end_time", KeyType::Float, "s", "s", read_end_time, [](const Config& c) -> std::optional<std::string> { return toml_float(c.end_time); }},
    {"", "end_periods", KeyType::Float, "periods", "", read_end_periods, [](const Config&) -> std::optional<std::string> { return {}; }},
    integer("", "threads", "OpenMP threads, 0 = runtime default", AT(threads), {[](double v) { return v >= 0; }, ">= 0 (0 = OpenMP default)"}),

    // (The comment stays the one of the first two shapes: it is part of every run's effective case,
    // which tools/validate.py keys its runs by.)
    choice("tank", "shape", "\"box\" or \"cylinder\" (inscribed in the box: L = D)", AT(tank.shape), kShapes),
    real("tank", "length", "m", "m, x extent L", AT(tank.length), kPositive),
    real("tank", "width", "m", "m, y extent W (3D only)", AT(tank.width), kPositive, {[](const Config& c) { return c.dim == 3; }, " (required when dim = 3)"}),
    real("tank", "height", "m", "m, z extent D", AT(tank.height), kPositive),
    {"tank", "baffles", KeyType::TableArray, "", "plates across the tank: x, thickness, hole_z, hole_y (m)", read_baffles, write_baffles},
    // Written only for a mesh tank: the effective case of every other tank stays as it was.
    {"tank", "mesh", KeyType::String, "", "STL file of tank.shape = \"mesh\"", read_tank_mesh, [](const Config& c) -> std::optional<std::string> {
       if (c.tank.shape != TankShape::Mesh) return std::nullopt;
       return quote(c.tank.mesh_file);
     }},

    real("fill", "height", "m", "m, liquid depth H", AT(fill.height), kPositive, {always, ""}),
    real("fill", "contact_angle", "deg", "deg", AT(fill.contact_angle), {[](double v) { return v > 0 && v <= 90; }, "in (0, 90] degrees"}),
    // The static meniscus is drawn at the box's faces: another tank's walls have none yet.
    flag("fill", "meniscus", "", AT(fill.meniscus), {nullptr, "", [](Config& c) { c.fill.meniscus = plain_box(c); }}),
    flag("fill", "block", "true: fill the box [block_min, block_max]", AT(fill.block)),
    reals("fill", "block_min", "m", "m", AT(fill.block_min), {[](const Config& c) { return c.fill.block; }, kBlockNote}),
    reals("fill", "block_max", "m", "m", AT(fill.block_max), {[](const Config& c) { return c.fill.block; }, kBlockNote}),
    // Absent: automatic (-1), resolved by packing_iterations (core/config.hpp) from keys read
    // later (walls.model); the effective case writes the resolved count.
    {"fill", "packing", KeyType::Integer, "", "iterations of the fill's packing against the walls before t = 0",
     [](const CaseReader& r, const CaseItem& it, Config& c) {
       if (r.get(it, c.fill.packing)) r.check(it, c.fill.packing, c.fill.packing >= 0, "must be >= 0");
     },
     [](const Config& c) -> std::optional<std::string> { return std::to_string(packing_iterations(c)); }},

    text("fluid", "preset", "\"water\", \"oil\" or \"custom\"", AT(fluid.preset), a_preset),
    real("fluid", "rho0", "kg/m^3", "kg/m^3", AT(fluid.rho0), kPositive, {custom_fluid, kCustomNote, from_preset<&FluidPreset::rho0, &FluidConfig::rho0>}),
    real("fluid", "nu", "m^2/s", "m^2/s", AT(fluid.nu), kNonNegative, {custom_fluid, kCustomNote, from_preset<&FluidPreset::nu, &FluidConfig::nu>}),
    real("fluid", "surface_tension", "N/m", "N/m", AT(fluid.surface_tension), kNonNegative, {nullptr, "", from_preset<&FluidPreset::surface_tension, &FluidConfig::surface_tension>}),

    integer("resolution", "N", "H / dr", AT(N), {[](double v) { return v >= 4; }, ">= 4 (N = fill.height / dr)"}, {always, ""}),

    choice("motion", "law", "\"rest\", \"constant\", \"release\", \"table\" or \"spring_mass\"", AT(motion.law), kLaws),
    real("motion", "acceleration", "m/s^2", "m/s^2 (constant law)", AT(motion.acceleration)),
    real("motion", "frequency", "Hz", "Hz (release, spring_mass)", AT(motion.frequency), kPositive),
    real("motion", "t_release", "s", "s (release, spring_mass)", AT(motion.t_release), kNonNegative),
    // spring_mass: 2 A_r = 1.14 L is the first stroke of the undamped rig (docs/motion_laws.md).
    real("motion", "amplitude", "m", "m (release, spring_mass)", AT(motion.amplitude), kNonNegative, {nullptr, "", [](Config& c) {
      if (c.motion.law == MotionLawKind::SpringMass) c.motion.amplitude = 0.057;
    }}),
    choice("motion", "envelope", "\"exponential\" or \"linear\"", AT(motion.envelope), kEnvelopes),
    real("motion", "decay_time", "s", "s (release law)", AT(motion.decay_time), kPositive),
    {"motion", "file", KeyType::String, "", "table law", read_motion_file, [](const Config& c) -> std::optional<std::string> { return quote(c.motion.table_file); }},
    choice("motion", "column", "\"displacement\" or \"acceleration\"", AT(motion.table_column), kColumns),
    choice("motion", "after_table", "table ending before end_time: \"error\" or \"hold\" (at rest)", AT(motion.after_table), kTableEnds),
    real("motion", "mass", "kg (kg/m in 2D)", "kg (kg/m in 2D), spring_mass: total moving mass, 0 = derived", AT(motion.mass), kNonNegative),
    real("motion", "mass_ratio", "", "spring_mass: total moving mass / liquid mass", AT(motion.mass_ratio), {[](double v) { return v > 1; }, "> 1 (total moving mass / liquid mass)"}),
    real("motion", "stiffness", "N/m (per m in 2D)", "N/m (per m in 2D), spring_mass, 0 = M (2 pi f0)^2", AT(motion.stiffness), kNonNegative),
    real("motion", "damping_ratio", "", "spring_mass: c = 2 zeta_s M 2 pi f0", AT(motion.damping_ratio), kNonNegative),
    real("motion", "friction", "", "spring_mass: Coulomb force F_c = friction M g", AT(motion.friction), kNonNegative),
    // Written only for a tank that turns.
    {"motion", "pivot", KeyType::FloatArray, "m", "m, the point the tank turns about (tank coordinates)", read_pivot, [](const Config& c) -> std::optional<std::string> {
       if (!c.motion.rotates()) return std::nullopt;
       std::string s = "[";
       for (const double x : c.motion.pivot) s += (s.size() > 1 ? ", " : "") + toml_float(x);
       return s + "]";
     }},

    choice("walls", "type", "\"free_slip\" or \"no_slip\"", AT(walls), kWalls, {nullptr, "", [](Config& c) {
      const FluidPreset* f = find_preset(c.fluid.preset);
      c.walls = f ? f->walls : WallType::NoSlip;
    }}),
    choice("walls", "model",
           "\"mirror\" (ghosts, a box), \"dummy\" (particles, Adami 2012) or \"image\" (moving mirror images about "
           "the nearest wall point: curved tanks without baffles)",
           AT(wall_model), kWallModels),
    {"walls", "periodic", KeyType::StringArray, "", "axes without walls", read_periodic, write_periodic},

    choice("initial", "flow", "\"rest\", \"taylor_green\", \"shear\" or \"standing_wave\"", AT(initial.flow), kFlows),
    real("initial", "amplitude", "m/s or m", "m/s (taylor_green, shear) or m (standing_wave)", AT(initial.amplitude)),

    real("scheme", "c0", "m/s", "m/s", AT(scheme.c0), kPositive),
    real("scheme", "kernel_radius", "", "l / dr, 0 = 2.7 in 3D, 4 in 2D", AT(scheme.kernel_radius), {[](double v) { return v == 0 || v > 1; }, "0 (the default: 2.7 in 3D, 4 in 2D) or > 1 (l / dr)"}),
    real("scheme", "C_S", "", "", AT(scheme.C_S), kNonNegative),
    real("scheme", "C_delta", "", "", AT(scheme.C_delta), kNonNegative),
    real("scheme", "mu_T_cap", "", "", AT(scheme.mu_T_cap), kPositive),
    real("scheme", "delta_cap", "", "", AT(scheme.delta_cap), kPositive),
    real("scheme", "R_shift", "", "", AT(scheme.R_shift), kNonNegative),
    real("scheme", "n_shift", "", "", AT(scheme.n_shift), kPositive),
    real("scheme", "U_max", "m/s", "m/s", AT(scheme.U_max), kPositive),
    flag("scheme", "shifting", "", AT(scheme.shifting)),
    flag("scheme", "density_diffusion", "", AT(scheme.density_diffusion)),
    flag("scheme", "les", "", AT(scheme.les)),
    written_after(real("scheme", "cfl_viscous", "", "", AT(scheme.cfl_viscous), kPositive), "shifting_per_step"),
    written_after(real("scheme", "cfl_acceleration", "", "", AT(scheme.cfl_acceleration), kPositive), "cfl_viscous"),
    written_after(real("scheme", "cfl_sound", "", "", AT(scheme.cfl_sound), kPositive), "cfl_acceleration"),
    written_after(real("scheme", "cfl_diffusion", "", "0 = off (eq. 10 alone)", AT(scheme.cfl_diffusion), kNonNegative), "cfl_sound"),
    flag("scheme", "ghost_tension_at_surface", "", AT(scheme.ghost_tension_at_surface)),
    flag("scheme", "wall_suction", "", AT(scheme.wall_suction)),
    // Written only when given: absent is the paper's uncut (3), -inf, which a case cannot give.
    [] {
      const CaseKey k = real("scheme", "min_pressure", "Pa", "Pa, cut of the state equation (3), a diagnostic", AT(scheme.min_pressure), {[](double v) { return v <= 0; }, "<= 0 Pa (a cut of the tension; a positive value would cut the hydrostatic pressure)"});
      return CaseKey{k.section, k.name, k.type, k.unit, k.comment, k.read, [w = k.write](const Config& c) -> std::optional<std::string> {
        if (std::isfinite(c.scheme.min_pressure)) return w(c);
        return std::nullopt;
      }};
    }(),
    flag("scheme", "no_slip_continuity", "", AT(scheme.no_slip_continuity)),
    choice("scheme", "ale_divergence", "\"sum\" (eq. 5) or \"difference\" (diagnostic)", AT(scheme.ale_divergence), kAleDivergences),
    choice("scheme", "pair_precision", "\"single\" (fast) or \"double\" (pair sums to double round-off)", AT(scheme.pair_precision), kPrecisions),
    flag("scheme", "shifting_per_step", "", AT(scheme.shifting_per_step)),
    real("scheme", "dt_max", "s", "s, 0 = none", AT(scheme.dt_max), kNonNegative),
    real("scheme", "neighbour_skin", "", "fraction of l; 0 = neighbour list rebuilt at every RK stage", AT(scheme.neighbour_skin), {[](double v) { return v >= 0 && v <= 1; }, "in [0, 1] (a fraction of l)"}),
    real("scheme", "gravity", "m/s^2", "m/s^2", AT(scheme.gravity), kNonNegative),
    real("scheme", "fs_lambda_surface", "", "", AT(scheme.fs_lambda_surface), kNonNegative),
    real("scheme", "fs_lambda_interior", "", "", AT(scheme.fs_lambda_interior), kNonNegative),
    real("scheme", "fs_lambda_freeze", "", "", AT(scheme.fs_lambda_freeze), kNonNegative),
    real("scheme", "fs_normal_angle", "deg", "deg", AT(scheme.fs_normal_angle), {[](double v) { return v > 0 && v <= 180; }, "in (0, 180] degrees"}),
    flag("scheme", "fs_freeze_outside", "", AT(scheme.fs_freeze_outside)),
    flag("scheme", "fs_keep_inward", "diagnostic: the earlier rule, not for results", AT(scheme.fs_keep_inward)),

    text("output", "directory", "", AT(output.directory), non_empty, {nullptr, "", [](Config& c) { c.output.directory = "runs/" + c.name; }}),
    real("output", "timeseries_interval", "s", "s, 0 = every step", AT(output.timeseries_interval), kNonNegative),
    real("output", "snapshot_interval", "s", "s, 0 = no snapshots", AT(output.snapshot_interval), kNonNegative),
    real("output", "progress_interval", "s", "s of wall time", AT(output.progress_interval), kPositive),
    real("output", "checkpoint_interval", "s", "s of simulated time, 0 = none", AT(output.checkpoint_interval), kNonNegative),
    real("output", "checkpoint_wall_interval", "s", "s of wall time, 0 = none", AT(output.checkpoint_wall_interval), kNonNegative),
    flag("output", "particle_powers", "snapshots carry per-particle powers", AT(output.particle_powers)),
  };
  // clang-format on
  // The lateral laws' sections, right after [motion].
  auto at = std::find_if(keys.begin(), keys.end(), [](const CaseKey& k) { return k.section == "walls"; });
  for (std::vector<CaseKey> axis : {axis_keys<0>(), axis_keys<1>(), axis_keys<2>(), axis_keys<3>(), axis_keys<4>()}) {
    at = keys.insert(at, axis.begin(), axis.end());
    at += static_cast<std::ptrdiff_t>(axis.size());
  }

  return keys;
}
#undef AT

} // namespace

bool always(const Config&) { return true; }

std::string_view key_type_name(KeyType t) {
  // In the order of KeyType.
  constexpr std::string_view names[] = {"float",          "integer",          "boolean",        "string",
                                        "array of float", "array of strings", "array of tables"};
  return names[static_cast<int>(t)];
}

const std::vector<CaseKey>& case_keys() {
  static const std::vector<CaseKey> keys = make_keys();
  return keys;
}

const CaseKey& case_key(std::string_view section, std::string_view name) {
  for (const CaseKey& k : case_keys())
    if (k.section == section && k.name == name) return k;
  throw std::logic_error("no case key '" + std::string(section) + "." + std::string(name) + "'");
}

const std::vector<std::string_view>& case_sections() {
  static const std::vector<std::string_view> sections = [] {
    std::vector<std::string_view> s;
    for (const CaseKey& k : case_keys())
      if (std::find(s.begin(), s.end(), k.section) == s.end()) s.push_back(k.section);
    return s;
  }();
  return sections;
}

const std::vector<std::string_view>& case_key_names(std::string_view section) {
  static const std::map<std::string_view, std::vector<std::string_view>> names = [] {
    std::map<std::string_view, std::vector<std::string_view>> m;
    for (const CaseKey& k : case_keys()) m[k.section].push_back(k.name);
    return m;
  }();
  static const std::vector<std::string_view> none;
  const auto f = names.find(section);
  return f == names.end() ? none : f->second;
}

std::vector<CaseProblem> validate(const Config& c) {
  if (c.dim != 2 && c.dim != 3) return {{"dim", std::to_string(c.dim), "must be 2 or 3"}}; // a Config built in code
  const std::vector<sv> axis = axis_names(c.dim);
  const std::vector<double> extent = extents(c);
  if (c.fill.height > c.tank.height)
    return {{"fill.height", num(c.fill.height),
             "must be <= tank.height = " + num(c.tank.height) + " (the liquid must fit in the tank)"}};

  if (c.fill.block) {
    const std::vector<sv> extent_key = c.dim == 3 ? std::vector<sv>{"tank.length", "tank.width", "tank.height"}
                                                  : std::vector<sv>{"tank.length", "tank.height"};
    const std::string expect =
        "expected " + std::to_string(c.dim) + " numbers (" + join(axis, ", ") + ") for dim = " + std::to_string(c.dim);
    const auto dim = static_cast<std::size_t>(c.dim);
    if (c.fill.block_min.size() != dim)
      return {{"fill.block_min", "", expect + ", got " + std::to_string(c.fill.block_min.size())}};
    if (c.fill.block_max.size() != dim)
      return {{"fill.block_max", "", expect + ", got " + std::to_string(c.fill.block_max.size())}};
    for (std::size_t k = 0; k < extent.size(); ++k) {
      const std::string inside = " (the block must lie inside the tank, 0 <= " + std::string(axis[k]) +
                                 " <= " + std::string(extent_key[k]) + " = " + num(extent[k]) + ")";
      const double lo = c.fill.block_min[k], hi = c.fill.block_max[k];
      const std::string at = "[" + std::to_string(k) + "]";
      if (!(lo >= 0)) return {{"fill.block_min" + at, num(lo), "must be >= 0" + inside}};
      if (!(hi <= extent[k])) return {{"fill.block_max" + at, num(hi), "must be <= " + num(extent[k]) + inside}};
      if (!(hi > lo)) return {{"fill.block_max" + at, num(hi), "must be > fill.block_min" + at + " = " + num(lo)}};
    }
  }

  // The packing closes the liquid by a flat surface at H (particles/packing.hpp).
  if (c.fill.packing > 0 && (c.fill.block || c.fill.meniscus))
    return {{"fill.packing", std::to_string(c.fill.packing),
             std::string("needs a layer with a flat surface (not fill.") + (c.fill.block ? "block" : "meniscus") +
                 " = true): the packing closes the liquid by its surface at fill.height"}};

  // The packing's sums see no plate: the two sides of a baffle would pack against each other.
  if (c.fill.packing > 0 && !c.tank.baffles.empty())
    return {{"fill.packing", std::to_string(c.fill.packing),
             "does not see baffles (tank.baffles): the two sides of a plate would pack against each other; "
             "use fill.packing = 0 and put the plates' faces half a spacing from the lattice"}};

  // Periodic axes: the liquid must fill the period with a whole number of lattice spacings.
  for (int a = 0; a < c.dim; ++a) {
    if (!((c.periodic >> a) & 1u)) continue;
    const std::string name(axis[a]);
    const double cells = extent[a] / c.dr();
    if (std::abs(cells - std::round(cells)) > 1e-6 * cells)
      return {{"walls.periodic", quote(name),
               "the period " + num(extent[a]) + " m is not a whole number of spacings dr = " + num(c.dr()) + " m (" +
                   num(cells) + "); change resolution.N or the tank size"}};
    const bool vertical = a == c.dim - 1;
    const double lo = c.fill.block ? c.fill.block_min[a] : 0.0;
    const double hi = c.fill.block ? c.fill.block_max[a] : (vertical ? c.fill.height : extent[a]);
    if (lo > 1e-9 * extent[a] || hi < extent[a] * (1 - 1e-9))
      return {{"walls.periodic", quote(name),
               "the liquid must fill the whole period along " + name + " (fill from 0 to " + num(extent[a]) + " m)"}};
    if (vertical && c.fill.meniscus && !c.fill.block)
      return {{"walls.periodic", quote(name), "needs fill.meniscus = false"}};
  }

  // Shapes other than the plain box (tank.shape, tank.baffles).
  const TankConfig& tank = c.tank;
  if (tank.shape == TankShape::Cylinder) {
    if (std::abs(tank.length - tank.height) > 1e-12 * tank.length)
      return {{"tank.height", num(tank.height),
               "must equal tank.length = " + num(tank.length) +
                   " for tank.shape = \"cylinder\" (both are the cylinder's diameter)"},
              {"tank.shape", "\"cylinder\"", "needs tank.height = tank.length (the diameter)"}};
  }
  if (tank.shape == TankShape::Mesh) {
    if (c.dim != 3) return {{"tank.shape", "\"mesh\"", "a mesh tank is 3D: needs dim = 3"}};
    if (!tank.baffles.empty())
      return {
          {"tank.baffles", "", "baffles need tank.shape = \"box\" or \"cylinder\" (a mesh tank has its own walls)"}};
  }
  if (!plain_box(c)) {
    const char* shape_name = tank.shape == TankShape::Cylinder ? "\"cylinder\"" : "\"mesh\"";
    const CaseProblem shape =
        tank.shape != TankShape::Box ? CaseProblem{"tank.shape", shape_name, ""} : CaseProblem{"tank.baffles", "", ""};
    const std::string what = tank.shape != TankShape::Box ? "tank.shape = " + std::string(shape_name) : "tank.baffles";
    const bool images_refused =
        !tank.baffles.empty() &&
        (tank.shape == TankShape::Cylinder || std::any_of(tank.baffles.begin(), tank.baffles.end(),
                                                          [](const BaffleConfig& b) { return !b.hole_z.empty(); }));
    auto both = [&](CaseProblem first, const std::string& rule) {
      first.rule = rule;
      CaseProblem second = shape;
      second.rule = rule;
      return std::vector<CaseProblem>{first, second};
    };
    if (c.wall_model == WallModelKind::Mirror)
      return both({"walls.model", "\"mirror\"", ""}, "mirror ghosts need the plane walls of a box: " + what +
                                                         " needs walls.model = \"dummy\"" +
                                                         (images_refused ? "" : " or \"image\""));
    if (c.wall_model == WallModelKind::Image && images_refused)
      return both({"walls.model", "\"image\"", ""},
                  "moving images serve baffles without an opening (hole_z) in a box only (an opening's rim is a "
                  "convex edge, which mirrors nothing: docs/notes/wall_models.md): these tank.baffles need "
                  "walls.model = \"dummy\"");
    if (c.fill.meniscus && !c.fill.block)
      return both({"fill.meniscus", "true", ""},
                  "the static meniscus is drawn at the box's faces only: " + what + " needs fill.meniscus = false");
    if (c.periodic) return both({"walls.periodic", "", ""}, what + " has no periodic axes");
    // A plate thinner than the lattice spacing along x may hold no wall particle (DummyWalls puts
    // them on the fill lattice), and the liquid would go through it.
    const double s = tank.length / std::max(1.0, std::round(tank.length / c.dr()));
    for (std::size_t k = 0; k < tank.baffles.size(); ++k)
      if (!(tank.baffles[k].thickness > s))
        return {{"tank.baffles[" + std::to_string(k) + "].thickness", num(tank.baffles[k].thickness),
                 "must be > the lattice spacing along x, " + num(s) + " m at resolution.N = " + std::to_string(c.N) +
                     " (a thinner plate may hold no wall particle): raise the thickness or resolution.N"}};
  }

  if (c.wall_model == WallModelKind::Dummy && c.periodic)
    return {{"walls.model", "\"dummy\"", "dummy walls do not handle walls.periodic yet: use \"mirror\""}};
  if (c.wall_model == WallModelKind::Image && c.periodic)
    return {{"walls.model", "\"image\"", "moving images do not handle walls.periodic: use \"mirror\""}};

  const MotionConfig& m = c.motion;
  if (m.mass > 0 && m.stiffness > 0)
    return {{"motion.stiffness", "",
             "give motion.mass or motion.stiffness, not both (the other follows from motion.frequency)"}};

  for (int k = 0; k < 3; ++k) {
    if (m.rotation[k].law == AxisLawKind::Rest) continue;
    const std::string key = std::string(kAxisSections[k + 2]) + ".law";
    const std::string law = m.rotation[k].law == AxisLawKind::Harmonic ? "\"harmonic\"" : "\"table\"";
    if (k != 1 && c.dim != 3) return {{key, law, "is for dim = 3 (a 2D tank turns about y only: motion_pitch)"}};
    if (m.law == MotionLawKind::SpringMass)
      return {{key, law, "a spring-mounted tank moves vertically only: give motion.law another law, or no rotation"}};
    if (c.periodic) return {{key, law, "a tank that turns has no periodic axes"}};
  }
  for (int k = 0; k < 2; ++k) {
    if (m.lateral[k].law == AxisLawKind::Rest) continue;
    const std::string key = k == 0 ? "motion_x.law" : "motion_y.law";
    const std::string law = m.lateral[k].law == AxisLawKind::Harmonic ? "\"harmonic\"" : "\"table\"";
    if (k == 1 && c.dim != 3) return {{key, law, "is for dim = 3 (a 2D tank moves in x and z)"}};
    if (m.law == MotionLawKind::SpringMass)
      return {
          {key, law, "a spring-mounted tank moves vertically only: give motion.law another law, or no lateral law"}};
    if ((c.periodic >> k) & 1u)
      return {{key, law, std::string("the tank cannot translate along its periodic axis ") + (k == 0 ? "x" : "y")}};
  }

  const SchemeConfig& s = c.scheme;
  if (std::isfinite(s.min_pressure) && !s.wall_suction) // finite: given
    return {{"scheme.min_pressure", num(s.min_pressure),
             "and scheme.wall_suction = false are two different cuts of the wall tension: give one"}};
  if (s.fs_lambda_surface > s.fs_lambda_interior)
    return {{"scheme.fs_lambda_interior", num(s.fs_lambda_interior),
             "must be >= scheme.fs_lambda_surface = " + num(s.fs_lambda_surface)},
            {"scheme.fs_lambda_surface", num(s.fs_lambda_surface),
             "must be <= scheme.fs_lambda_interior = " + num(s.fs_lambda_interior)}};
  if (((c.periodic >> (c.dim - 1)) & 1u) && (s.gravity != 0 || m.law != MotionLawKind::Rest))
    return {{"walls.periodic", "",
             "a periodic z axis needs scheme.gravity = 0 and motion.law = \"rest\" (no weight along a period)"}};

  // The Taylor-Green field is continued exactly by periodic copies and by free-slip mirrors alike.
  const unsigned xz = 1u | (1u << (c.dim - 1));
  if (c.initial.flow == InitialFlow::Shear && (c.periodic & xz) != xz)
    return {{"initial.flow", "\"shear\"", "needs walls.periodic = [\"x\", \"z\"] (the flow is periodic in x and z)"}};
  if (c.initial.flow == InitialFlow::TaylorGreen && std::abs(c.tank.length - c.tank.height) > 1e-12 * c.tank.length)
    return {{"initial.flow", "\"taylor_green\"", "needs a square box: tank.length = tank.height"}};
  return {};
}

} // namespace sloshsph
