#include "io/snapshot.hpp"

#include "io/hdf5_util.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

namespace sloshsph {

namespace {

namespace fs = std::filesystem;
using namespace h5util;

constexpr const char* kXdmfName = "snapshots.xdmf";

bool is_identifier(std::string_view s) {
  if (s.empty()) return false;
  const auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(s.front())) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) { return alpha(c) || digit(c); });
}

// ---------------------------------------------------------------------------------------------- XML

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

const char* attribute_type(int components) {
  switch (components) {
    case 1:
      return "Scalar";
    case 3:
      return "Vector";
    default:
      return "Tensor";
  }
}

std::string dimensions(std::size_t n, int components) {
  return components == 1 ? fmt::format("{}", n) : fmt::format("{} {}", n, components);
}

std::string data_item(const std::string& file, const std::string& dataset, std::size_t n, int components,
                      bool integer) {
  return fmt::format(R"(<DataItem Dimensions="{}" NumberType="{}" Precision="8" Format="HDF">{}:/{}</DataItem>)",
                     dimensions(n, components), integer ? "Int" : "Float", xml_escape(file), dataset);
}

std::string xdmf_text(int dim, const std::vector<SnapshotRecord>& records) {
  std::string x;
  x += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  x += "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n";
  x += "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n";
  x += "  <Domain>\n";
  x += "    <Information Name=\"writer\" Value=\"sloshsph SnapshotWriter\"/>\n";
  x += fmt::format("    <Information Name=\"dim\" Value=\"{}\"/>\n", dim);
  x += "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const SnapshotRecord& r : records) {
    x += fmt::format("      <Grid Name=\"snap_{:06d}\" GridType=\"Uniform\">\n", r.index);
    x += fmt::format("        <Time Value=\"{}\"/>\n", r.time); // shortest text that reads back exactly
    x += fmt::format("        <Information Name=\"index\" Value=\"{}\"/>\n", r.index);
    x += fmt::format("        <Information Name=\"step\" Value=\"{}\"/>\n", r.step);
    // The explicit connectivity matters: without it the Xdmf3 readers of ParaView build no cells at all
    // (points only, which the Surface and Points representations do not draw).
    x += fmt::format("        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\">\n",
                     r.n);
    x += fmt::format("          {}\n", data_item(r.file, "connectivity", r.n, 1, true));
    x += "        </Topology>\n";
    x += "        <Geometry GeometryType=\"XYZ\">\n";
    x += fmt::format("          {}\n", data_item(r.file, "position", r.n, 3, false));
    x += "        </Geometry>\n";
    for (const SnapshotArray& a : r.arrays) {
      x += fmt::format("        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n", a.name,
                       attribute_type(a.components));
      x += fmt::format("          {}\n", data_item(r.file, a.name, r.n, a.components, a.integer));
      x += "        </Attribute>\n";
    }
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n";
  x += "  </Domain>\n";
  x += "</Xdmf>\n";
  return x;
}

struct XmlElement {
  std::string tag;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;
  std::vector<XmlElement> children;

  const std::string* attribute(std::string_view name) const {
    for (const auto& [k, v] : attributes)
      if (k == name) return &v;
    return nullptr;
  }
};

// A small XML reader, enough for the files this writer produces (and hand-edited variants of them):
// elements, attributes, text, comments, CDATA, processing instructions, a DOCTYPE with an internal subset.
class XmlParser {
 public:
  XmlParser(const std::string& text, const std::string& file) : s_(text), file_(file) {}

