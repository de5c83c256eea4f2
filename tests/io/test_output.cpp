// The run's output writers: time series CSV (io/timeseries) and HDF5 + XDMF particle snapshots (io/snapshot).
#include "io/snapshot.hpp"
#include "io/timeseries.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../support/read_text.hpp"

namespace fs = std::filesystem;
using sloshsph::test_support::read_text;
using namespace sloshsph;

namespace {

std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

// Runs /usr/bin/python3 on a script; its exit status (-1 when it could not run) and its output.
int run_python(const fs::path& dir, const std::string& script, const std::string& args, std::string* output) {
  const fs::path py = dir / "check.py";
  const fs::path log = dir / "check.log";
  write_text(py, script);
  const std::string cmd = "/usr/bin/python3 '" + py.string() + "' " + args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  *output = read_text(log);
  if (status == -1 || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

bool python_has(const std::string& module) {
  if (!fs::exists("/usr/bin/python3")) return false;
  const std::string cmd = "/usr/bin/python3 -c 'import " + module + "' > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

class OutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("sloshsph_test_output_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

std::vector<Column> three_columns() {
  return {{"time", "s", "simulated time"},
          {"E_kin", "J", "kinetic energy of the liquid"},
          {"ratio", "", "dimensionless | with a pipe"}};
}

} // namespace

// ------------------------------------------------------------------------------------------ time series

TEST_F(OutputTest, CsvHeaderCommentsAndSidecar) {
  const fs::path csv = dir_ / "energy.csv";
  {
    TimeSeriesWriter w(csv.string(), three_columns());
    EXPECT_EQ(w.columns().size(), 3u);
    EXPECT_EQ(w.columns()[1].name, "E_kin");
    w.write_row({0.0, 1.5, 2.0});
  }
  const auto lines = read_lines(csv);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "time,E_kin,ratio");
  EXPECT_EQ(lines[1], "# time [s]: simulated time");
  EXPECT_EQ(lines[2], "# E_kin [J]: kinetic energy of the liquid");
  EXPECT_EQ(lines[3], "# ratio [-]: dimensionless | with a pipe");
  EXPECT_EQ(lines[4], "0,1.5,2");

  const fs::path md = dir_ / "energy.columns.md";
  EXPECT_EQ(TimeSeriesWriter::sidecar_path_for(csv.string()), md.string());
  ASSERT_TRUE(fs::exists(md));
  const auto md_lines = read_lines(md);
  const std::vector<std::string> expected = {
      "| name | unit | description |", "| --- | --- | --- |", "| time | s | simulated time |",
      "| E_kin | J | kinetic energy of the liquid |", "| ratio | - | dimensionless \\| with a pipe |"};
  std::size_t first = 0;
  while (first < md_lines.size() && md_lines[first] != expected[0]) ++first;
  ASSERT_LE(first + expected.size(), md_lines.size()) << read_text(md);
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(md_lines[first + i], expected[i]);
  EXPECT_FALSE(fs::exists(dir_ / "energy.columns.md.tmp"));

  EXPECT_EQ(TimeSeriesWriter::sidecar_path_for("a/probes"), "a/probes.columns.md");
}

TEST_F(OutputTest, CsvValuesRoundTripWith17Digits) {
  const std::vector<std::vector<double>> rows = {{0.1, 1.0 / 3.0, 2.0 / 3.0},
                                                 {6.02214076e23, -1e-300, std::numeric_limits<double>::denorm_min()},
                                                 {std::nextafter(1.0, 2.0), -0.0, std::numeric_limits<double>::max()},
                                                 {0.0154 * 7, 9.81, -123456789.0123456789}};
  const fs::path csv = dir_ / "values.csv";
  {
    TimeSeriesWriter w(csv.string(), three_columns());
    for (const auto& r : rows) w.write_row(r);
    w.flush();
    w.close();
  }
  std::vector<std::vector<double>> back;
  for (const std::string& line : read_lines(csv)) {
    if (line.empty() || line[0] == '#' || line.rfind("time,", 0) == 0) continue;
    std::vector<double> r;
    for (const std::string& cell : split(line, ',')) r.push_back(std::strtod(cell.c_str(), nullptr));
    back.push_back(r);
  }
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(back[i].size(), 3u);
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_EQ(std::memcmp(&back[i][j], &rows[i][j], sizeof(double)), 0)
          << "row " << i << " column " << j << ": " << back[i][j] << " != " << rows[i][j];
    }
  }
}

TEST_F(OutputTest, CsvReadsWithNumpyGenfromtxt) {
  if (!python_has("numpy")) GTEST_SKIP() << "/usr/bin/python3 with numpy is not available";
  const fs::path csv = dir_ / "probe.csv";
  {
    TimeSeriesWriter w(csv.string(), three_columns());
    w.write_row({0.0, 0.1, 1.0 / 3.0});
    w.write_row({0.0154, 2.5e-7, -4.0});
  }
  const std::string script = R"(import sys, numpy as np
d = np.genfromtxt(sys.argv[1], delimiter=',', names=True, comments='#')
assert d.dtype.names == ('time', 'E_kin', 'ratio'), d.dtype.names
assert d.shape == (2,), d.shape
assert d['time'][1] == 0.0154 and d['E_kin'][0] == 0.1 and d['ratio'][0] == 1.0 / 3.0, d
assert d['E_kin'][1] == 2.5e-7 and d['ratio'][1] == -4.0, d
print('ok')
)";
  std::string out;
  EXPECT_EQ(run_python(dir_, script, "'" + csv.string() + "'", &out), 0) << out;
}

