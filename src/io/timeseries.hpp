#pragma once
// Time series output: one CSV file per series (energies, probes, forces, ...), one row per output time.
// File layout (docs/output_formats.md):
//   line 1       : the CSV header, the column names separated by ','
//   next lines   : one comment per column, "# name [unit]: description"
//   then         : the data rows, every value as "{:.17g}" (round-trips exactly to the same double)
// The names line comes first on purpose: numpy.genfromtxt(..., names=True, comments='#') takes the first
// line it meets, comment or not, as the names; comments after it are skipped by genfromtxt and by
// pandas.read_csv(..., comment='#').
// A sidecar <path without .csv>.columns.md holds the same column list as a Markdown table.
#include <string>
#include <vector>

namespace sloshsph {

struct Column {
  std::string name;        // [A-Za-z_][A-Za-z0-9_]* (so numpy/pandas keep it as it is), unique in a file
  std::string unit;        // SI unit, e.g. "m/s"; "" is written as "-" (dimensionless)
  std::string description; // one line
};

class TimeSeriesWriter {
 public:
  // Creates (truncates) <path> and writes the header, or with append = true reopens an existing file for a
  // restarted run: its names line must match `columns` (else std::runtime_error), a partial last row left by
  // a crash is cut off, and rows are appended after the existing ones. A missing or empty file is created as
  // with append = false. The sidecar is (re)written in both cases, atomically.
  // Throws std::invalid_argument for bad columns, std::runtime_error (message names the path) when a file
  // cannot be opened or written.
  TimeSeriesWriter(const std::string& path, std::vector<Column> columns, bool append = false);
  ~TimeSeriesWriter(); // flushes and closes; a failure there is reported on stderr (call close() to get it thrown)
  TimeSeriesWriter(TimeSeriesWriter&& other);
  TimeSeriesWriter& operator=(TimeSeriesWriter&& other);
  TimeSeriesWriter(const TimeSeriesWriter&) = delete;
  TimeSeriesWriter& operator=(const TimeSeriesWriter&) = delete;

  // One row; values.size() must equal columns().size(), else std::invalid_argument. Rows are buffered:
  // call flush() at the rate the data should become visible (a failed buffered write throws here or there).
  // The file always ends on a whole row: a write that fails (disk full, I/O error) is cut back off the
  // file, the error names the file, and the writer then refuses further rows (std::runtime_error).
  void write_row(const std::vector<double>& values);
  void flush(); // std::runtime_error when the data cannot be written (disk full, I/O error)
  void close(); // flush and close; later write_row/flush calls throw std::logic_error
  const std::vector<Column>& columns() const { return columns_; }
  const std::string& path() const { return path_; }
  std::string sidecar_path() const;

  // The sidecar's name for a series file: "a/b.csv" -> "a/b.columns.md", "a/b" -> "a/b.columns.md".
  static std::string sidecar_path_for(const std::string& csv_path);
  // The names line written first in the file: "time,x,y".
  static std::string header_line(const std::vector<Column>& columns);
  // The columns as a Markdown table `| name | unit | description |` (the sidecar's, and docs/outputs.md's).
  static std::string markdown_table(const std::vector<Column>& columns);

 private:
  void write_text(const std::string& text, const char* what);
  void close_quietly() noexcept; // destructor and move assignment: report a failure on stderr
  void write_sidecar() const;

  std::string path_;
  std::vector<Column> columns_;
  int fd_ = -1;
  bool open_ = false;
  bool failed_ = false;         // a write failed: the file was cut back to its last whole row
  unsigned long long size_ = 0; // bytes of whole rows (and the header) in the file
  std::string pending_;         // whole rows not written yet
};

} // namespace sloshsph
