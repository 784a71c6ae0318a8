// coflow view's pure core (tools/view/core): HTTP requests, the WebSocket handshake and
// frames, the state's JSON and the page's commands, with hostile input.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "coflow/view/foxglove.hpp"
#include "coflow/view/http.hpp"
#include "coflow/view/outbox.hpp"
#include "coflow/view/view_state.hpp"
#include "coflow/view/websocket.hpp"

namespace coflow::view {
namespace {

std::string get(const std::string& target, const std::string& extra = "") {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1:8765\r\n" + extra + "\r\n";
}

// A client's frame: masked with `mask`, as a browser sends it.
std::string client_frame(std::uint8_t first, const std::string& payload,
                         std::uint32_t mask = 0x12345678) {
  std::string f(1, static_cast<char>(first));
  const std::size_t n = payload.size();
  if (n < 126) {
    f.push_back(static_cast<char>(0x80 | n));
  } else if (n <= 0xFFFF) {
    f.push_back(static_cast<char>(0x80 | 126));
    f.push_back(static_cast<char>(n >> 8));
    f.push_back(static_cast<char>(n & 0xFF));
  } else {
    f.push_back(static_cast<char>(0x80 | 127));
    for (int s = 56; s >= 0; s -= 8) f.push_back(static_cast<char>((std::uint64_t{n} >> s) & 0xFF));
  }
  const char m[4] = {static_cast<char>(mask >> 24), static_cast<char>(mask >> 16),
                     static_cast<char>(mask >> 8), static_cast<char>(mask)};
  f.append(m, 4);
  for (std::size_t i = 0; i < n; ++i) f.push_back(static_cast<char>(payload[i] ^ m[i % 4]));
  return f;
}

TEST(ViewHttp, GivenACompleteGetWhenParsedThenMethodTargetAndHeaders) {
  const std::string req = get("/ws", "Upgrade: WebSocket\r\nX-Thing:   spaced   \r\n") + "rest";
  const HttpParse p = parse_request(req);
  ASSERT_EQ(p.status, ParseStatus::kOk) << p.error;
  EXPECT_EQ(p.request.method, "GET");
  EXPECT_EQ(p.request.target, "/ws");
  ASSERT_NE(p.request.header("upgrade"), nullptr);
  EXPECT_EQ(*p.request.header("upgrade"), "WebSocket");
  EXPECT_EQ(*p.request.header("x-thing"), "spaced");
  EXPECT_EQ(p.consumed, req.size() - 4);  // the bytes after the blank line are not its
}

TEST(ViewHttp, GivenAPartialRequestThenIncompleteUntilTheBlankLine) {
  const std::string req = get("/");
  for (std::size_t n = 0; n < req.size(); ++n)
    EXPECT_EQ(parse_request(req.substr(0, n)).status, ParseStatus::kIncomplete) << n;
  EXPECT_EQ(parse_request(req).status, ParseStatus::kOk);
}

TEST(ViewHttp, GivenHostileRequestsThenEachIsBadWithAReason) {
  const char* bad[] = {
      "GET / HTTP/1.1\r\n\r\n",                                        // no Host
      "GET  / HTTP/1.1\r\nHost: a\r\n\r\n",                            // two spaces
      "GET / HTTP/2.0\r\nHost: a\r\n\r\n",                             // not 1.x
      "GET noslash HTTP/1.1\r\nHost: a\r\n\r\n",                       // target
      "G(T / HTTP/1.1\r\nHost: a\r\n\r\n",                             // method token
      "GET / HTTP/1.1\r\nHost: a\r\n folded\r\n\r\n",                  // obsolete folding
      "GET / HTTP/1.1\r\nHost: a\r\nNoColon\r\n\r\n",                  // header line
      "GET / HTTP/1.1\r\nHost: a\r\nBad Name: x\r\n\r\n",              // header name
      "GET / HTTP/1.1\r\nHost: a\nX: y\r\n\r\n",                       // bare LF
      "GET / HTTP/1.1\r\nHost: a\x01\r\n\r\n",                         // control character
      "POST / HTTP/1.1\r\nHost: a\r\nContent-Length: 5\r\n\r\nhello",  // a body
      "GET / HTTP/1.1\r\nHost: a\r\nTransfer-Encoding: chunked\r\n\r\n",
  };
  for (const char* r : bad) {
    const HttpParse p = parse_request(r);
    EXPECT_EQ(p.status, ParseStatus::kBad) << r;
    EXPECT_FALSE(p.error.empty()) << r;
  }
}

TEST(ViewHttp, GivenAHeaderPastTheLimitThenBadBeforeItEnds) {
  HttpLimits limits;
  limits.max_header_bytes = 1024;
  std::string req = "GET / HTTP/1.1\r\nHost: a\r\nX: " + std::string(2000, 'a');
  EXPECT_EQ(parse_request(req, limits).status, ParseStatus::kBad);  // no blank line yet
  req += "\r\n\r\n";
  EXPECT_EQ(parse_request(req, limits).status, ParseStatus::kBad);
  std::string many = "GET / HTTP/1.1\r\nHost: a\r\n";
  for (int i = 0; i < 70; ++i) many += "X" + std::to_string(i) + ": 1\r\n";
  EXPECT_EQ(parse_request(many + "\r\n").status, ParseStatus::kBad);  // 64 headers at most
}

TEST(ViewHttp, GivenRandomBytesThenNeverOkWithoutHostAndNeverACrash) {
  std::mt19937 rng(7);
  const int cases = 5000;
  for (int i = 0; i < cases; ++i) {
    std::string s(rng() % 300, '\0');
    for (char& c : s) c = static_cast<char>(rng() % 256);
    if (i % 2 == 0) s = "GET / HTTP/1.1\r\n" + s + "\r\n\r\n";
    const HttpParse p = parse_request(s);
    if (p.status == ParseStatus::kOk) {
      EXPECT_NE(p.request.header("host"), nullptr);
    }
  }
}

TEST(ViewHttp, HostsThatDnsRebindingCannotForgeAreAllowedOthersNot) {
  const std::vector<std::string> none;
  EXPECT_TRUE(host_allowed("127.0.0.1:8765", none));
  EXPECT_TRUE(host_allowed("localhost:1", none));
  EXPECT_TRUE(host_allowed("LOCALHOST", none));
  EXPECT_TRUE(host_allowed("[::1]:8765", none));
  EXPECT_TRUE(host_allowed("10.0.0.7", none));
  EXPECT_FALSE(host_allowed("evil.example:8765", none));
  EXPECT_FALSE(host_allowed("127.0.0.1.evil.example", none));
  EXPECT_FALSE(host_allowed("256.0.0.1", none));
  EXPECT_FALSE(host_allowed("1.2.3", none));
  EXPECT_FALSE(host_allowed("127.0.0.1:", none));
  EXPECT_FALSE(host_allowed("127.0.0.1:80x", none));
  EXPECT_FALSE(host_allowed("[::1", none));
  EXPECT_FALSE(host_allowed("", none));
  EXPECT_TRUE(host_allowed("groundstation:8765", {"groundstation"}));
}

TEST(ViewHttp, OnlyThisServersOwnOriginMayConnect) {
  HttpParse p = parse_request(get("/ws", "Origin: http://127.0.0.1:8765\r\n"));
  EXPECT_TRUE(origin_allowed(p.request));
  p = parse_request(get("/ws", "Origin: http://evil.example\r\n"));
  EXPECT_FALSE(origin_allowed(p.request));
  p = parse_request(get("/ws", "Origin: null\r\n"));
  EXPECT_FALSE(origin_allowed(p.request));
  p = parse_request(get("/ws"));
  EXPECT_TRUE(origin_allowed(p.request));  // not a browser
}

TEST(ViewHttp, AResponseSaysItsLengthAndCloses) {
  const std::string r = http_response(404, "Not Found", "text/plain", "no");
  EXPECT_EQ(r.rfind("HTTP/1.1 404 Not Found\r\n", 0), 0U);
  EXPECT_NE(r.find("Content-Length: 2\r\n"), std::string::npos);
  EXPECT_NE(r.find("Connection: close\r\n"), std::string::npos);
  EXPECT_EQ(r.substr(r.size() - 6), "\r\n\r\nno");
}

TEST(ViewWebSocket, AcceptKeyIsRfc6455sExample) {
  // RFC 6455, section 1.3.
  EXPECT_EQ(websocket_accept("dGhlIHNhbXBsZSBub25jZQ=="), "s3pPLMBiTxaQ9kYGzzhZRbK+xOo=");
}

TEST(ViewWebSocket, GivenAValidUpgradeThenNoProblemAndA101) {
  const HttpParse p = parse_request(
      get("/ws",
          "Upgrade: websocket\r\nConnection: keep-alive, Upgrade\r\n"
          "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"));
  ASSERT_EQ(p.status, ParseStatus::kOk);
  EXPECT_EQ(upgrade_problem(p.request), "");
  const std::string r = upgrade_response(p.request);
  EXPECT_EQ(r.rfind("HTTP/1.1 101 ", 0), 0U);
  EXPECT_NE(r.find("Sec-WebSocket-Accept: s3pPLMBiTxaQ9kYGzzhZRbK+xOo=\r\n"), std::string::npos);
}

TEST(ViewWebSocket, GivenBadUpgradesThenEachHasAProblem) {
  const std::string ok_key = "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n";
  const std::string up = "Upgrade: websocket\r\nConnection: Upgrade\r\n";
  const std::string v13 = "Sec-WebSocket-Version: 13\r\n";
  const std::string bad[] = {
      get("/ws", up + ok_key),                                   // no version
      get("/ws", up + "Sec-WebSocket-Version: 8\r\n" + ok_key),  // old version
      get("/ws", "Connection: Upgrade\r\n" + v13 + ok_key),      // no Upgrade
      get("/ws", "Upgrade: websocket\r\n" + v13 + ok_key),       // no Connection
      get("/ws", up + v13),                                      // no key
      get("/ws", up + v13 + "Sec-WebSocket-Key: short==\r\n"),   // not 16 bytes
      get("/ws", up + v13 + "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ!=\r\n"),
      "HEAD /ws HTTP/1.1\r\nHost: a\r\n" + up + v13 + ok_key + "\r\n",  // not GET
  };
  for (const std::string& r : bad) {
    const HttpParse p = parse_request(r);
    ASSERT_EQ(p.status, ParseStatus::kOk) << r;
    EXPECT_NE(upgrade_problem(p.request), "") << r;
  }
}

TEST(ViewWebSocket, ServerFramesUseTheShortestLengthEncoding) {
  EXPECT_EQ(encode_frame(Opcode::kText, "hi"), std::string("\x81\x02hi"));
  const std::string mid = encode_frame(Opcode::kText, std::string(300, 'a'));
  EXPECT_EQ(static_cast<unsigned char>(mid[1]), 126);
  EXPECT_EQ(mid.size(), 4U + 300U);
  const std::string big = encode_frame(Opcode::kBinary, std::string(70000, 'a'));
  EXPECT_EQ(static_cast<unsigned char>(big[1]), 127);
  EXPECT_EQ(big.size(), 10U + 70000U);
  EXPECT_EQ(static_cast<unsigned char>(big[0]), 0x82);
}

TEST(ViewWebSocket, GivenMaskedClientFramesThenDecodedInPieces) {
  const std::string text = R"({"command":"hold"})";
  const std::string f = client_frame(0x81, text) + client_frame(0x89, "p");
  for (std::size_t n = 0; n < f.size() - 7; ++n) {
    const FrameParse p = decode_client_frame(f.substr(0, n), 1024);
    if (n < client_frame(0x81, text).size()) {
      EXPECT_EQ(p.status, ParseStatus::kIncomplete) << n;
    }
  }
  FrameParse p = decode_client_frame(f, 1024);
  ASSERT_EQ(p.status, ParseStatus::kOk) << p.error;
  EXPECT_EQ(p.frame.opcode, Opcode::kText);
  EXPECT_EQ(p.frame.payload, text);
  p = decode_client_frame(f.substr(p.consumed), 1024);
  ASSERT_EQ(p.status, ParseStatus::kOk);
  EXPECT_EQ(p.frame.opcode, Opcode::kPing);
  EXPECT_EQ(p.frame.payload, "p");
  const std::string mid = client_frame(0x81, std::string(1000, 'x'));
  p = decode_client_frame(mid, 4096);
  ASSERT_EQ(p.status, ParseStatus::kOk);
  EXPECT_EQ(p.frame.payload, std::string(1000, 'x'));
}

TEST(ViewWebSocket, GivenHostileFramesThenEachIsBad) {
  std::string unmasked = "\x81\x02hi";
  EXPECT_EQ(decode_client_frame(unmasked, 1024).status, ParseStatus::kBad);
  EXPECT_EQ(decode_client_frame(client_frame(0xC1, "x"), 1024).status, ParseStatus::kBad);  // RSV1
  EXPECT_EQ(decode_client_frame(client_frame(0x83, "x"), 1024).status,
            ParseStatus::kBad);  // opcode 3
  EXPECT_EQ(decode_client_frame(client_frame(0x01, "x"), 1024).status,
            ParseStatus::kBad);  // no FIN
  EXPECT_EQ(decode_client_frame(client_frame(0x80, "x"), 1024).status,
            ParseStatus::kBad);  // continuation
  EXPECT_EQ(decode_client_frame(client_frame(0x89, std::string(126, 'p')), 1024).status,
            ParseStatus::kBad);  // control frame over 125
  EXPECT_EQ(decode_client_frame(client_frame(0x81, std::string(2000, 'x')), 1024).status,
            ParseStatus::kBad);  // over the limit
  // A header that claims 2^63 + bytes: refused from the header alone, nothing buffered.
  std::string huge = "\x81\xff";
  huge += std::string("\x80\x00\x00\x00\x00\x00\x00\x00", 8);
  EXPECT_EQ(decode_client_frame(huge, 1024).status, ParseStatus::kBad);
  std::string large = "\x81\xff";
  large += std::string("\x00\x00\x00\x01\x00\x00\x00\x00", 8);  // 4 GiB
  EXPECT_EQ(decode_client_frame(large, 1024).status, ParseStatus::kBad);
}

TEST(ViewWebSocket, GivenRandomBytesThenNoCrashAndConsumedWithinTheBuffer) {
  std::mt19937 rng(11);
  for (int i = 0; i < 20000; ++i) {
    std::string s(rng() % 40, '\0');
    for (char& c : s) c = static_cast<char>(rng() % 256);
    const FrameParse p = decode_client_frame(s, 64);
    if (p.status == ParseStatus::kOk) {
      EXPECT_LE(p.consumed, s.size());
      EXPECT_LE(p.frame.payload.size(), 64U);
    }
  }
}

// GIVEN a page that reads nothing WHEN frames keep coming THEN only the first waits: the
// others are skipped, and what waits stays one frame plus the answers.
TEST(ViewOutbox, GivenASlowPageThenFramesAreSkippedNotQueued) {
  Outbox out(1000);
  EXPECT_TRUE(out.offer_frame("frame 1"));
  int skipped = 0;
  for (int i = 2; i < 1000; ++i) skipped += out.offer_frame("frame " + std::to_string(i)) ? 0 : 1;
  EXPECT_EQ(skipped, 998);
  EXPECT_EQ(out.pending(), "frame 1");
  out.append("ack");  // an answer queues behind it
  EXPECT_EQ(out.pending(), "frame 1ack");
  out.written(3);
  EXPECT_EQ(out.pending(), "me 1ack");
  EXPECT_FALSE(out.offer_frame("frame 1000"));  // part of the old one is still waiting
  out.written(7);
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(out.offer_frame("frame 1001"));  // read: the newest goes out
  EXPECT_EQ(out.pending(), "frame 1001");
  EXPECT_FALSE(out.overflowed());
  out.append(std::string(1000, 'a'));  // answers that nobody reads
  EXPECT_TRUE(out.overflowed());
}

TEST(ViewFoxglove, TheSubprotocolIsFoundAmongOthersAndEchoedInThe101) {
  HttpParse p = parse_request(get("/", "Sec-WebSocket-Protocol: x, foxglove.websocket.v1\r\n"));
  EXPECT_TRUE(foxglove::requested(p.request));
  EXPECT_NE(upgrade_response(p.request, foxglove::kSubprotocol)
                .find("Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n"),
            std::string::npos);
  p = parse_request(get("/", "Sec-WebSocket-Protocol: foxglove.websocket.v2\r\n"));
  EXPECT_FALSE(foxglove::requested(p.request));
  EXPECT_EQ(upgrade_response(p.request).find("Sec-WebSocket-Protocol"), std::string::npos);
}

TEST(ViewFoxglove, ServerInfoAndOneJsonChannel) {
  const nlohmann::json info = nlohmann::json::parse(foxglove::server_info());
  EXPECT_EQ(info["op"], "serverInfo");
  const nlohmann::json ad = nlohmann::json::parse(foxglove::advertise());
  EXPECT_EQ(ad["op"], "advertise");
  ASSERT_EQ(ad["channels"].size(), 1U);
  EXPECT_EQ(ad["channels"][0]["id"], foxglove::kViewChannel);
  EXPECT_EQ(ad["channels"][0]["topic"], "/coflow/view");
  EXPECT_EQ(ad["channels"][0]["encoding"], "json");
  EXPECT_TRUE(nlohmann::json::parse(ad["channels"][0]["schema"].get<std::string>()).is_object());
}

TEST(ViewFoxglove, ClientOpsSubscribeAndUnsubscribeOnly) {
  std::string why;
  auto op = foxglove::parse_client_op(
      R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1},{"id":8,"channelId":2}]})", why);
  ASSERT_TRUE(op.has_value()) << why;
  EXPECT_EQ(op->subscribe, (std::vector<std::pair<std::uint32_t, std::uint32_t>>{{7, 1}, {8, 2}}));
  op = foxglove::parse_client_op(R"({"op":"unsubscribe","subscriptionIds":[7]})", why);
  ASSERT_TRUE(op.has_value());
  EXPECT_EQ(op->unsubscribe, (std::vector<std::uint32_t>{7}));
  const char* bad[] = {"",
                       "[]",
                       R"({"op":1})",
                       R"({"op":"advertise"})",
                       R"({"op":"clientPublish"})",
                       R"({"op":"subscribe"})",
                       R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                       R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
                       R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
                       R"({"op":"subscribe","subscriptions":[7]})",
                       R"({"op":"unsubscribe","subscriptionIds":["7"]})"};
  for (const char* b : bad) EXPECT_FALSE(foxglove::parse_client_op(b, why).has_value()) << b;
}