TEST_F(OutputTest, CsvWrongRowSizeThrows) {
  TimeSeriesWriter w((dir_ / "a.csv").string(), three_columns());
  EXPECT_THROW(w.write_row({1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(w.write_row({1.0, 2.0, 3.0, 4.0}), std::invalid_argument);
  EXPECT_THROW(w.write_row({}), std::invalid_argument);
  EXPECT_NO_THROW(w.write_row({1.0, 2.0, 3.0}));
}

TEST_F(OutputTest, CsvBadColumnsThrow) {
  const std::string p = (dir_ / "b.csv").string();
  EXPECT_THROW(TimeSeriesWriter(p, {}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter(p, {{"a,b", "m", ""}}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter(p, {{"x", "m", ""}, {"x", "m", ""}}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter(p, {{"1x", "m", ""}}), std::invalid_argument);
  EXPECT_THROW(TimeSeriesWriter(p, {{"x", "m", "two\nlines"}}), std::invalid_argument);
}

TEST_F(OutputTest, CsvUnwritablePathThrowsWithPath) {
  // A path below a regular file cannot be created, even by root.
  const fs::path blocker = dir_ / "not_a_directory";
  write_text(blocker, "x");
  const std::string p = (blocker / "series.csv").string();
  try {
    TimeSeriesWriter w(p, three_columns());
    FAIL() << "no exception for " << p;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST_F(OutputTest, CsvFullDiskIsNoticed) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // Every write to /dev/full fails with ENOSPC: the header flush must report it.
  try {
    TimeSeriesWriter w("/dev/full", three_columns());
    for (int i = 0; i < 100000; ++i) w.write_row({1.0, 2.0, 3.0});
    w.flush();
    FAIL() << "no exception writing to /dev/full";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists("/dev/full.columns.md"));
}

TEST_F(OutputTest, CsvAppendForRestart) {
  const fs::path csv = dir_ / "restart.csv";
  {
    TimeSeriesWriter w(csv.string(), three_columns());
    w.write_row({0.0, 1.0, 2.0});
    w.write_row({0.1, 1.1, 2.1});
  }
  // A crash in the middle of a row leaves a partial line: appending cuts it.
  {
    std::ofstream out(csv, std::ios::binary | std::ios::app);
    out << "0.2,1.";
  }
  {
    TimeSeriesWriter w(csv.string(), three_columns(), /*append=*/true);
    w.write_row({0.2, 1.2, 2.2});
  }
  const auto lines = read_lines(csv);
  ASSERT_EQ(lines.size(), 7u) << read_text(csv);
  EXPECT_EQ(lines[0], "time,E_kin,ratio");
  EXPECT_EQ(lines[4], "0,1,2");
  EXPECT_EQ(lines[5], "0.10000000000000001,1.1000000000000001,2.1000000000000001");
  EXPECT_EQ(lines[6], "0.20000000000000001,1.2,2.2000000000000002");

  // Other columns: refused, the file is left as it was.
  EXPECT_THROW(TimeSeriesWriter(csv.string(), {{"time", "s", ""}}, true), std::runtime_error);
  EXPECT_EQ(read_lines(csv).size(), 7u);

  // append on a missing file creates it with a header.
  const fs::path fresh = dir_ / "fresh.csv";
  {
    TimeSeriesWriter w(fresh.string(), three_columns(), true);
    w.write_row({1.0, 2.0, 3.0});
  }
  const auto fresh_lines = read_lines(fresh);
  ASSERT_EQ(fresh_lines.size(), 5u);
  EXPECT_EQ(fresh_lines[0], "time,E_kin,ratio");
}

// ------------------------------------------------------------------------------------------ snapshots

namespace {

struct H5Array {
  std::vector<hsize_t> shape;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t type_size = 0;
  std::vector<double> d;
  std::vector<std::int64_t> i;
};

H5Array read_h5(const fs::path& file, const std::string& name) {
  H5Array a;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  if (f < 0) return a;
  const hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(ds, 0) << name;
  if (ds >= 0) {
    const hid_t space = H5Dget_space(ds);
    const int rank = H5Sget_simple_extent_ndims(space);
    a.shape.resize(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(space, a.shape.data(), nullptr);
    H5Sclose(space);
    const hid_t type = H5Dget_type(ds);
    a.type_class = H5Tget_class(type);
    a.type_size = H5Tget_size(type);
    H5Tclose(type);
    std::size_t count = 1;
    for (hsize_t s : a.shape) count *= static_cast<std::size_t>(s);
    if (a.type_class == H5T_FLOAT) {
      a.d.resize(count);
      EXPECT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.d.data()), 0);
    } else {
      a.i.resize(count);
      EXPECT_GE(H5Dread(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.i.data()), 0);
    }
    H5Dclose(ds);
  }
  H5Fclose(f);
  return a;
}

template <class T> T read_attribute(const fs::path& file, const char* name, hid_t mem_type) {
  T v{};
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  if (f < 0) return v;
  const hid_t a = H5Aopen_by_name(f, "/", name, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  if (a >= 0) {
    EXPECT_GE(H5Aread(a, mem_type, &v), 0);
    H5Aclose(a);
  }
  H5Fclose(f);
  return v;
}

// Five particles in the x-z plane (y = 0), with a velocity, a pressure, a stress tensor and an id.
struct Particles {
  std::vector<double> pos, vel, p, tau;
  std::vector<std::int64_t> id;
  explicit Particles(double t) {
    for (int k = 0; k < 5; ++k) {
      pos.insert(pos.end(), {0.01 * k + t, 0.0, 0.02 * k});
      vel.insert(vel.end(), {1.0 + k, 0.0, -0.5 * k + t});
      p.push_back(1000.0 * k + 1.0 / 3.0 + t);
      for (int c = 0; c < 9; ++c) tau.push_back(k * 10 + c + t);
      id.push_back(100 + k);
    }
  }
  std::vector<SnapshotField> fields() const {
    return {{"velocity", 3, vel.data()}, {"pressure", 1, p.data()}, {"stress", 9, tau.data()}};
  }
  std::vector<SnapshotIntField> int_fields() const { return {{"id", id.data()}}; }
};

void write_snapshot(SnapshotWriter& w, int index, double time, long step) {
  const Particles s(time);
  w.write(index, time, step, 5, s.pos.data(), s.fields(), s.int_fields());
}

} // namespace

TEST_F(OutputTest, SnapshotHdf5Contents) {
  const fs::path dir = dir_ / "run" / "snapshots"; // created by the writer
  SnapshotWriter w(dir.string(), 2);
  write_snapshot(w, 0, 0.0, 0);
  write_snapshot(w, 1, 0.0154, 120);

  for (int index = 0; index < 2; ++index) {
    const double t = index == 0 ? 0.0 : 0.0154;
    const Particles s(t);
    const fs::path file = dir / (index == 0 ? "snap_000000.h5" : "snap_000001.h5");
    ASSERT_TRUE(fs::exists(file));
    EXPECT_FALSE(fs::exists(file.string() + ".tmp"));

    const H5Array pos = read_h5(file, "/position");
    EXPECT_EQ(pos.shape, (std::vector<hsize_t>{5, 3}));
    EXPECT_EQ(pos.type_class, H5T_FLOAT);
    EXPECT_EQ(pos.type_size, 8u);
    EXPECT_EQ(pos.d, s.pos);

    const H5Array vel = read_h5(file, "/velocity");
    EXPECT_EQ(vel.shape, (std::vector<hsize_t>{5, 3}));
    EXPECT_EQ(vel.d, s.vel);
    const H5Array p = read_h5(file, "/pressure");
    EXPECT_EQ(p.shape, (std::vector<hsize_t>{5}));
    EXPECT_EQ(p.d, s.p);
    const H5Array tau = read_h5(file, "/stress");
    EXPECT_EQ(tau.shape, (std::vector<hsize_t>{5, 9}));
    EXPECT_EQ(tau.d, s.tau);
    const H5Array id = read_h5(file, "/id");
    EXPECT_EQ(id.shape, (std::vector<hsize_t>{5}));
    EXPECT_EQ(id.type_class, H5T_INTEGER);
    EXPECT_EQ(id.type_size, 8u);
    EXPECT_EQ(id.i, s.id);
    const H5Array conn = read_h5(file, "/connectivity");
    EXPECT_EQ(conn.shape, (std::vector<hsize_t>{5}));
    EXPECT_EQ(conn.i, (std::vector<std::int64_t>{0, 1, 2, 3, 4}));

    EXPECT_EQ(read_attribute<double>(file, "time", H5T_NATIVE_DOUBLE), t);
    EXPECT_EQ(read_attribute<std::int64_t>(file, "step", H5T_NATIVE_INT64), index == 0 ? 0 : 120);
    EXPECT_EQ(read_attribute<std::int64_t>(file, "index", H5T_NATIVE_INT64), index);
    EXPECT_EQ(read_attribute<std::int32_t>(file, "dim", H5T_NATIVE_INT32), 2);
  }
}

TEST_F(OutputTest, SnapshotXdmfListsTheSeries) {
  SnapshotWriter w(dir_.string(), 2);
  write_snapshot(w, 0, 0.0, 0);
  write_snapshot(w, 1, 0.0154, 120);
  EXPECT_EQ(w.next_index(), 2);
  EXPECT_FALSE(fs::exists(dir_ / "snapshots.xdmf.tmp"));

  const SnapshotIndex index = SnapshotWriter::read_index(w.xdmf_path());
  EXPECT_EQ(index.dim, 2);
  ASSERT_EQ(index.records.size(), 2u);
  EXPECT_EQ(index.records[0].time, 0.0);
  EXPECT_EQ(index.records[1].time, 0.0154);
  EXPECT_EQ(index.records[1].index, 1);
  EXPECT_EQ(index.records[1].step, 120);
  EXPECT_EQ(index.records[1].file, "snap_000001.h5");
  EXPECT_EQ(index.records[1].n, 5u);
  ASSERT_EQ(index.records[1].arrays.size(), 4u);
  EXPECT_EQ(index.records[1].arrays[0].name, "velocity");
  EXPECT_EQ(index.records[1].arrays[0].components, 3);
  EXPECT_EQ(index.records[1].arrays[1].components, 1);
  EXPECT_EQ(index.records[1].arrays[2].components, 9);
  EXPECT_EQ(index.records[1].arrays[3].name, "id");
  EXPECT_TRUE(index.records[1].arrays[3].integer);
  EXPECT_FALSE(index.records[1].arrays[0].integer);

  const std::string x = read_text(w.xdmf_path());
  EXPECT_NE(x.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(x.find("<Time Value=\"0.0154\"/>"), std::string::npos);
  EXPECT_NE(x.find("TopologyType=\"Polyvertex\" NumberOfElements=\"5\""), std::string::npos);
  EXPECT_NE(x.find("Dimensions=\"5\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">snap_000001.h5:/connectivity<"),
            std::string::npos);
  EXPECT_NE(x.find("GeometryType=\"XYZ\""), std::string::npos);
  EXPECT_NE(x.find("Dimensions=\"5 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">snap_000001.h5:/position<"),
            std::string::npos);
  EXPECT_NE(x.find("<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"), std::string::npos);
  EXPECT_NE(x.find("<Attribute Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Node\">"), std::string::npos);
  EXPECT_NE(x.find("<Attribute Name=\"stress\" AttributeType=\"Tensor\" Center=\"Node\">"), std::string::npos);
  EXPECT_NE(x.find("Dimensions=\"5 9\""), std::string::npos);
  EXPECT_NE(x.find("Dimensions=\"5\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">snap_000000.h5:/id<"),
            std::string::npos);
}

// The index is read with an XML parser (pugixml), so a hand-edited one reads the same: a comment,
// a DOCTYPE with an internal subset, CDATA around a reference; one that is not XML is named.
TEST_F(OutputTest, SnapshotIndexReadsHandEditedXml) {
  SnapshotWriter w(dir_.string(), 2);
  write_snapshot(w, 0, 0.0, 0);
  write_snapshot(w, 1, 0.0154, 120);
  std::string x;
  {
    std::ifstream in(w.xdmf_path());
    x.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t root = x.find("<Xdmf");
  ASSERT_NE(root, std::string::npos);
  x.insert(root, "<!DOCTYPE Xdmf [ <!ENTITY e \"x\"> ]>\n<!-- edited by hand -->\n");
  const std::size_t ref = x.find("snap_000001.h5:/position");
  ASSERT_NE(ref, std::string::npos) << x;
  x.replace(ref, std::string("snap_000001.h5:/position").size(), "<![CDATA[snap_000001.h5:/position]]>");
  const fs::path edited = dir_ / "edited.xdmf";
  std::ofstream(edited) << x;
  const SnapshotIndex index = SnapshotWriter::read_index(edited.string());
  ASSERT_EQ(index.records.size(), 2u);
  EXPECT_EQ(index.records[1].file, "snap_000001.h5");
  EXPECT_EQ(index.records[1].step, 120);
  std::ofstream(dir_ / "broken.xdmf") << "<Xdmf><Domain>";
  try {
    SnapshotWriter::read_index((dir_ / "broken.xdmf").string());
    FAIL() << "a broken index was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.xdmf': not well-formed XML"), std::string::npos) << e.what();
  }
}

TEST_F(OutputTest, SnapshotXdmfIsWellFormedForPython) {
  if (!python_has("h5py")) GTEST_SKIP() << "/usr/bin/python3 with h5py is not available";
  SnapshotWriter w(dir_.string(), 3);
  write_snapshot(w, 0, 0.0, 0);
  write_snapshot(w, 1, 0.0154, 120);
  // Parses the index with xml.etree and checks every DataItem against the dataset it names, with h5py.
  const std::string script = R"(import os, sys, xml.etree.ElementTree as ET, h5py
path = sys.argv[1]
root = ET.parse(path).getroot()
assert root.tag == 'Xdmf', root.tag
coll = root.find('Domain/Grid')
assert coll.get('GridType') == 'Collection' and coll.get('CollectionType') == 'Temporal'
grids = coll.findall('Grid')
assert [float(g.find('Time').get('Value')) for g in grids] == [0.0, 0.0154]
for g in grids:
    n = int(g.find('Topology').get('NumberOfElements'))
    assert n == 5
    items = g.findall('Topology/DataItem') + g.findall('Geometry/DataItem') + g.findall('Attribute/DataItem')
    assert len(items) == 6
    for item in items:
        fname, dset = item.text.strip().split(':')
        with h5py.File(os.path.join(os.path.dirname(path), fname), 'r') as f:
            shape = tuple(int(d) for d in item.get('Dimensions').split())
            assert f[dset].shape == shape, (dset, f[dset].shape, shape)
            assert f[dset].dtype.kind == ('i' if item.get('NumberType') == 'Int' else 'f')
            assert f.attrs['time'] == float(g.find('Time').get('Value'))
print('ok')
)";
  std::string out;
  EXPECT_EQ(run_python(dir_, script, "'" + w.xdmf_path() + "'", &out), 0) << out;
}

TEST_F(OutputTest, SnapshotWriterReopenedAppendsToTheSeries) {
  {
    SnapshotWriter w(dir_.string(), 2);
    write_snapshot(w, 0, 0.0, 0);
    write_snapshot(w, 1, 0.0154, 120);
  }
  SnapshotWriter again(dir_.string(), 2);
  ASSERT_EQ(again.records().size(), 2u);
  EXPECT_EQ(again.records()[1].time, 0.0154);
  EXPECT_EQ(again.next_index(), 2);
  write_snapshot(again, again.next_index(), 0.0308, 240);

  const SnapshotIndex index = SnapshotWriter::read_index(again.xdmf_path());
  ASSERT_EQ(index.records.size(), 3u);
  EXPECT_EQ(index.records[0].time, 0.0);
  EXPECT_EQ(index.records[1].time, 0.0154);
  EXPECT_EQ(index.records[2].time, 0.0308);
  EXPECT_EQ(index.records[2].file, "snap_000002.h5");
  EXPECT_EQ(index.records[0].arrays.size(), 4u); // the old entries keep their attributes
  EXPECT_TRUE(fs::exists(dir_ / "snap_000002.h5"));

  // A run restarted from an earlier checkpoint rewrites index 1: the later entries are superseded.
  write_snapshot(again, 1, 0.0154, 120);
  ASSERT_EQ(again.records().size(), 2u);
  EXPECT_EQ(SnapshotWriter::read_index(again.xdmf_path()).records.size(), 2u);

  // The other dimension is refused.
  EXPECT_THROW(SnapshotWriter(dir_.string(), 3), std::runtime_error);
}

TEST_F(OutputTest, SnapshotRejectsBadArguments) {
  SnapshotWriter w(dir_.string(), 2);
  const Particles s(0.0);
  const std::vector<double> v2(10, 0.0);
  EXPECT_THROW(w.write(0, 0.0, 0, 5, s.pos.data(), {{"velocity", 2, v2.data()}}, {}), std::invalid_argument);
  EXPECT_THROW(w.write(0, 0.0, 0, 5, s.pos.data(), {{"sym", 6, v2.data()}}, {}), std::invalid_argument);
  EXPECT_THROW(w.write(0, 0.0, 0, 5, s.pos.data(), {{"position", 3, s.vel.data()}}, {}), std::invalid_argument);
  EXPECT_THROW(w.write(0, 0.0, 0, 5, s.pos.data(), {}, {{"connectivity", s.id.data()}}), std::invalid_argument);
  EXPECT_THROW(w.write(0, 0.0, 0, 5, s.pos.data(), {{"p", 1, s.p.data()}}, {{"p", s.id.data()}}),
               std::invalid_argument);
  EXPECT_THROW(w.write(0, 0.0, 0, 5, s.pos.data(), {{"bad name", 1, s.p.data()}}, {}), std::invalid_argument);
  EXPECT_THROW(w.write(0, 0.0, 0, 5, nullptr, {}, {}), std::invalid_argument);
  EXPECT_THROW(w.write(-1, 0.0, 0, 5, s.pos.data(), {}, {}), std::invalid_argument);
  EXPECT_THROW(SnapshotWriter(dir_.string(), 1), std::invalid_argument);
  EXPECT_TRUE(w.records().empty());
  EXPECT_FALSE(fs::exists(w.xdmf_path()));
}

TEST_F(OutputTest, SnapshotHdf5FailureNamesTheFile) {
  SnapshotWriter w(dir_.string(), 2);
  // A directory where the temporary file should go makes H5Fcreate fail.
  fs::create_directories(dir_ / "snap_000003.h5.tmp");
  try {
    write_snapshot(w, 3, 0.5, 10);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("snap_000003.h5"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(w.records().empty());

  // A directory below a regular file cannot be created.
  write_text(dir_ / "plain", "x");
  EXPECT_THROW(SnapshotWriter((dir_ / "plain" / "snaps").string(), 2), std::runtime_error);
}

TEST_F(OutputTest, SnapshotWithoutParticles) {
  SnapshotWriter w(dir_.string(), 3);
  w.write(0, 0.0, 0, 0, nullptr, {{"pressure", 1, nullptr}}, {{"id", nullptr}});
  const H5Array p = read_h5(dir_ / "snap_000000.h5", "/pressure");
  EXPECT_EQ(p.shape, (std::vector<hsize_t>{0}));
  const H5Array pos = read_h5(dir_ / "snap_000000.h5", "/position");
  EXPECT_EQ(pos.shape, (std::vector<hsize_t>{0, 3}));
  EXPECT_EQ(SnapshotWriter::read_index(w.xdmf_path()).records.at(0).n, 0u);
}

namespace {
int filter_count(const fs::path& file, const char* dataset) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(d);
  const int n = H5Pget_nfilters(dcpl);
  H5Pclose(dcpl);
  H5Dclose(d);
  H5Fclose(f);
  return n;
}
} // namespace

TEST_F(OutputTest, SnapshotCompressionLevels) {
  SnapshotWriter w(dir_.string(), 3);
  EXPECT_THROW(w.set_compression(10), std::invalid_argument);
  w.set_compression(0);
  write_snapshot(w, 0, 0.0, 0);
  w.set_compression(6);
  write_snapshot(w, 1, 0.1, 1);
  EXPECT_EQ(read_h5(dir_ / "snap_000000.h5", "/stress").d, Particles(0.0).tau);
  EXPECT_EQ(read_h5(dir_ / "snap_000001.h5", "/stress").d, Particles(0.1).tau);
  EXPECT_EQ(filter_count(dir_ / "snap_000000.h5", "/stress"), 0);
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    EXPECT_EQ(filter_count(dir_ / "snap_000001.h5", "/stress"), 2); // shuffle + deflate
  }
}
