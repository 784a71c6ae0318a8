#pragma once
// The recorder's byte sink: a file, written through stdio's buffer.

#include <cstdio>
#include <stdexcept>
#include <string>

#include "coflow/mcap/writer.hpp"

namespace coflow::record {

// Bad input the user gave (an unwritable file, a bad recording): one line, exit status 2.
class RecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FileSink : public mcap::ByteSink {
 public:
  // Throws RecordError naming the file and why it cannot be written.
  explicit FileSink(const std::string& path);
  ~FileSink() override;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  bool write(const std::uint8_t* data, std::size_t size) override;
  // Flushes and closes; false when a byte did not reach the file.
  bool close();

 private:
  std::FILE* f_{nullptr};
};

}  // namespace coflow::record
