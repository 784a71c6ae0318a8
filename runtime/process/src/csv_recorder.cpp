#include "coflow/runtime/csv_recorder.hpp"

#include <filesystem>
#include <stdexcept>

namespace coflow::runtime {

CsvRecorder::CsvRecorder(const std::string& path, const std::vector<std::string>& header,
                         std::size_t flush_rows)
    : path_(path), columns_(header.size()), flush_rows_(flush_rows == 0 ? 1 : flush_rows) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error("cannot write " + path);
  std::string h;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i > 0) h += ',';
    h += header[i];
  }
  h += '\n';
  std::fputs(h.c_str(), file_);
}

CsvRecorder::~CsvRecorder() {
  if (file_ != nullptr) {
    std::fflush(file_);
    std::fclose(file_);
  }
}

void CsvRecorder::row(const std::vector<double>& values) {
  if (values.size() != columns_) {
    throw std::invalid_argument(path_ + ": row has " + std::to_string(values.size()) +
                                " values, header has " + std::to_string(columns_));
  }
  line_.clear();
  char buf[32];
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) line_ += ',';
    std::snprintf(buf, sizeof buf, "%.9g", values[i]);
    line_ += buf;
  }
  line_ += '\n';
  std::fputs(line_.c_str(), file_);
  if (++rows_ % flush_rows_ == 0) std::fflush(file_);
}

void CsvRecorder::flush() { std::fflush(file_); }

}  // namespace coflow::runtime
