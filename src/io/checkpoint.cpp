#include "io/checkpoint.hpp"

#include "io/hdf5_util.hpp"

#include <fcntl.h>

#include <algorithm>
#include <cstring>
#include <map>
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

// The checksum of files written by an earlier version: FNV-1a over names and bytes, in the (sorted)
// order of the maps. It needs all of the data in one place.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void add(const std::string& s) { add(s.data(), s.size() + 1); }
};

std::uint64_t fnv_checksum(const CheckpointData& d) {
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

// The checksum of today's files: the sum, modulo 2^64, of a mixed hash of every stored value with
// its name and its place in the file. A sum does not depend on how the rows are split between the
// processes (each adds its own, the sums are added exactly), so a checkpoint written by any
// number of processes, or read by any number, has the same one.
std::uint64_t mix(std::uint64_t x) { // splitmix64's finaliser
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint64_t name_hash(const std::string& name) {
  Fnv f;
  f.add(name);
  return f.h;
}

template <class T> std::uint64_t sum_values(std::uint64_t h, const T* v, std::size_t n, std::size_t first) {
  static_assert(sizeof(T) == 8);
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v[i], 8);
    sum += mix(mix(h + 0x9e3779b97f4a7c15ull * (first + i + 1)) ^ bits);
  }
  return sum;
}

// The number of values per row of array `name` (the scalar width_<name>; 1 if absent).
std::size_t width(const std::map<std::string, double>& scalars, const std::string& name) {
  const auto w = scalars.find("width_" + name);
  return w == scalars.end() ? 1u : static_cast<std::size_t>(w->second);
}

// The checksum of the arrays of d (this process's rows: its part), the scalars and d's text (the
// same on every process: rank 0's part), summed over the group.
std::uint64_t checksum(const CheckpointData& d, const std::map<std::string, double>& scalars, const FileGroup& g) {
  std::uint64_t sum = 0;
  const auto first = [&](const std::string& name) { return d.rows.offset * width(scalars, name); };
  for (const auto& [k, v] : d.reals) sum += sum_values(name_hash("r_" + k), v.data(), v.size(), first(k));
  for (const auto& [k, v] : d.ints) sum += sum_values(name_hash("i_" + k), v.data(), v.size(), first(k));
  if (g.rank == 0) {
    for (const auto& [k, v] : scalars) sum += sum_values(name_hash("s_" + k), &v, 1, 0);
    std::vector<std::int64_t> text(d.text.size());
    for (std::size_t i = 0; i < text.size(); ++i) text[i] = static_cast<unsigned char>(d.text[i]);
    sum += sum_values(name_hash("text"), text.data(), text.size(), 0);
  }
  if (g.parallel()) { // integers: the sum is exact, whatever the order
    if (MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_UINT64_T, MPI_SUM, MPI_Comm_f2c(g.comm)) != MPI_SUCCESS)
      throw std::runtime_error("checkpoint checksum: MPI_Allreduce failed");
  }
  return sum;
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

// The rows of an array of the group's file: rank 0 writes an array that every process holds.
Rows rank0_rows(std::size_t n, const FileGroup& g) { return {0, g.rank == 0 ? n : 0, n}; }

void write_bytes(const H5Check& c, hid_t file, const std::string& name, const std::string& bytes, const FileGroup& g) {
  write_dataset(c, file, name, H5T_STD_U8LE, H5T_NATIVE_UCHAR, bytes.data(), rank0_rows(bytes.size(), g), 1, 0, g);
}

std::string read_bytes(const H5Check& c, hid_t file, const std::string& name, const FileGroup& g) {
  const auto v = read_all<unsigned char>(c, file, name, H5T_NATIVE_UCHAR, g);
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

void write_checkpoint(const std::string& path, const CheckpointData& d, const FileGroup& g) {
  const bool by_rows = d.rows.total > 0;
  if (!by_rows && g.size > 1)
    throw std::invalid_argument("write_checkpoint '" + path + "': several processes write arrays by rows only");
  std::map<std::string, double> scalars = d.scalars;
  if (by_rows) scalars["rows"] = double(d.rows.total);
  const auto rows_of = [&](const std::string& name, std::size_t size) {
    if (!by_rows) return Rows::all(size);
    const std::size_t w = width(scalars, name);
    if (size != d.rows.count * w)
      throw std::invalid_argument(fmt::format("write_checkpoint '{}': array '{}' holds {} values, not {} rows of {}",
                                              path, name, size, d.rows.count, w));
    return Rows{d.rows.offset * w, d.rows.count * w, d.rows.total * w};
  };
  const std::uint64_t sum = checksum(d, scalars, g); // collective
  // A failed write (a full disk) leaves no partial file behind to take the space of the next one;
  // the previous checkpoints are untouched. In a group rank 0 renames the file once all have closed it.
  const auto write = [&](const std::string& tmp) {
    H5Quiet quiet;
    const H5Check c{tmp};
    H5Id file = create_file(c, tmp, "creating", g);
    write_bytes(c, file.get(), "names_real", names_of(d.reals), g);
    write_bytes(c, file.get(), "names_int", names_of(d.ints), g);
    write_bytes(c, file.get(), "names_scalar", names_of(scalars), g);
    write_bytes(c, file.get(), "case", d.text, g);
    std::vector<double> scal;
    for (const auto& kv : scalars) scal.push_back(kv.second);
    write_dataset(c, file.get(), "scalars", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scal.data(), rank0_rows(scal.size(), g),
                  1, 0, g);
    for (const auto& [k, v] : d.reals)
      write_dataset(c, file.get(), "r_" + k, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), rows_of(k, v.size()), 1, 0,
                    g);
    for (const auto& [k, v] : d.ints)
      write_dataset(c, file.get(), "i_" + k, H5T_STD_I64LE, H5T_NATIVE_INT64, v.data(), rows_of(k, v.size()), 1, 0, g);
    write_scalar_attribute(c, file.get(), "checksum_rows", H5T_STD_U64LE, H5T_NATIVE_UINT64, &sum);
    c.ok(file.close(), "closing", "");
    if (g.rank == 0) fsync_path(tmp);
  };
  if (g.rank == 0) fileutil::replace_atomically(path, write);
  else write(path + ".tmp");
}

