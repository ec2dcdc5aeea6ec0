// Output helpers shared by every module: files appear complete or not at all.
// Every writer goes through AtomicFile: the bytes go to `path.tmp`, each write(2) and the
// close(2) are checked, and only a complete temporary is renamed onto `path`. On a failure
// (disk full, permission, read-only file system) the temporary is removed and an
// OutputError names the final file and the reason (docs/reliability.md).
#pragma once

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace grainflow {

/// A file could not be written (the message names the final file and the system's reason).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One file written through `path.tmp` and a rename on commit(). Destroyed without commit()
/// (or after a failure), the temporary is removed and `path` is left as it was.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(const char* data, std::size_t size);
  void write(const std::string& s) { write(s.data(), s.size()); }
  /// Closes the temporary, checks it and renames it onto path().
  void commit();
  /// Removes the temporary; path() is left as it was.
  void abandon() noexcept;
  bool open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const std::string& action, int error);
  std::string path_, tmp_;
  int fd_ = -1;
};

/// Writes `content` to `path` through a temporary file in the same directory and a rename,
/// so a reader (or a crash) never sees half a file. Throws OutputError.
void write_file_atomic(const std::string& path, const std::string& content);
/// The whole file as text; throws InputError naming the file if it cannot be read.
std::string read_text_file(const std::string& path);

/// Creates a directory (and parents); throws OutputError naming it if that fails.
void make_directories(const std::string& dir);

/// A CSV file with a header line, written to `path.tmp` and renamed on close(). A run
/// stopped by an error destroys the writer, which keeps what was written (complete rows).
/// A non-finite value is refused (OutputError naming the file, the column, the row and the
/// time) unless its column was declared with allow_undefined (NaN: empty cell, the reason
/// is the caller's to document) or allow_infinite (+-inf written as inf / -inf).
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& columns, int precision = 12);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  void allow_undefined(const std::string& column);
  void allow_infinite(const std::string& column);
  void row(const std::vector<double>& values);
  void flush();
  void close();
  std::size_t columns() const { return columns_.size(); }

 private:
  std::size_t column_index(const std::string& column) const;
  [[noreturn]] void refuse(std::size_t row, std::size_t column, double value, const std::vector<double>& values);
  AtomicFile file_;
  std::vector<std::string> columns_;
  std::vector<char> undefined_ok_, infinite_ok_;
  std::ostringstream buffer_;
  std::size_t rows_ = 0;
  bool closed_ = false;
};

/// One progress line on stderr with percentage and ETA, at most every `min_interval` seconds;
/// silent when stderr is not a terminal unless forced.
class Progress {
 public:
  Progress(std::string label, double total, bool enabled = true);
  void update(double done);
  void finish();

 private:
  std::string label_;
  double total_;
  bool enabled_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_;
  double last_fraction_ = -1.0;
};

/// Seconds since an arbitrary origin (monotonic).
double wall_seconds();

}  // namespace grainflow
