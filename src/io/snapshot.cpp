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
#include <pugixml.hpp>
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

std::string require_attribute(pugi::xml_node e, const char* name, const std::string& file) {
  const pugi::xml_attribute a = e.attribute(name);
  if (!a) throw std::runtime_error(fmt::format("'{}': <{}> has no attribute {}", file, e.name(), name));
  return a.value();
}

// The Value of the child <Information Name="name" Value="..."/>, or nullptr.
const char* information(pugi::xml_node e, const char* name) {
  const pugi::xml_node info = e.find_child_by_attribute("Information", "Name", name);
  const pugi::xml_attribute v = info.attribute("Value");
  return v ? v.value() : nullptr;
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
int data_item_components(pugi::xml_node parent, std::size_t n, const std::string& file, pugi::xml_node* item_out) {
  const pugi::xml_node item = parent.child("DataItem");
  if (!item) throw std::runtime_error(fmt::format("'{}': <{}> has no DataItem", file, parent.name()));
  std::istringstream dims(require_attribute(item, "Dimensions", file));
  std::vector<std::string> tokens{std::istream_iterator<std::string>(dims), std::istream_iterator<std::string>()};
  if (tokens.empty() || tokens.size() > 2)
    throw std::runtime_error(fmt::format("'{}': unexpected DataItem Dimensions in <{}>", file, parent.name()));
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

SnapshotWriter::SnapshotWriter(const std::string& directory, int dim, FileGroup group)
    : directory_(directory), dim_(dim), group_(group) {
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

void SnapshotWriter::write(int index, double time, long step, Rows rows, const double* position3,
                           const std::vector<SnapshotField>& fields, const std::vector<SnapshotIntField>& int_fields) {
  const std::size_t n = rows.total, mine = rows.count;
  const std::string name = file_name(index);
  const std::string path = (fs::path(directory_) / name).string();
  const auto invalid = [&](const std::string& why) {
    return std::invalid_argument(fmt::format("snapshot '{}': {}", path, why));
  };
  if (index < 0) throw invalid(fmt::format("index {} is negative", index));
  if (mine > 0 && position3 == nullptr) throw invalid("no position data");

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
    if (mine > 0 && f.data == nullptr) throw invalid(fmt::format("field '{}' has no data", f.name));
  }
  for (const SnapshotIntField& f : int_fields) {
    check_name(f.name);
    if (mine > 0 && f.data == nullptr) throw invalid(fmt::format("field '{}' has no data", f.name));
  }

  // The file is written under a temporary name and renamed when complete: a crash never leaves a partial
  // snap_*.h5 behind under its real name. In a group rank 0 renames it once all have closed it.
  const FileGroup& g = group_;
  const auto write_file = [&](const std::string& tmp) {
    H5Quiet quiet;
    const H5Check c{tmp};
    H5Id file = create_file(c, tmp, "creating the file", g);
    write_dataset(c, file.get(), "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, position3, rows, 3, gzip_level_, g);
    {
      std::vector<std::int64_t> vertices(mine);
      for (std::size_t i = 0; i < mine; ++i) vertices[i] = static_cast<std::int64_t>(rows.offset + i);
      write_dataset(c, file.get(), "connectivity", H5T_STD_I64LE, H5T_NATIVE_INT64, vertices.data(), rows, 1,
                    gzip_level_, g);
    }
    for (const SnapshotField& f : fields)
      write_dataset(c, file.get(), f.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, f.data, rows, f.components, gzip_level_,
                    g);
    for (const SnapshotIntField& f : int_fields)
      write_dataset(c, file.get(), f.name, H5T_STD_I64LE, H5T_NATIVE_INT64, f.data, rows, 1, gzip_level_, g);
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
  };
  if (g.rank == 0) fileutil::replace_atomically(path, write_file);
  else write_file(path + ".tmp");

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
  if (g.rank == 0) write_xdmf();
}

void SnapshotWriter::write_xdmf() const { write_file_atomically(xdmf_path(), xdmf_text(dim_, records_)); }

SnapshotIndex SnapshotWriter::read_index(const std::string& xdmf_path) {
  pugi::xml_document doc;
  if (!fs::exists(xdmf_path)) throw std::runtime_error(fmt::format("cannot open the snapshot index '{}'", xdmf_path));
  if (const pugi::xml_parse_result parsed = doc.load_file(xdmf_path.c_str()); !parsed)
    throw std::runtime_error(
        fmt::format("'{}': not well-formed XML at byte {}: {}", xdmf_path, parsed.offset, parsed.description()));
  const auto bad = [&](const std::string& why) {
    return std::runtime_error(fmt::format("'{}' is not a sloshsph snapshot index: {}", xdmf_path, why));
  };
  const pugi::xml_node root = doc.document_element();
  if (std::string_view(root.name()) != "Xdmf") throw bad("the root element is not <Xdmf>");
  const pugi::xml_node domain = root.child("Domain");
  if (!domain) throw bad("no <Domain>");

  SnapshotIndex index;
  const char* dim = information(domain, "dim");
  if (dim == nullptr) throw bad("no <Information Name=\"dim\">");
  index.dim = parse_number<int>(dim, xdmf_path, "dim");

  const pugi::xml_node collection = domain.find_child_by_attribute("Grid", "GridType", "Collection");
  if (!collection) throw bad("no temporal collection <Grid GridType=\"Collection\">");

  for (const pugi::xml_node g : collection.children("Grid")) {
    SnapshotRecord r;
    const pugi::xml_node time = g.child("Time");
    if (!time) throw bad("a snapshot grid has no <Time>");
    r.time = parse_number<double>(require_attribute(time, "Value", xdmf_path), xdmf_path, "Time Value");
    const char* idx = information(g, "index");
    const char* step = information(g, "step");
    if (idx == nullptr || step == nullptr) throw bad("a snapshot grid has no index or step <Information>");
    r.index = parse_number<int>(idx, xdmf_path, "index");
    r.step = parse_number<long>(step, xdmf_path, "step");
    const pugi::xml_node topology = g.child("Topology");
    if (!topology) throw bad("a snapshot grid has no <Topology>");
    r.n = parse_number<std::size_t>(require_attribute(topology, "NumberOfElements", xdmf_path), xdmf_path,
                                    "NumberOfElements");
    const pugi::xml_node geometry = g.child("Geometry");
    if (!geometry) throw bad("a snapshot grid has no <Geometry>");
    pugi::xml_node item;
    if (data_item_components(geometry, r.n, xdmf_path, &item) != 3) throw bad("the geometry is not n x 3");
    r.file = split_hdf_reference(item.text().get(), xdmf_path).first;
    for (const pugi::xml_node a : g.children("Attribute")) {
      SnapshotArray array;
      array.name = require_attribute(a, "Name", xdmf_path);
      array.components = data_item_components(a, r.n, xdmf_path, &item);
      pugi::xml_attribute type = item.attribute("NumberType");
      if (!type) type = item.attribute("DataType");
      array.integer = type && (std::string_view(type.value()) == "Int" || std::string_view(type.value()) == "UInt");
      r.arrays.push_back(std::move(array));
    }
    index.records.push_back(std::move(r));
  }
  std::sort(index.records.begin(), index.records.end(),
            [](const SnapshotRecord& a, const SnapshotRecord& b) { return a.index < b.index; });
  return index;
}

} // namespace sloshsph