  XmlElement parse() {
    skip_misc();
    if (!starts_with("<")) fail("no root element");
    XmlElement root = element(0);
    skip_misc();
    if (p_ != s_.size()) fail("text after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(std::string_view why) const {
    throw std::runtime_error(fmt::format("'{}' is not valid XML (byte {}): {}", file_, p_, why));
  }
  bool starts_with(std::string_view t) const { return std::string_view(s_).substr(p_).substr(0, t.size()) == t; }
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  static bool is_name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == ':' ||
           c == '-' || c == '.' || static_cast<unsigned char>(c) >= 0x80;
  }
  void skip_ws() {
    while (p_ < s_.size() && is_space(s_[p_])) ++p_;
  }
  void skip_past(std::string_view t) {
    const std::size_t q = s_.find(t, p_);
    if (q == std::string::npos) fail(fmt::format("missing '{}'", t));
    p_ = q + t.size();
  }
  void skip_doctype() {
    p_ += 9; // <!DOCTYPE
    int depth = 0;
    char quote = 0;
    while (p_ < s_.size()) {
      const char c = s_[p_++];
      if (quote != 0) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '[') {
        ++depth;
      } else if (c == ']') {
        --depth;
      } else if (c == '>' && depth <= 0) {
        return;
      }
    }
    fail("unterminated DOCTYPE");
  }
  void skip_misc() {
    for (;;) {
      skip_ws();
      if (starts_with("<?")) {
        skip_past("?>");
      } else if (starts_with("<!--")) {
        skip_past("-->");
      } else if (starts_with("<!DOCTYPE")) {
        skip_doctype();
      } else {
        return;
      }
    }
  }
  std::string name() {
    const std::size_t b = p_;
    while (p_ < s_.size() && is_name_char(s_[p_])) ++p_;
    if (b == p_) fail("expected a name");
    return s_.substr(b, p_ - b);
  }
  static void append_utf8(std::string& out, unsigned long cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }
  std::string decode(std::string_view raw) const {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const std::size_t semi = raw.find(';', i);
      if (semi == std::string_view::npos) fail("unterminated entity");
      const std::string_view ent = raw.substr(i + 1, semi - i - 1);
      if (ent == "amp") out += '&';
      else if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else if (ent.size() > 1 && ent[0] == '#') {
        const bool hex = ent[1] == 'x' || ent[1] == 'X';
        const std::string_view digits = ent.substr(hex ? 2 : 1);
        unsigned long cp = 0;
        const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), cp, hex ? 16 : 10);
        if (ec != std::errc() || ptr != digits.data() + digits.size() || digits.empty() || cp > 0x10FFFF)
          fail("bad character reference");
        append_utf8(out, cp);
      } else {
        fail(fmt::format("unknown entity '&{};'", ent));
      }
      i = semi;
    }
    return out;
  }
  XmlElement element(int depth) {
    if (depth > 64) fail("elements nested too deeply");
    ++p_; // '<'
    XmlElement e;
    e.tag = name();
    for (;;) {
      skip_ws();
      if (starts_with("/>")) {
        p_ += 2;
        return e;
      }
      if (starts_with(">")) {
        ++p_;
        break;
      }
      std::string key = name();
      skip_ws();
      if (!starts_with("=")) fail(fmt::format("expected '=' after attribute '{}'", key));
      ++p_;
      skip_ws();
      if (p_ >= s_.size() || (s_[p_] != '"' && s_[p_] != '\'')) fail("expected a quoted attribute value");
      const char quote = s_[p_++];
      const std::size_t end = s_.find(quote, p_);
      if (end == std::string::npos) fail("unterminated attribute value");
      e.attributes.emplace_back(std::move(key), decode(std::string_view(s_).substr(p_, end - p_)));
      p_ = end + 1;
    }
    for (;;) {
      if (p_ >= s_.size()) fail(fmt::format("<{}> is not closed", e.tag));
      if (starts_with("</")) {
        p_ += 2;
        const std::string closing = name();
        if (closing != e.tag) fail(fmt::format("</{}> closes <{}>", closing, e.tag));
        skip_ws();
        if (!starts_with(">")) fail("expected '>'");
        ++p_;
        return e;
      }
      if (starts_with("<!--")) {
        skip_past("-->");
      } else if (starts_with("<![CDATA[")) {
        p_ += 9;
        const std::size_t end = s_.find("]]>", p_);
        if (end == std::string::npos) fail("unterminated CDATA");
        e.text.append(s_, p_, end - p_);
        p_ = end + 3;
      } else if (starts_with("<?")) {
        skip_past("?>");
      } else if (starts_with("<")) {
        e.children.push_back(element(depth + 1));
      } else {
        std::size_t end = s_.find('<', p_);
        if (end == std::string::npos) end = s_.size();
        e.text += decode(std::string_view(s_).substr(p_, end - p_));
        p_ = end;
      }
    }
  }

  const std::string& s_;
  const std::string& file_;
  std::size_t p_ = 0;
};

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

