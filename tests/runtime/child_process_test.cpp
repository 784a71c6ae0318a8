// runtime::ChildProcess: an argument vector (no shell), output to a file, exit status and
// signals said plainly, bounded waits on a pidfd.
#include "coflow/runtime/child_process.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

using namespace std::chrono_literals;
using coflow::runtime::ChildProcess;
namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("coflow_child_" + std::to_string(getpid()) + "_" + name);
}

TEST(ChildProcess, GivenAnArgumentWithShellSyntaxThenItIsPassedAsOneArgument) {
  const fs::path out = temp("echo.txt");
  const fs::path pwned = temp("PWNED");
  coflow::runtime::SpawnOptions o;
  o.output_path = out.string();
  ChildProcess c("/bin/echo", {"x';touch " + pwned.string() + ";'", "two"}, o);
  ASSERT_TRUE(c.wait(10s));
  EXPECT_EQ(c.describe(), "exited with status 0");
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "x';touch " + pwned.string() + ";' two\n");
  EXPECT_FALSE(fs::exists(pwned));
  fs::remove(out);
}

TEST(ChildProcess, GivenAChildKilledBySignalThenItIsSaidByName) {
  ChildProcess c("/bin/sh", {"-c", "kill -KILL $$"});
  ASSERT_TRUE(c.wait(10s));
  EXPECT_EQ(c.describe(), "killed by SIGKILL");
  ChildProcess d("/bin/sh", {"-c", "exit 3"});
  ASSERT_TRUE(d.wait(10s));
  EXPECT_EQ(d.describe(), "exited with status 3");
}

// Linux's wait status: the signal in the low 7 bits, 0x80 when a core was written.
TEST(ChildProcess, GivenAWaitStatusWithACoreThenTheDescriptionSaysSo) {
  EXPECT_EQ(coflow::runtime::describe_wait_status(SIGSEGV | 0x80),
            "killed by SIGSEGV (core dumped)");
  EXPECT_EQ(coflow::runtime::describe_wait_status(SIGSEGV), "killed by SIGSEGV");
}

TEST(ChildProcess, GivenAMissingExecutableThenItExitsWith127) {
  ChildProcess c("/nonexistent/coflow_nothing", {});
  ASSERT_TRUE(c.wait(10s));
  EXPECT_EQ(c.describe(), "exited with status 127");
  EXPECT_EQ(coflow::runtime::run_to_end("/nonexistent/coflow_nothing", {}), -1);
}

TEST(ChildProcess, GivenARunningChildThenABoundedWaitReturnsAndStopTerminatesIt) {
  ChildProcess c("/bin/sleep", {"30"});
  EXPECT_FALSE(c.wait(20ms));
  EXPECT_FALSE(c.exited());
  c.stop(5s);
  ASSERT_TRUE(c.exited());
  EXPECT_EQ(c.describe(), "killed by SIGTERM");
}

TEST(ChildProcess, GivenSeveralChildrenThenWaitAnyReturnsTheOneThatExitedOrTheExtraDescriptor) {
  std::vector<ChildProcess> kids;
  kids.emplace_back("/bin/sleep", std::vector<std::string>{"30"});
  kids.emplace_back("/bin/true", std::vector<std::string>{});
  int idx = -1;
  for (int i = 0; i < 100 && idx < 0; ++i) idx = coflow::runtime::wait_any(kids, -1, 10s);
  EXPECT_EQ(idx, 1);
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  ASSERT_EQ(write(fds[1], "x", 1), 1);
  EXPECT_EQ(coflow::runtime::wait_any(kids, fds[0], 10s), -2);
  close(fds[0]);
  close(fds[1]);
  EXPECT_EQ(coflow::runtime::wait_any(kids, -1, 10ms), -1);  // the sleeper is still there
  kids[0].stop(5s);
}

TEST(ChildProcess, GivenABlockedSignalInTheParentThenTheChildStillGetsIt) {
  sigset_t set, old;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, &old);
  ChildProcess c("/bin/sleep", {"30"});
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  c.signal(SIGTERM);
  ASSERT_TRUE(c.wait(10s));
  EXPECT_EQ(c.describe(), "killed by SIGTERM");
}

}  // namespace