TEST(ViewFoxglove, MessageDataIsOpcodeIdTimeAndPayloadLittleEndian) {
  const std::string m = foxglove::message_data(0x01020304U, 0x1122334455667788ULL, "{}");
  ASSERT_EQ(m.size(), 1U + 4U + 8U + 2U);
  EXPECT_EQ(m[0], '\x01');
  EXPECT_EQ(m.substr(1, 4), std::string("\x04\x03\x02\x01"));
  EXPECT_EQ(m.substr(5, 8), std::string("\x88\x77\x66\x55\x44\x33\x22\x11"));
  EXPECT_EQ(m.substr(13), "{}");
}

TEST(ViewCommand, ThePagesThreeCommandsAndNothingElse) {
  std::string why;
  EXPECT_EQ(parse_page_command(R"({"command":"hold"})", why), PageCommand::kHold);
  EXPECT_EQ(parse_page_command(R"({"command":"go","extra":1})", why), PageCommand::kGo);
  EXPECT_EQ(parse_page_command(R"({"command":"land"})", why), PageCommand::kLand);
  const char* bad[] = {"",
                       "{",
                       "null",
                       "[]",
                       R"({"command":1})",
                       R"({"command":"abort"})",
                       R"({"cmd":"hold"})",
                       R"("hold")",
                       "\xff\xfe",
                       R"({"command":"HOLD"})"};
  for (const char* b : bad) {
    why.clear();
    EXPECT_FALSE(parse_page_command(b, why).has_value()) << b;
    EXPECT_FALSE(why.empty()) << b;
  }
}