template <class T> T parse_number(std::string_view text, const std::string& file, std::string_view what) {
  const std::string_view t = trim(text);
  T value{};
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size())
    throw std::runtime_error(fmt::format("'{}': {} '{}' is not a number", file, what, text));
  return value;
}

const std::string& require_attribute(const XmlElement& e, std::string_view name, const std::string& file) {
  const std::string* v = e.attribute(name);
  if (v == nullptr) throw std::runtime_error(fmt::format("'{}': <{}> has no attribute {}", file, e.tag, name));
  return *v;
}

const XmlElement* find_child(const XmlElement& e, std::string_view tag) {
  for (const XmlElement& c : e.children)
    if (c.tag == tag) return &c;
  return nullptr;
}

const std::string* information(const XmlElement& e, std::string_view name) {
  for (const XmlElement& c : e.children)
    if (c.tag == "Information") {
      const std::string* n = c.attribute("Name");
      if (n != nullptr && *n == name) return c.attribute("Value");
    }
  return nullptr;
}

// "snap_000001.h5:/velocity" -> {"snap_000001.h5", "velocity"}
std::pair<std::string, std::string> split_hdf_reference(std::string_view text, const std::string& file) {
  const std::string_view t = trim(text);
  const std::size_t colon = t.rfind(":/");
  if (colon == std::string_view::npos || colon == 0)
    throw std::runtime_error(fmt::format("'{}': '{}' is not an HDF5 reference file:/dataset", file, t));
  return {std::string(t.substr(0, colon)), std::string(t.substr(colon + 2))};
}

// The DataItem of a Geometry or Attribute: components (1 for "n", c for "n c") after checking n.
int data_item_components(const XmlElement& parent, std::size_t n, const std::string& file,
                         const XmlElement** item_out) {
  const XmlElement* item = find_child(parent, "DataItem");
  if (item == nullptr) throw std::runtime_error(fmt::format("'{}': <{}> has no DataItem", file, parent.tag));
  std::istringstream dims(require_attribute(*item, "Dimensions", file));
  std::vector<std::string> tokens{std::istream_iterator<std::string>(dims), std::istream_iterator<std::string>()};
  if (tokens.empty() || tokens.size() > 2)
    throw std::runtime_error(fmt::format("'{}': unexpected DataItem Dimensions in <{}>", file, parent.tag));
  if (parse_number<std::size_t>(tokens[0], file, "DataItem Dimensions") != n)
    throw std::runtime_error(
        fmt::format("'{}': DataItem Dimensions '{}' do not match {} particles", file, tokens[0], n));
  *item_out = item;
  return tokens.size() == 1 ? 1 : parse_number<int>(tokens[1], file, "DataItem Dimensions");
}

} // namespace

// ---------------------------------------------------------------------------------------------- writer

std::string SnapshotWriter::file_name(int index) { return fmt::format("snap_{:06d}.h5", index); }

std::string SnapshotWriter::xdmf_path() const { return (fs::path(directory_) / kXdmfName).string(); }

SnapshotWriter::SnapshotWriter(const std::string& directory, int dim) : directory_(directory), dim_(dim) {
  if (dim != 2 && dim != 3)
    throw std::invalid_argument(fmt::format("snapshot writer '{}': dim must be 2 or 3, not {}", directory, dim));
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec || !fs::is_directory(directory_))
    throw std::runtime_error(fmt::format("cannot create the snapshot directory '{}': {}", directory_,
                                         ec ? ec.message() : std::string("not a directory")));
  const std::string xdmf = xdmf_path();
  if (fs::exists(xdmf, ec)) {
    SnapshotIndex index = read_index(xdmf);
    if (index.dim != dim_)
      throw std::runtime_error(
          fmt::format("'{}' holds {}D snapshots; this run writes {}D ones", xdmf, index.dim, dim_));
    records_ = std::move(index.records);
  }
}

