#include "io/checkpoint.hpp"

#include "io/hdf5_util.hpp"

#include <fcntl.h>

#include <algorithm>
#include <sstream>

namespace sloshsph {

using namespace h5util;

double CheckpointData::scalar(const std::string& name) const {
  const auto it = scalars.find(name);
  if (it == scalars.end()) throw std::runtime_error("checkpoint has no scalar '" + name + "'");
  return it->second;
}
const std::vector<double>& CheckpointData::real(const std::string& name) const {
  const auto it = reals.find(name);
  if (it == reals.end()) throw std::runtime_error("checkpoint has no array '" + name + "'");
  return it->second;
}
const std::vector<std::int64_t>& CheckpointData::integer(const std::string& name) const {
  const auto it = ints.find(name);
  if (it == ints.end()) throw std::runtime_error("checkpoint has no array '" + name + "'");
  return it->second;
}

namespace {

// FNV-1a over names and bytes, in the (sorted) order of the maps.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void add(const std::string& s) { add(s.data(), s.size() + 1); }
};

std::uint64_t checksum(const CheckpointData& d) {
  Fnv f;
  for (const auto& [k, v] : d.reals) {
    f.add(k);
    f.add(v.data(), v.size() * sizeof(double));
  }
  for (const auto& [k, v] : d.ints) {
    f.add(k);
    f.add(v.data(), v.size() * sizeof(std::int64_t));
  }
  for (const auto& [k, v] : d.scalars) {
    f.add(k);
    f.add(&v, sizeof v);
  }
  f.add(d.text);
  return f.h;
}

template <class Map> std::string names_of(const Map& m) {
  std::string s;
  for (const auto& kv : m) s += kv.first + "\n";
  return s;
}

std::vector<std::string> split_names(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string line;
  while (std::getline(ss, line))
    if (!line.empty()) out.push_back(line);
  return out;
}

void write_bytes(const H5Check& c, hid_t file, const std::string& name, const std::string& bytes) {
  write_dataset(c, file, name, H5T_STD_U8LE, H5T_NATIVE_UCHAR, bytes.data(), bytes.size(), 1, 0);
}

std::size_t extent(const H5Check& c, hid_t dset, const std::string& object) {
  H5Id space(c.id(H5Dget_space(dset), "reading the dataspace", object), H5Sclose);
  hsize_t dims[2] = {0, 0};
  c.id(H5Sget_simple_extent_dims(space.get(), dims, nullptr), "reading the extent", object);
  return static_cast<std::size_t>(dims[0]);
}

template <class T> std::vector<T> read_array(const H5Check& c, hid_t file, const std::string& name, hid_t mem_type) {
  const std::string path = "/" + name, object = "dataset '" + path + "'";
  H5Id dset(c.id(H5Dopen2(file, path.c_str(), H5P_DEFAULT), "opening", object), H5Dclose);
  std::vector<T> v(extent(c, dset.get(), object));
  if (!v.empty()) c.ok(H5Dread(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "reading", object);
  return v;
}

std::string read_bytes(const H5Check& c, hid_t file, const std::string& name) {
  const auto v = read_array<unsigned char>(c, file, name, H5T_NATIVE_UCHAR);
  return std::string(v.begin(), v.end());
}

void fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(fmt::format("cannot sync '{}': {}", path, os_error(err)));
  }
  ::close(fd);
}

} // namespace

