#pragma once
// Access to the recorded NatNet data in ../shared/testdata/natnet (read in place, never
// copied into the repository).

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace coflow::mocap::test {

inline std::string natnet_dir() { return std::string(COFLOW_TESTDATA_DIR) + "/natnet"; }

inline bool have_natnet_data() {
  return std::filesystem::exists(natnet_dir() + "/mocapframe_packet_v3.bin");
}

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
}

inline std::vector<std::uint8_t> natnet_file(const std::string& name) {
  return read_bytes(natnet_dir() + "/" + name);
}

// CI (the environment variable CI set, as .ci/run does) must have the shared data: there a
// missing folder fails the test instead of skipping it, so that 19 tests cannot vanish
// from a green run unnoticed.
inline bool natnet_data_required() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) != "" && std::string(ci) != "0" &&
         std::string(ci) != "false";
}

}  // namespace coflow::mocap::test

#define COFLOW_REQUIRE_NATNET_DATA()                                                              \
  do {                                                                                            \
    if (!::coflow::mocap::test::have_natnet_data()) {                                             \
      if (::coflow::mocap::test::natnet_data_required()) {                                        \
        GTEST_FAIL() << "recorded NatNet data not found in "                                      \
                     << ::coflow::mocap::test::natnet_dir()                                       \
                     << " and CI is set (shared test data absent; set COFLOW_TESTDATA_DIR)";      \
      }                                                                                           \
      GTEST_SKIP() << "recorded NatNet data not found in " << ::coflow::mocap::test::natnet_dir() \
                   << " (shared test data absent; set COFLOW_TESTDATA_DIR)";                      \
    }                                                                                             \
  } while (0)
