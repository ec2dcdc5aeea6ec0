// Output helpers shared by every module: files appear complete or not at all.
#pragma once

#include <chrono>
#include <fstream>
#include <string>
#include <vector>

namespace grainflow {

/// Writes `content` to `path` through a temporary file in the same directory and a rename,
/// so a reader (or a crash) never sees half a file.
void write_file_atomic(const std::string& path, const std::string& content);
/// The whole file as text; throws InputError naming the file if it cannot be read.
std::string read_text_file(const std::string& path);

/// Creates a directory (and parents); throws InputError if that fails.
void make_directories(const std::string& dir);

/// A CSV file with a header line, written to `path.tmp` and renamed on close(). A run
/// stopped by an error calls close() too, so what was written is kept.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& columns, int precision = 12);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  void row(const std::vector<double>& values);
  void flush();
  void close();
  std::size_t columns() const { return n_columns_; }

 private:
  std::string path_;
  std::ofstream out_;
  std::size_t n_columns_;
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
