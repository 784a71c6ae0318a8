#pragma once
// A CSV file written row by row. Rows are buffered and flushed at least every
// `flush_rows` rows and on close, so a crash loses at most that many rows.

#include <cstdio>
#include <string>
#include <vector>

namespace coflow::runtime {

class CsvRecorder {
 public:
  // Creates parent folders; replaces an existing file. Throws std::runtime_error.
  CsvRecorder(const std::string& path, const std::vector<std::string>& header,
              std::size_t flush_rows = 100);
  ~CsvRecorder();
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  // One row; the count must match the header. Doubles are written with 9 significant
  // digits ("%.9g"), which round-trips every value a 1 kHz run needs and keeps files small.
  void row(const std::vector<double>& values);
  void flush();
  std::size_t rows() const { return rows_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_{nullptr};
  std::size_t columns_;
  std::size_t flush_rows_;
  std::size_t rows_{0};
  std::string line_;
};

}  // namespace coflow::runtime