CheckpointData read_checkpoint(const std::string& path, const FileGroup& g) {
  if (!fs::exists(path)) throw std::runtime_error("checkpoint '" + path + "' does not exist");
  H5Quiet quiet;
  const H5Check c{path};
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw std::runtime_error("checkpoint '" + path + "' is not an HDF5 file (truncated?)");
  H5Id file = open_file(c, path, g);
  CheckpointData d;
  const auto names = split_names(read_bytes(c, file.get(), "names_scalar", g));
  const auto values = read_all<double>(c, file.get(), "scalars", H5T_NATIVE_DOUBLE, g);
  if (names.size() != values.size())
    throw std::runtime_error("checkpoint '" + path + "': scalar table is inconsistent");
  for (std::size_t k = 0; k < names.size(); ++k) d.scalars[names[k]] = values[k];
  d.text = read_bytes(c, file.get(), "case", g);
  // A checkpoint written by rows: this process's share of them. One written whole (by one process,
  // or by an earlier version): all of every array.
  const auto rows = d.scalars.find("rows");
  const bool by_rows = rows != d.scalars.end();
  if (by_rows) d.rows = Rows::share(static_cast<std::size_t>(rows->second), g.rank, g.size);
  const auto read = [&]<class T>(const std::string& name, hid_t type, std::vector<T>& out) {
    if (!by_rows) {
      out = read_all<T>(c, file.get(), name, type, g);
      return;
    }
    const std::size_t w = width(d.scalars, name.substr(2));
    out = read_rows<T>(c, file.get(), name, type, d.rows.offset * w, d.rows.count * w, g);
  };
  for (const auto& k : split_names(read_bytes(c, file.get(), "names_real", g)))
    read("r_" + k, H5T_NATIVE_DOUBLE, d.reals[k]);
  for (const auto& k : split_names(read_bytes(c, file.get(), "names_int", g)))
    read("i_" + k, H5T_NATIVE_INT64, d.ints[k]);
  // Today's checksum, or the one of an earlier version (whole arrays).
  const bool summed = H5Aexists(file.get(), "checksum_rows") > 0;
  std::uint64_t stored = 0;
  {
    const char* name = summed ? "checksum_rows" : "checksum";
    const std::string object = fmt::format("attribute '{}'", name);
    H5Id attr(c.id(H5Aopen(file.get(), name, H5P_DEFAULT), "opening", object), H5Aclose);
    c.ok(H5Aread(attr.get(), H5T_NATIVE_UINT64, &stored), "reading", object);
  }
  // Whole arrays are on every process: each sums them alone.
  if (stored != (summed ? checksum(d, d.scalars, by_rows ? g : FileGroup{}) : fnv_checksum(d)))
    throw std::runtime_error("checkpoint '" + path + "' is corrupted: checksum mismatch");
  return d;
}

CheckpointStore::CheckpointStore(std::string directory, FileGroup group) : dir_(std::move(directory)), group_(group) {
  if (group_.rank == 0) fs::create_directories(dir_);
}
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
  // Rank 0 numbers the file and keeps the folder (the others would race with its removals).
  long seq = 0;
  if (group_.rank == 0) {
    const auto existing = files();
    if (!existing.empty()) seq = std::stol(fs::path(existing.front()).stem().string().substr(11)) + 1;
  }
  if (group_.parallel() && MPI_Bcast(&seq, 1, MPI_LONG, 0, MPI_Comm_f2c(group_.comm)) != MPI_SUCCESS)
    throw std::runtime_error("checkpoint store: MPI_Bcast failed");
  const std::string path = (fs::path(dir_) / fmt::format("checkpoint_{:08d}.h5", seq)).string();
  write_checkpoint(path, data, group_);
  if (group_.rank == 0) { // keep the newest two
    const auto now = files();
    for (std::size_t k = 2; k < now.size(); ++k) fs::remove(now[k]);
  }
  // The file is complete under its name on every process before any goes on.
  if (group_.parallel() && MPI_Barrier(MPI_Comm_f2c(group_.comm)) != MPI_SUCCESS)
    throw std::runtime_error("checkpoint store: MPI_Barrier failed");
  return path;
}

std::string CheckpointStore::latest_valid(CheckpointData& out, std::vector<std::string>& warnings) const {
  for (const auto& f : files()) {
    try {
      out = read_checkpoint(f, group_);
      return f;
    } catch (const std::exception& e) {
      warnings.push_back(fmt::format("refusing {}: {}", f, e.what()));
    }
  }
  return {};
}

} // namespace sloshsph
