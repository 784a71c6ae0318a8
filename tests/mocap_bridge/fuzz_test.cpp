// Seeded mutation fuzzing of the NatNet decoder and the capture reader, in the test suite
// (the libFuzzer target fuzz_natnet.cpp explores further, off the test path). Every
// mutated input sits in an exactly sized heap buffer, so that AddressSanitizer builds
// catch any read past its end. COFLOW_PROPERTY_CASES raises the count.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "coflow/mocap/capture_reader.hpp"
#include "coflow/mocap/natnet_decoder.hpp"
#include "coflow/mocap/natnet_encoder.hpp"
#include "testdata.hpp"

namespace coflow::mocap {
namespace {

std::size_t cases(std::size_t fallback) {
  if (const char* s = std::getenv("COFLOW_PROPERTY_CASES")) {
    const long long n = std::atoll(s);
    if (n > 0) return static_cast<std::size_t>(n);
  }
  return fallback;
}

std::vector<std::vector<std::uint8_t>> seeds() {
  std::vector<std::vector<std::uint8_t>> out;
  if (test::have_natnet_data()) {
    for (const char* f :
         {"mocapframe_packet_v3.bin", "mocapframe_packet_occluded_v3.bin", "modeldef_packet_v3.bin",
          "serverinfo_packet_v3.bin", "echoresponse_packet_v3.bin", "connect_packet_v3.bin"}) {
      out.push_back(test::natnet_file(f));
    }
  } else if (test::natnet_data_required()) {
    ADD_FAILURE() << "recorded NatNet data not found in " << test::natnet_dir()
                  << " and CI is set: the fuzzer lacks its recorded seeds";
  }
  // Encoded frames in every layout, so the 4.1 section sizes get mutated too.
  std::vector<std::uint8_t> buf(kMaxNatNetPacketBytes);
  NatNetFrame f;
  f.frame_number = 7;
  f.rigid_body_count = 3;
  for (std::size_t i = 0; i < 3; ++i) {
    f.rigid_bodies[i].id = static_cast<std::int32_t>(i);
    f.rigid_bodies[i].qw = 1.0f;
    f.rigid_bodies[i].params = 1;
  }
  f.labeled_markers_stored = 2;
  for (const NatNetVersion v : {NatNetVersion{3, 0}, NatNetVersion{4, 1}}) {
    const std::size_t n = encode_frame(f, v, buf.data(), buf.size());
    out.emplace_back(buf.begin(), buf.begin() + static_cast<long>(n));
    NatNetModelDefinitions m;
    m.marker_sets.push_back({"a", {"x", "y"}});
    m.rigid_bodies.push_back({"a", 1, -1, {0, 0, 0}, {{0.f, 0.f, 0.f}}, {0}, {"x"}});
    const std::size_t k = encode_model_definitions(m, v, buf.data(), buf.size());
    out.emplace_back(buf.begin(), buf.begin() + static_cast<long>(k));
  }
  return out;
}

void mutate(std::vector<std::uint8_t>& p, std::mt19937& rng) {
  const int kind = static_cast<int>(rng() % 7);
  const std::size_t n = p.size();
  switch (kind) {
    case 0:  // bit flips
      for (int i = 0, k = 1 + static_cast<int>(rng() % 4); i < k && n > 0; ++i) {
        p[rng() % n] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      }
      break;
    case 1:  // truncation (header left claiming the old length, or fixed up)
      if (n > 0) {
        p.resize(rng() % n);
        if (p.size() >= 4 && (rng() & 1)) {
          p[2] = static_cast<std::uint8_t>((p.size() - 4) & 0xFF);
          p[3] = static_cast<std::uint8_t>((p.size() - 4) >> 8);
        }
      }
      break;
    case 2: {  // count inflation: a large, negative or off-by-one int32 somewhere
      if (n < 8) break;
      const std::size_t at = 4 + (rng() % (n - 7));
      const std::int32_t values[] = {-1, -2147483647 - 1, 2147483647, 65536, 1000, 2, 65};
      std::int32_t v = values[rng() % 7];
      if (rng() % 3 == 0) v = static_cast<std::int32_t>(p[at]) + 1;
      const auto u = static_cast<std::uint32_t>(v);
      for (int i = 0; i < 4; ++i)
        p[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(u >> (8 * i));
      break;
    }
    case 3:  // header length field
      if (n >= 4) {
        p[2] = static_cast<std::uint8_t>(rng());
        p[3] = static_cast<std::uint8_t>(rng());
      }
      break;
    case 4:  // message id
      if (n >= 2) p[0] = static_cast<std::uint8_t>(rng() % 16);
      break;
    case 5:  // insert random bytes
      if (n > 0) {
        const std::size_t at = rng() % n;
        const std::size_t k = 1 + rng() % 8;
        std::vector<std::uint8_t> ins(k);
        for (auto& b : ins) b = static_cast<std::uint8_t>(rng());
        p.insert(p.begin() + static_cast<long>(at), ins.begin(), ins.end());
      }
      break;
    default:  // delete bytes
      if (n > 1) {
        const std::size_t at = rng() % n;
        const std::size_t k = 1 + rng() % std::min<std::size_t>(8, n - at);
        p.erase(p.begin() + static_cast<long>(at), p.begin() + static_cast<long>(at + k));
      }
      break;
  }
}

TEST(NatNetFuzz, MutatedPacketsNeverCrashAndResultsStayInBounds) {
  const auto seed_packets = seeds();
  ASSERT_FALSE(seed_packets.empty());
  const std::size_t n_cases = cases(200'000);
  std::mt19937 rng(20190529);
  NatNetDecoder as30;
  as30.set_version({3, 0});
  NatNetDecoder as41;
  as41.set_version({4, 1});
  NatNetDecoder detect;
  std::size_t accepted = 0;
  for (std::size_t i = 0; i < n_cases; ++i) {
    std::vector<std::uint8_t> p = seed_packets[i % seed_packets.size()];
    const int rounds = 1 + static_cast<int>(rng() % 3);
    for (int r = 0; r < rounds; ++r) mutate(p, rng);
    p.shrink_to_fit();  // exact-size allocation for ASan
    for (NatNetDecoder* d : {&as30, &as41, &detect}) {
      const ParseError e = d->decode(p.data(), p.size());
      if (e == ParseError::kOk) {
        ++accepted;
        if (d->message() == MessageId::kFrameOfData) {
          ASSERT_LE(d->frame().rigid_body_count, kMaxRigidBodies);
          ASSERT_LE(d->frame().labeled_markers_stored, kMaxLabeledMarkers);
          ASSERT_GE(d->frame().labeled_marker_count, 0);
        }
      } else {
        ASSERT_LT(static_cast<std::size_t>(e), static_cast<std::size_t>(ParseError::kCount_));
      }
    }
  }
  // Every rejection is counted: packets = accepted + rejected over the three decoders.
  const std::uint64_t total = as30.stats().packets + as41.stats().packets + detect.stats().packets;
  const std::uint64_t rejected =
      as30.stats().rejected + as41.stats().rejected + detect.stats().rejected;
  EXPECT_EQ(total, 3 * n_cases);
  EXPECT_EQ(total - rejected, accepted);
  EXPECT_GT(rejected, total / 4);  // the mutations do hit the checks
}

TEST(NatNetFuzz, MutatedCapturesNeverCrash) {
  COFLOW_REQUIRE_NATNET_DATA();
  auto base = test::natnet_file("traffic.pcapng");
  base.resize(6000);  // head of the capture: SHB, IDB, first packets (and a cut block)
  std::mt19937 rng(99);
  const std::size_t n_cases = cases(200'000) / 40;
  for (std::size_t i = 0; i < n_cases; ++i) {
    std::vector<std::uint8_t> p = base;
    for (int r = 0; r < 4; ++r) {
      const std::size_t at = rng() % p.size();
      p[at] = static_cast<std::uint8_t>(rng());
    }
    if (rng() % 4 == 0) p.resize(rng() % p.size());
    p.shrink_to_fit();
    std::vector<UdpDatagram> out;
    CaptureStats st;
    const CaptureError e = parse_capture(p.data(), p.size(), out, st);
    ASSERT_TRUE(e == CaptureError::kOk || e == CaptureError::kTruncated ||
                e == CaptureError::kMalformed || e == CaptureError::kNotACapture);
    NatNetDecoder d;
    for (const auto& dg : out) {
      (void)d.decode(dg.payload.data(), dg.payload.size());
      ASSERT_LE(d.frame().rigid_body_count, kMaxRigidBodies);
    }
  }
}

}  // namespace
}  // namespace coflow::mocap
