#include "common/io.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "common/parameters.h"

namespace grainflow {

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write " + tmp);
    out << content;
    out.flush();
    if (!out) throw InputError("error while writing " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

void make_directories(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("cannot create directory " + dir + ": " + ec.message());
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns, int precision)
    : path_(path), out_(path + ".tmp", std::ios::trunc), n_columns_(columns.size()) {
  if (!out_) throw InputError("cannot write " + path + ".tmp");
  out_ << std::setprecision(precision);
  for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
  out_ << '\n';
}

CsvWriter::~CsvWriter() {
  try {
    close();
  } catch (...) {
  }
}

void CsvWriter::row(const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) out_ << (i ? "," : "") << values[i];
  out_ << '\n';
}

void CsvWriter::flush() { out_.flush(); }

void CsvWriter::close() {
  if (closed_) return;
  closed_ = true;
  out_.close();
  std::error_code ec;
  std::filesystem::rename(path_ + ".tmp", path_, ec);
  if (ec) throw InputError("cannot rename " + path_ + ".tmp: " + ec.message());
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
  const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0.0;
  std::ostringstream line;
  line << label_ << ": " << std::fixed << std::setprecision(1) << 100 * fraction << " %, elapsed "
       << std::setprecision(0) << elapsed << " s, ETA " << eta << " s";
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
