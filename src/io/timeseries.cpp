#include "io/timeseries.hpp"

#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <set>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <unistd.h>

namespace sloshsph {

using fileutil::os_error;
using fileutil::write_file_atomically;

namespace {

namespace fs = std::filesystem;


bool is_identifier(const std::string& s) {
  if (s.empty()) return false;
  const auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(s.front())) return false;
  for (char c : s)
    if (!alpha(c) && !digit(c)) return false;
  return true;
}

bool has_line_break(const std::string& s) { return s.find_first_of("\r\n") != std::string::npos; }

void validate_columns(const std::string& path, const std::vector<Column>& columns) {
  if (columns.empty()) throw std::invalid_argument(fmt::format("time series '{}': no columns", path));
  std::set<std::string> seen;
  for (const Column& c : columns) {
    if (!is_identifier(c.name))
      throw std::invalid_argument(fmt::format(
          "time series '{}': column name '{}' is not of the form [A-Za-z_][A-Za-z0-9_]*", path, c.name));
    if (!seen.insert(c.name).second)
      throw std::invalid_argument(fmt::format("time series '{}': duplicate column '{}'", path, c.name));
    if (has_line_break(c.unit) || has_line_break(c.description))
      throw std::invalid_argument(
          fmt::format("time series '{}': unit or description of column '{}' has a line break", path, c.name));
  }
}

std::string unit_text(const std::string& unit) { return unit.empty() ? std::string("-") : unit; }

std::string markdown_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}


// Offset just past the last '\n' of the file (0 when there is none).
std::uintmax_t end_of_last_line(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read time series '{}' to append to it", path));
  constexpr std::uintmax_t block = 65536;
  std::string buf;
  std::uintmax_t end = size;
  while (end > 0) {
    const std::uintmax_t begin = end > block ? end - block : 0;
    buf.resize(static_cast<std::size_t>(end - begin));
    in.seekg(static_cast<std::streamoff>(begin));
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (!in) throw std::runtime_error(fmt::format("cannot read time series '{}' to append to it", path));
    const std::size_t nl = buf.rfind('\n');
    if (nl != std::string::npos) return begin + nl + 1;
    end = begin;
  }
  return 0;
}

} // namespace

std::string TimeSeriesWriter::sidecar_path_for(const std::string& csv_path) {
  fs::path p(csv_path);
  if (p.extension() == ".csv") return p.replace_extension(".columns.md").string();
  return csv_path + ".columns.md";
}

std::string TimeSeriesWriter::header_line(const std::vector<Column>& columns) {
  std::string line;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) line += ',';
    line += columns[i].name;
  }
  return line;
}

TimeSeriesWriter::TimeSeriesWriter(const std::string& path, std::vector<Column> columns, bool append)
    : path_(path), columns_(std::move(columns)) {
  validate_columns(path_, columns_);
  const std::string header = header_line(columns_);

  bool resume = false;        // append to an existing series
  bool needs_newline = false; // the existing file ends inside its names line
  std::error_code ec;
  if (append && fs::is_regular_file(path_, ec)) {
    const std::uintmax_t size = fs::file_size(path_, ec);
    if (ec) throw std::runtime_error(fmt::format("cannot stat time series '{}': {}", path_, ec.message()));
    if (size > 0) {
      resume = true;
      std::string first;
      {
        std::ifstream in(path_, std::ios::binary);
        if (!in || !std::getline(in, first))
          throw std::runtime_error(fmt::format("cannot read time series '{}' to append to it", path_));
      }
      if (!first.empty() && first.back() == '\r') first.pop_back();
      if (first != header)
        throw std::runtime_error(fmt::format(
            "cannot append to time series '{}': its columns '{}' differ from the writer's '{}'", path_, first, header));
      // A crash can leave a partial last row: cut it, the restarted run writes that time again.
      const std::uintmax_t keep = end_of_last_line(path_, size);
      if (keep == 0) {
        needs_newline = true;
      } else if (keep < size) {
        fs::resize_file(path_, keep, ec);
        if (ec)
          throw std::runtime_error(
              fmt::format("cannot cut the partial last row of time series '{}': {}", path_, ec.message()));
      }
    }
  }

  errno = 0;
  out_.open(path_, std::ios::binary | std::ios::out | (resume ? std::ios::app : std::ios::trunc));
  if (!out_.is_open())
    throw std::runtime_error(fmt::format("cannot open time series '{}' for writing: {}", path_, os_error(errno)));
  open_ = true;

  std::string text;
  if (resume) {
    if (needs_newline) text = "\n";
  } else {
    text = header + '\n';
    for (const Column& c : columns_)
      text += fmt::format("# {} [{}]: {}\n", c.name, unit_text(c.unit), c.description);
  }
  if (!text.empty()) {
    out_.write(text.data(), static_cast<std::streamsize>(text.size()));
    out_.flush();
    check_stream("writing the header");
  }
  write_sidecar();
}

