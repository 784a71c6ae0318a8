// syscall(SYS_gettid) answered from a per-thread cache, in this executable only.
//
// Why: Debian's Fast DDS 2.9.1 keeps its debug assertions (built without NDEBUG), and a
// reader's WriterProxy asserts that the calling thread owns the reader's mutex by comparing
// the owner with syscall(SYS_gettid), several times for every data and heartbeat submessage:
// 7.6 gettid system calls per sample `coflow record` took (perf stat), about a quarter of its
// CPU on this VM, where a system call costs about 1 us (docs/recording.md, "Cost").
//
// How: the dynamic linker binds libfastrtps's call to syscall() to this definition, the
// executable's, before libc's. A thread's id never changes, so the cached one is exact; a
// forked child's thread is a new one, so a fork drops every cache. Any other number is
// libc's syscall(), with the six argument registers passed on as they are (what libc's own
// syscall() reads, whatever the call passed).
#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdarg>

namespace {

using SyscallFn = long (*)(long, ...);

std::atomic<unsigned> fork_generation{1};
thread_local unsigned cached_generation = 0;  // trivial thread_locals: no initialiser call
thread_local long cached_tid = 0;

void forget_tids() { fork_generation.fetch_add(1, std::memory_order_relaxed); }
[[maybe_unused]] const int kAtforkRegistered = pthread_atfork(nullptr, nullptr, forget_tids);

// Looked up on first use; no function-local static, whose guard may wait on a futex through
// syscall() again.
std::atomic<SyscallFn> libc_fn{nullptr};
SyscallFn libc_syscall() {
  SyscallFn f = libc_fn.load(std::memory_order_acquire);
  if (f == nullptr) {
    f = reinterpret_cast<SyscallFn>(dlsym(RTLD_NEXT, "syscall"));
    libc_fn.store(f, std::memory_order_release);
  }
  return f;
}

}  // namespace

extern "C" long syscall(long number, ...) noexcept {
  if (number == SYS_gettid) {
    const unsigned generation = fork_generation.load(std::memory_order_relaxed);
    if (cached_generation != generation) {
      cached_tid = static_cast<long>(gettid());
      cached_generation = generation;
    }
    return cached_tid;
  }
  va_list args;
  va_start(args, number);
  long a[6];
  for (long& x : a) x = va_arg(args, long);
  va_end(args);
  const SyscallFn f = libc_syscall();
  if (f == nullptr) {
    errno = ENOSYS;
    return -1;
  }
  return f(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}
