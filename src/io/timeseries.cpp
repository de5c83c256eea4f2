#include "io/timeseries.hpp"

#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <fcntl.h>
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
      throw std::invalid_argument(
          fmt::format("time series '{}': column name '{}' is not of the form [A-Za-z_][A-Za-z0-9_]*", path, c.name));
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
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (resume ? 0 : O_TRUNC), 0644);
  if (fd_ < 0)
    throw std::runtime_error(fmt::format("cannot open time series '{}' for writing: {}", path_, os_error(errno)));
  open_ = true;
  std::error_code size_ec;
  size_ = resume ? fs::file_size(path_, size_ec) : 0;

  std::string text;
  if (resume) {
    if (needs_newline) text = "\n";
  } else {
    text = header + '\n';
    for (const Column& c : columns_) text += fmt::format("# {} [{}]: {}\n", c.name, unit_text(c.unit), c.description);
  }
  try {
    if (!text.empty()) write_text(text, "writing the header");
  } catch (...) {
    close_quietly();
    throw;
  }
  write_sidecar();
}

TimeSeriesWriter::TimeSeriesWriter(TimeSeriesWriter&& other)
    : path_(std::move(other.path_)), columns_(std::move(other.columns_)), fd_(std::exchange(other.fd_, -1)),
      open_(std::exchange(other.open_, false)), failed_(other.failed_), size_(other.size_),
      pending_(std::move(other.pending_)) {}

TimeSeriesWriter& TimeSeriesWriter::operator=(TimeSeriesWriter&& other) {
  if (this != &other) {
    close_quietly();
    path_ = std::move(other.path_);
    columns_ = std::move(other.columns_);
    fd_ = std::exchange(other.fd_, -1);
    open_ = std::exchange(other.open_, false);
    failed_ = other.failed_;
    size_ = other.size_;
    pending_ = std::move(other.pending_);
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

std::string TimeSeriesWriter::markdown_table(const std::vector<Column>& columns) {
  std::string md = "| name | unit | description |\n| --- | --- | --- |\n";
  for (const Column& c : columns)
    md += fmt::format("| {} | {} | {} |\n", c.name, markdown_cell(unit_text(c.unit)), markdown_cell(c.description));
  return md;
}

void TimeSeriesWriter::write_sidecar() const {
  write_file_atomically(sidecar_path(), fmt::format("# Columns of `{}`\n\n", fs::path(path_).filename().string()) +
                                            markdown_table(columns_));
}

// Writes `text` (whole rows) at the end of the file. A partial write is cut back off: a full disk
// must not leave a torn row that a reader (or a restart) takes for data.
void TimeSeriesWriter::write_text(const std::string& text, const char* what) {
  if (failed_) throw std::runtime_error(fmt::format("time series '{}': an earlier write failed", path_));
  std::size_t done = 0;
  while (done < text.size()) {
    errno = 0;
    const ssize_t w = ::write(fd_, text.data() + done, text.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int err = w < 0 ? errno : EIO;
      failed_ = true;
      pending_.clear();
      const bool cut = ::ftruncate(fd_, static_cast<off_t>(size_)) == 0;
      throw std::runtime_error(fmt::format("time series '{}': {} failed: {}{}", path_, what, os_error(err),
                                           cut ? " (the file ends on its last whole row)" : ""));
    }
    done += static_cast<std::size_t>(w);
  }
  size_ += text.size();
}

void TimeSeriesWriter::write_row(const std::vector<double>& values) {
  if (!open_) throw std::logic_error(fmt::format("time series '{}': write_row after close()", path_));
  if (values.size() != columns_.size())
    throw std::invalid_argument(fmt::format("time series '{}': row has {} values, the file has {} columns ({})", path_,
                                            values.size(), columns_.size(), header_line(columns_)));
  if (failed_) throw std::runtime_error(fmt::format("time series '{}': an earlier write failed", path_));
  auto it = std::back_inserter(pending_);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) pending_ += ',';
    fmt::format_to(it, "{:.17g}", values[i]);
  }
  pending_ += '\n';
  if (pending_.size() >= (std::size_t{1} << 16)) {
    const std::string rows = std::move(pending_);
    pending_.clear();
    write_text(rows, "writing rows");
  }
}

void TimeSeriesWriter::flush() {
  if (!open_) throw std::logic_error(fmt::format("time series '{}': flush after close()", path_));
  if (pending_.empty()) return;
  const std::string rows = std::move(pending_);
  pending_.clear();
  write_text(rows, "flush");
}

void TimeSeriesWriter::close() {
  if (!open_) return;
  open_ = false;
  std::string rows;
  rows.swap(pending_);
  std::string error;
  if (!failed_ && !rows.empty()) {
    try {
      write_text(rows, "writing the last rows");
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (::close(fd_) != 0 && error.empty() && !failed_)
    error = fmt::format("time series '{}': closing failed: {}", path_, os_error(errno));
  fd_ = -1;
  if (!error.empty()) throw std::runtime_error(error);
}

} // namespace sloshsph
