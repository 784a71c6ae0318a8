// libFuzzer target (clang -fsanitize=fuzzer,address), built only with
// -DCOFLOW_MOCAP_FUZZER=ON; off the test path. Run:
//   ./fuzz_natnet -max_total_time=60 CORPUS_DIR
#include <cstddef>
#include <cstdint>
#include <vector>

#include "coflow/mocap/capture_reader.hpp"
#include "coflow/mocap/natnet_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace coflow::mocap;
  NatNetDecoder detect;
  (void)detect.decode(data, size);
  NatNetDecoder as30;
  as30.set_version({3, 0});
  (void)as30.decode(data, size);
  NatNetDecoder as41;
  as41.set_version({4, 1});
  (void)as41.decode(data, size);
  std::vector<UdpDatagram> out;
  CaptureStats stats;
  (void)parse_capture(data, size, out, stats);
  return 0;
}