void write_checkpoint(const std::string& path, const CheckpointData& d) {
  // A failed write (a full disk) leaves no partial file behind to take the space of the next one;
  // the previous checkpoints are untouched.
  fileutil::replace_atomically(path, [&](const std::string& tmp) {
    H5Quiet quiet;
    const H5Check c{tmp};
    H5Id file = create_file(c, tmp, "creating");
    write_bytes(c, file.get(), "names_real", names_of(d.reals));
    write_bytes(c, file.get(), "names_int", names_of(d.ints));
    write_bytes(c, file.get(), "names_scalar", names_of(d.scalars));
    write_bytes(c, file.get(), "case", d.text);
    std::vector<double> scal;
    for (const auto& kv : d.scalars) scal.push_back(kv.second);
    write_dataset(c, file.get(), "scalars", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scal.data(), scal.size(), 1, 0);
    for (const auto& [k, v] : d.reals)
      write_dataset(c, file.get(), "r_" + k, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size(), 1, 0);
    for (const auto& [k, v] : d.ints)
      write_dataset(c, file.get(), "i_" + k, H5T_STD_I64LE, H5T_NATIVE_INT64, v.data(), v.size(), 1, 0);
    const std::uint64_t sum = checksum(d);
    write_scalar_attribute(c, file.get(), "checksum", H5T_STD_U64LE, H5T_NATIVE_UINT64, &sum);
    c.ok(file.close(), "closing", "");
    fsync_path(tmp);
  });
}

CheckpointData read_checkpoint(const std::string& path) {
  if (!fs::exists(path)) throw std::runtime_error("checkpoint '" + path + "' does not exist");
  H5Quiet quiet;
  const H5Check c{path};
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw std::runtime_error("checkpoint '" + path + "' is not an HDF5 file (truncated?)");
  H5Id file(c.id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "opening", ""), H5Fclose);
  CheckpointData d;
  for (const auto& k : split_names(read_bytes(c, file.get(), "names_real")))
    d.reals[k] = read_array<double>(c, file.get(), "r_" + k, H5T_NATIVE_DOUBLE);
  for (const auto& k : split_names(read_bytes(c, file.get(), "names_int")))
    d.ints[k] = read_array<std::int64_t>(c, file.get(), "i_" + k, H5T_NATIVE_INT64);
  const auto names = split_names(read_bytes(c, file.get(), "names_scalar"));
  const auto values = read_array<double>(c, file.get(), "scalars", H5T_NATIVE_DOUBLE);
  if (names.size() != values.size())
    throw std::runtime_error("checkpoint '" + path + "': scalar table is inconsistent");
  for (std::size_t k = 0; k < names.size(); ++k) d.scalars[names[k]] = values[k];
  d.text = read_bytes(c, file.get(), "case");
  std::uint64_t stored = 0;
  {
    const std::string object = "attribute 'checksum'";
    H5Id attr(c.id(H5Aopen(file.get(), "checksum", H5P_DEFAULT), "opening", object), H5Aclose);
    c.ok(H5Aread(attr.get(), H5T_NATIVE_UINT64, &stored), "reading", object);
  }
  if (stored != checksum(d)) throw std::runtime_error("checkpoint '" + path + "' is corrupted: checksum mismatch");
  return d;
}

CheckpointStore::CheckpointStore(std::string directory) : dir_(std::move(directory)) { fs::create_directories(dir_); }

std::vector<std::string> CheckpointStore::files() const {
  std::vector<std::string> out;
  if (!fs::exists(dir_)) return out;
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("checkpoint_", 0) == 0 && e.path().extension() == ".h5") out.push_back(e.path().string());
  }
  std::sort(out.rbegin(), out.rend()); // zero-padded sequence numbers: newest first
  return out;
}

std::string CheckpointStore::write(const CheckpointData& data) {
  const auto existing = files();
  long seq = 0;
  if (!existing.empty()) seq = std::stol(fs::path(existing.front()).stem().string().substr(11)) + 1;
  const std::string path = (fs::path(dir_) / fmt::format("checkpoint_{:08d}.h5", seq)).string();
  write_checkpoint(path, data);
  // Keep the newest two.
  const auto now = files();
  for (std::size_t k = 2; k < now.size(); ++k) fs::remove(now[k]);
  return path;
}

std::string CheckpointStore::latest_valid(CheckpointData& out, std::vector<std::string>& warnings) const {
  for (const auto& f : files()) {
    try {
      out = read_checkpoint(f);
      return f;
    } catch (const std::exception& e) {
      warnings.push_back(fmt::format("refusing {}: {}", f, e.what()));
    }
  }
  return {};
}

} // namespace sloshsph