TimeSeriesWriter::TimeSeriesWriter(TimeSeriesWriter&& other)
    : path_(std::move(other.path_)),
      columns_(std::move(other.columns_)),
      out_(std::move(other.out_)),
      open_(std::exchange(other.open_, false)),
      row_(std::move(other.row_)) {}

TimeSeriesWriter& TimeSeriesWriter::operator=(TimeSeriesWriter&& other) {
  if (this != &other) {
    close_quietly();
    path_ = std::move(other.path_);
    columns_ = std::move(other.columns_);
    out_ = std::move(other.out_);
    open_ = std::exchange(other.open_, false);
    row_ = std::move(other.row_);
  }
  return *this;
}

TimeSeriesWriter::~TimeSeriesWriter() { close_quietly(); }

void TimeSeriesWriter::close_quietly() noexcept {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sloshsph: %s\n", e.what());
  }
}

std::string TimeSeriesWriter::sidecar_path() const { return sidecar_path_for(path_); }

void TimeSeriesWriter::write_sidecar() const {
  std::string md = fmt::format("# Columns of `{}`\n\n", fs::path(path_).filename().string());
  md += "| name | unit | description |\n| --- | --- | --- |\n";
  for (const Column& c : columns_)
    md += fmt::format("| {} | {} | {} |\n", c.name, markdown_cell(unit_text(c.unit)), markdown_cell(c.description));
  write_file_atomically(sidecar_path(), md);
}

void TimeSeriesWriter::check_stream(const char* what) {
  if (!out_) {
    const int err = errno;
    throw std::runtime_error(fmt::format("time series '{}': {} failed: {}", path_, what, os_error(err)));
  }
}

void TimeSeriesWriter::write_row(const std::vector<double>& values) {
  if (!open_) throw std::logic_error(fmt::format("time series '{}': write_row after close()", path_));
  if (values.size() != columns_.size())
    throw std::invalid_argument(fmt::format("time series '{}': row has {} values, the file has {} columns ({})",
                                            path_, values.size(), columns_.size(), header_line(columns_)));
  row_.clear();
  auto it = std::back_inserter(row_);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) row_ += ',';
    fmt::format_to(it, "{:.17g}", values[i]);
  }
  row_ += '\n';
  errno = 0;
  out_.write(row_.data(), static_cast<std::streamsize>(row_.size()));
  check_stream("writing a row");
}

void TimeSeriesWriter::flush() {
  if (!open_) throw std::logic_error(fmt::format("time series '{}': flush after close()", path_));
  errno = 0;
  out_.flush();
  check_stream("flush");
}

void TimeSeriesWriter::close() {
  if (!open_) return;
  open_ = false;
  errno = 0;
  out_.flush();
  const bool flushed = static_cast<bool>(out_);
  const int err = errno;
  out_.close();
  if (!flushed || out_.fail())
    throw std::runtime_error(fmt::format("time series '{}': writing the last rows failed: {}", path_,
                                         os_error(err != 0 ? err : errno)));
}

} // namespace sloshsph
