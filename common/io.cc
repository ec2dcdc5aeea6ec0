#include "common/io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "common/output_set.h"
#include "common/parameters.h"

namespace grainflow {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int error = errno;
    throw OutputError("cannot write " + path_ + ": " + std::strerror(error));
  }
}

AtomicFile::~AtomicFile() { abandon(); }

void AtomicFile::abandon() noexcept {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
}

void AtomicFile::fail(const std::string& action, int error) {
  abandon();
  throw OutputError("cannot " + action + " " + path_ + ": " + std::strerror(error));
}

void AtomicFile::write(const char* data, std::size_t size) {
  if (fd_ < 0) throw OutputError("cannot write " + path_ + ": the file is already closed");
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write", errno);
    }
    data += n;
    size -= std::size_t(n);
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw OutputError("cannot write " + path_ + ": the file is already closed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(tmp_.c_str());
    throw OutputError("cannot write " + path_ + ": " + std::strerror(error));
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp_.c_str());
    throw OutputError("cannot write " + path_ + " (rename of the temporary): " + std::strerror(error));
  }
  note_written(path_);
}

void write_file_atomic(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f.write(content);
  f.commit();
}

void make_directories(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create directory " + dir + ": " + ec.message());
}

namespace {
// Rows are formatted into memory and handed to the file in blocks of this size.
constexpr std::size_t kCsvBlock = 1 << 20;
}  // namespace

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns, int precision)
    : file_(path), columns_(columns), undefined_ok_(columns.size(), 0), infinite_ok_(columns.size(), 0) {
  buffer_ << std::setprecision(precision);
  for (std::size_t i = 0; i < columns.size(); ++i) buffer_ << (i ? "," : "") << columns[i];
  buffer_ << '\n';
}

CsvWriter::~CsvWriter() {
  try {
    close();
  } catch (...) {
  }
}

std::size_t CsvWriter::column_index(const std::string& column) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == column) return i;
  throw std::logic_error("CsvWriter " + file_.path() + ": no column " + column);
}

void CsvWriter::allow_undefined(const std::string& column) { undefined_ok_[column_index(column)] = 1; }
void CsvWriter::allow_infinite(const std::string& column) { infinite_ok_[column_index(column)] = 1; }

void CsvWriter::refuse(std::size_t row, std::size_t column, double value, const std::vector<double>& values) {
  std::ostringstream m;
  m << "refusing to write " << file_.path() << ": column " << (column < columns_.size() ? columns_[column] : "?")
    << " is " << value << " in data row " << row + 1;
  if (!columns_.empty() && (columns_[0] == "t" || columns_[0] == "time") && column > 0 && !values.empty())
    m << " (t = " << values[0] << ")";
  closed_ = true;
  file_.abandon();
  throw OutputError(m.str());
}

void CsvWriter::row(const std::vector<double>& values) {
  if (closed_) throw OutputError("cannot write " + file_.path() + ": the file is already closed");
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    const bool nan = std::isnan(v), inf = std::isinf(v);
    if (nan && !(i < undefined_ok_.size() && undefined_ok_[i])) refuse(rows_, i, v, values);
    if (inf && !(i < infinite_ok_.size() && infinite_ok_[i])) refuse(rows_, i, v, values);
    if (i) buffer_ << ',';
    if (nan) continue;  // undefined: empty cell
    if (inf)
      buffer_ << (v > 0 ? "inf" : "-inf");
    else
      buffer_ << v;
  }
  buffer_ << '\n';
  ++rows_;
  if (std::size_t(buffer_.tellp()) >= kCsvBlock) flush();
}

void CsvWriter::flush() {
  if (closed_) return;
  const std::string s = buffer_.str();
  buffer_.str(std::string());
  try {
    file_.write(s);
  } catch (...) {
    closed_ = true;
    throw;
  }
}

void CsvWriter::close() {
  if (closed_) return;
  flush();
  closed_ = true;
  file_.commit();
}

double wall_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
Progress::Progress(std::string label, double total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(double done) {
  if (!enabled_ || total_ <= 0) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  const double fraction = std::min(1.0, std::max(0.0, done / total_));
  // On a terminal refresh twice a second; in a log, one line every 10 %.
  if (tty_ ? since_last < 0.5 : std::floor(fraction * 10) == std::floor(last_fraction_ * 10)) return;
  last_ = now;
  last_fraction_ = fraction;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::ostringstream line;
  line << label_ << ": " << std::fixed << std::setprecision(1) << 100 * fraction << " %, elapsed "
       << std::setprecision(0) << elapsed << " s, ETA ";
  // Below 1 % done the rate is the start-up's (set-up, the first small steps): an ETA from it
  // would be off by orders of magnitude, so none is given.
  if (fraction >= 0.01)
    line << elapsed * (1 - fraction) / fraction << " s";
  else
    line << "--";
  std::cerr << (tty_ ? "\r" : "") << line.str() << (tty_ ? "   " : "\n") << std::flush;
}

void Progress::finish() {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::cerr << (tty_ ? "\r" : "") << label_ << ": done in " << std::fixed << std::setprecision(1) << elapsed
            << " s" << (tty_ ? "                    \n" : "\n") << std::flush;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace grainflow