TEST(ViewState, NamesOfModesStatusesAndFaults) {
  EXPECT_EQ(mode_name(0), "flying");
  EXPECT_EQ(mode_name(1), "hold");
  EXPECT_EQ(mode_name(2), "landing");
  EXPECT_EQ(mode_name(3), "fault");
  EXPECT_EQ(mode_name(9), "unknown");
  EXPECT_EQ(plan_status_name(1), "cruising");
  EXPECT_EQ(plan_status_name(4), "holding");
  EXPECT_EQ(plan_status_name(200), "unknown");
  EXPECT_EQ(fault_names(0).size(), 0U);
  EXPECT_EQ(fault_names(4 | 256), (std::vector<std::string>{"px4_failsafe", "not_flying"}));
  EXPECT_EQ(fault_names(1U << 20U), (std::vector<std::string>{"unknown_bits"}));
}

TEST(ViewState, GivenSamplesThenTheFrameCarriesThem) {
  ViewSettings s;
  s.scenario_name = "single-obstacle";
  s.agents = 2;
  s.goal_m = std::array<double, 2>{4.0, 0.0};
  s.omega_max_rad_s = 1000.0;
  ViewState v(s);
  nlohmann::json f = v.frame(1, 5, {{"x", 1}});
  ASSERT_EQ(f["agents"].size(), 2U);  // the scenario's team, before any sample
  EXPECT_EQ(f["agents"][0]["mode"], "unknown");
  EXPECT_TRUE(f["payload"].is_null());

  TruthIn t;
  t.sample_time_ns = 2500000000ULL;
  t.payload_m = {1.0, 0.0, 1.0};
  t.agents_m = {{0.4, 0.0, 1.3}, {1.6, 0.0, 1.3}};
  t.internal_force_n = 0.12;
  t.max_rotor_speed_ratio = 0.7;
  v.on_truth(t);
  v.on_agent_state(1, 0, 250);
  v.on_agent_state(2, 1, 250);
  v.on_onboard(2, 3, 4);
  const double rotors[4] = {500.0, 800.0, 600.0, 100.0};
  v.on_command(1, rotors, 4, 0);
  v.on_command(2, rotors, 2, 1);
  v.on_obstacle(1, 2.0, 0.1, 0.3);
  v.on_setpoint({{1.0, 0.0, 1.0}, {1.1, 0.0}, 0.5, 1});
  v.on_mission(PageCommand::kHold, 42, 99);
  v.on_source_time(1000);
  v.on_source_time(900);  // older: the newest stays
  f = v.frame(2, 7, {{"x", 1}});
  EXPECT_EQ(f["seq"], 2);
  EXPECT_EQ(f["source_ns"], 1000);
  EXPECT_EQ(f["oldest_new_ns"], 900);
  v.frame_pushed();
  EXPECT_EQ(v.frame(3, 8, {})["oldest_new_ns"], 0);  // nothing new since
  EXPECT_EQ(v.frame(3, 8, {})["source_ns"], 1000);
  EXPECT_DOUBLE_EQ(f["sim_time_s"].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(f["rotor_margin"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(f["internal_force_n"].get<double>(), 0.12);
  EXPECT_EQ(f["agents"][0]["mode"], "flying");
  EXPECT_EQ(f["agents"][1]["mode"], "hold");
  EXPECT_DOUBLE_EQ(f["agents"][0]["rotor_margin"].get<double>(), 0.2);  // 800 of 1000
  EXPECT_EQ(f["agents"][1]["faults"],
            (nlohmann::json{"onboard_fault", "px4_failsafe", "rotor_saturated"}));
  EXPECT_DOUBLE_EQ(f["agents"][1]["p"][0].get<double>(), 1.6);
  EXPECT_EQ(f["obstacles"][0]["r"], 0.3);
  EXPECT_EQ(f["planner"]["status"], "cruising");
  EXPECT_EQ(f["mission"]["command"], "hold");
  EXPECT_EQ(f["mission"]["seq"], 42);
  EXPECT_EQ(f["run"]["goal"][0], 4.0);
  EXPECT_EQ(f["counters"]["x"], 1);
}

TEST(ViewState, GivenNoTruthThenThePosesPlaceTheBodiesAndTheTruthWinsOnceItComes) {
  ViewState v(ViewSettings{});
  EXPECT_EQ(v.frame(0, 0, {})["positions_from"], "none");
  v.on_pose(0, {1.0, 2.0, 0.9}, true);
  v.on_pose(1, {0.5, 2.0, 1.3}, true);
  v.on_pose(2, {9.0, 9.0, 9.0}, false);  // tracking lost: not drawn
  v.on_pose(40, {9.0, 9.0, 9.0}, true);  // no such body
  nlohmann::json f = v.frame(1, 1, {});
  EXPECT_EQ(f["positions_from"], "mocap");
  EXPECT_EQ(f["payload"], (nlohmann::json{1.0, 2.0, 0.9}));
  ASSERT_EQ(f["agents"].size(), 1U);
  EXPECT_EQ(f["agents"][0]["p"], (nlohmann::json{0.5, 2.0, 1.3}));
  TruthIn t;
  t.payload_m = {3.0, 0.0, 1.0};
  t.agents_m = {{2.5, 0.0, 1.4}};
  v.on_truth(t);
  v.on_pose(1, {0.5, 2.0, 1.3}, true);  // the truth stays
  f = v.frame(2, 2, {});
  EXPECT_EQ(f["positions_from"], "truth");
  EXPECT_EQ(f["payload"], (nlohmann::json{3.0, 0.0, 1.0}));
  EXPECT_EQ(f["agents"][0]["p"], (nlohmann::json{2.5, 0.0, 1.4}));
}

TEST(ViewState, IdsPastTheTeamAreIgnoredAndNoOmegaMaxMeansNoAgentMargin) {
  ViewState v(ViewSettings{});
  v.on_agent_state(0, 0, 1);
  v.on_agent_state(17, 0, 1);
  v.on_onboard(99, 0, 0);
  const double rotors[1] = {1.0};
  v.on_command(3, rotors, 1, 0);
  const nlohmann::json f = v.frame(1, 1, nlohmann::json::object());
  ASSERT_EQ(f["agents"].size(), 1U);
  EXPECT_EQ(f["agents"][0]["id"], 3);
  EXPECT_TRUE(f["agents"][0]["rotor_margin"].is_null());
}

}  // namespace
}  // namespace coflow::view
