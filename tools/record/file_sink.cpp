#include "file_sink.hpp"

#include <cerrno>
#include <cstring>

namespace coflow::record {

FileSink::FileSink(const std::string& path) : f_(std::fopen(path.c_str(), "wb")) {
  if (f_ == nullptr) throw RecordError(path + ": cannot write: " + std::strerror(errno));
}

FileSink::~FileSink() { close(); }

bool FileSink::write(const std::uint8_t* data, std::size_t size) {
  return f_ != nullptr && std::fwrite(data, 1, size, f_) == size;
}

bool FileSink::close() {
  if (f_ == nullptr) return true;
  const bool ok = std::fflush(f_) == 0 && std::ferror(f_) == 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  return ok && closed;
}

}  // namespace coflow::record