void SnapshotWriter::set_compression(int gzip_level) {
  if (gzip_level < 0 || gzip_level > 9)
    throw std::invalid_argument(
        fmt::format("snapshot writer '{}': gzip level {} is not in 0..9", directory_, gzip_level));
  gzip_level_ = gzip_level;
}

void SnapshotWriter::write(int index, double time, long step, std::size_t n, const double* position3,
                           const std::vector<SnapshotField>& fields, const std::vector<SnapshotIntField>& int_fields) {
  const std::string name = file_name(index);
  const std::string path = (fs::path(directory_) / name).string();
  const auto invalid = [&](const std::string& why) {
    return std::invalid_argument(fmt::format("snapshot '{}': {}", path, why));
  };
  if (index < 0) throw invalid(fmt::format("index {} is negative", index));
  if (n > 0 && position3 == nullptr) throw invalid("no position data");

  std::set<std::string> names{"position", "connectivity"};
  const auto check_name = [&](const std::string& field) {
    if (!is_identifier(field))
      throw invalid(fmt::format("field name '{}' is not of the form [A-Za-z_][A-Za-z0-9_]*", field));
    if (!names.insert(field).second)
      throw invalid(field == "position" || field == "connectivity"
                        ? fmt::format("'{}' is a reserved dataset name", field)
                        : fmt::format("duplicate field '{}'", field));
  };
  for (const SnapshotField& f : fields) {
    check_name(f.name);
    if (f.components == 2)
      throw invalid(fmt::format("field '{}' has 2 components: pad 2D vectors to 3 (y = 0)", f.name));
    if (f.components != 1 && f.components != 3 && f.components != 9)
      throw invalid(fmt::format("field '{}' has {} components; 1, 3 or 9 are accepted", f.name, f.components));
    if (n > 0 && f.data == nullptr) throw invalid(fmt::format("field '{}' has no data", f.name));
  }
  for (const SnapshotIntField& f : int_fields) {
    check_name(f.name);
    if (n > 0 && f.data == nullptr) throw invalid(fmt::format("field '{}' has no data", f.name));
  }

  // The file is written under a temporary name and renamed when complete: a crash never leaves a partial
  // snap_*.h5 behind under its real name.
  const std::string tmp = path + ".tmp";
  try {
    H5Quiet quiet;
    const H5Check c{tmp};
    H5Id file(c.id(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "creating the file", ""), H5Fclose);
    write_dataset(c, file.get(), "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, position3, n, 3, gzip_level_);
    {
      std::vector<std::int64_t> vertices(n);
      for (std::size_t i = 0; i < n; ++i) vertices[i] = static_cast<std::int64_t>(i);
      write_dataset(c, file.get(), "connectivity", H5T_STD_I64LE, H5T_NATIVE_INT64, vertices.data(), n, 1, gzip_level_);
    }
    for (const SnapshotField& f : fields)
      write_dataset(c, file.get(), f.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, f.data, n, f.components, gzip_level_);
    for (const SnapshotIntField& f : int_fields)
      write_dataset(c, file.get(), f.name, H5T_STD_I64LE, H5T_NATIVE_INT64, f.data, n, 1, gzip_level_);
    {
      H5Id root(c.id(H5Gopen2(file.get(), "/", H5P_DEFAULT), "opening", "group '/'"), H5Gclose);
      const std::int64_t step64 = step;
      const std::int64_t index64 = index;
      const std::int32_t dim32 = dim_;
      write_scalar_attribute(c, root.get(), "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time);
      write_scalar_attribute(c, root.get(), "step", H5T_STD_I64LE, H5T_NATIVE_INT64, &step64);
      write_scalar_attribute(c, root.get(), "index", H5T_STD_I64LE, H5T_NATIVE_INT64, &index64);
      write_scalar_attribute(c, root.get(), "dim", H5T_STD_I32LE, H5T_NATIVE_INT32, &dim32);
      c.ok(root.close(), "closing", "group '/'");
    }
    c.ok(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "flushing the file", "");
    c.ok(file.close(), "closing the file", "");
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", tmp, path, ec.message()));
  }

  SnapshotRecord record;
  record.index = index;
  record.time = time;
  record.step = step;
  record.file = name;
  record.n = n;
  for (const SnapshotField& f : fields) record.arrays.push_back({f.name, f.components, false});
  for (const SnapshotIntField& f : int_fields) record.arrays.push_back({f.name, 1, true});
  // Records at or after this index belong to a run that is being redone from an earlier checkpoint.
  std::erase_if(records_, [&](const SnapshotRecord& r) { return r.index >= index; });
  records_.push_back(std::move(record));
  write_xdmf();
}

void SnapshotWriter::write_xdmf() const { write_file_atomically(xdmf_path(), xdmf_text(dim_, records_)); }

SnapshotIndex SnapshotWriter::read_index(const std::string& xdmf_path) {
  std::string text;
  {
    std::ifstream in(xdmf_path, std::ios::binary);
    if (!in) throw std::runtime_error(fmt::format("cannot open the snapshot index '{}'", xdmf_path));
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) throw std::runtime_error(fmt::format("cannot read the snapshot index '{}'", xdmf_path));
  }
  const XmlElement root = XmlParser(text, xdmf_path).parse();
  const auto bad = [&](const std::string& why) {
    return std::runtime_error(fmt::format("'{}' is not a sloshsph snapshot index: {}", xdmf_path, why));
  };
  if (root.tag != "Xdmf") throw bad("the root element is not <Xdmf>");
  const XmlElement* domain = find_child(root, "Domain");
  if (domain == nullptr) throw bad("no <Domain>");

  SnapshotIndex index;
  const std::string* dim = information(*domain, "dim");
  if (dim == nullptr) throw bad("no <Information Name=\"dim\">");
  index.dim = parse_number<int>(*dim, xdmf_path, "dim");

  const XmlElement* collection = nullptr;
  for (const XmlElement& c : domain->children) {
    const std::string* type = c.attribute("GridType");
    if (c.tag == "Grid" && type != nullptr && *type == "Collection") collection = &c;
  }
  if (collection == nullptr) throw bad("no temporal collection <Grid GridType=\"Collection\">");

  for (const XmlElement& g : collection->children) {
    if (g.tag != "Grid") continue;
    SnapshotRecord r;
    const XmlElement* time = find_child(g, "Time");
    if (time == nullptr) throw bad("a snapshot grid has no <Time>");
    r.time = parse_number<double>(require_attribute(*time, "Value", xdmf_path), xdmf_path, "Time Value");
    const std::string* idx = information(g, "index");
    const std::string* step = information(g, "step");
    if (idx == nullptr || step == nullptr) throw bad("a snapshot grid has no index or step <Information>");
    r.index = parse_number<int>(*idx, xdmf_path, "index");
    r.step = parse_number<long>(*step, xdmf_path, "step");
    const XmlElement* topology = find_child(g, "Topology");
    if (topology == nullptr) throw bad("a snapshot grid has no <Topology>");
    r.n = parse_number<std::size_t>(require_attribute(*topology, "NumberOfElements", xdmf_path), xdmf_path,
                                    "NumberOfElements");
    const XmlElement* geometry = find_child(g, "Geometry");
    if (geometry == nullptr) throw bad("a snapshot grid has no <Geometry>");
    const XmlElement* item = nullptr;
    if (data_item_components(*geometry, r.n, xdmf_path, &item) != 3) throw bad("the geometry is not n x 3");
    r.file = split_hdf_reference(item->text, xdmf_path).first;
    for (const XmlElement& a : g.children) {
      if (a.tag != "Attribute") continue;
      SnapshotArray array;
      array.name = require_attribute(a, "Name", xdmf_path);
      array.components = data_item_components(a, r.n, xdmf_path, &item);
      const std::string* type = item->attribute("NumberType");
      if (type == nullptr) type = item->attribute("DataType");
      array.integer = type != nullptr && (*type == "Int" || *type == "UInt");
      r.arrays.push_back(std::move(array));
    }
    index.records.push_back(std::move(r));
  }
  std::sort(index.records.begin(), index.records.end(),
            [](const SnapshotRecord& a, const SnapshotRecord& b) { return a.index < b.index; });
  return index;
}

} // namespace sloshsph
