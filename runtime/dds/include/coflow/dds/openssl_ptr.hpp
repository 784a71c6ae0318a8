#pragma once
// Owning pointers to OpenSSL objects, each freed by its own *_free function: shared by the
// DDS Security checks (runtime/dds) and `coflow security` (tools/security).
#include <memory>

namespace coflow::dds {

template <class T, void (*Free)(T*)>
struct FreeWith {
  void operator()(T* p) const { Free(p); }
};

template <class T, void (*Free)(T*)>
using OpenSslPtr = std::unique_ptr<T, FreeWith<T, Free>>;

}  // namespace coflow::dds
