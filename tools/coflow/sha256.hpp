#pragma once
// SHA-256 of some bytes, as 64 lowercase hex digits (libcrypto): the names of the files
// coflow launch copies (content-addressed, so an unchanged file is not copied again).
#include <string>

namespace coflow::tools {

std::string sha256_hex(const std::string& bytes);

}  // namespace coflow::tools
