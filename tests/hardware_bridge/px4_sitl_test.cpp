// coflow_px4_bridge against real PX4 (SITL, SIH quad, its own physics; ../shared/px4-sitl),
// one PX4 boot per release, this test playing coflow's agent and operator:
//  - the bridge sends PX4 nothing but the offboard proof of life before the operator's arm;
//  - the bridge's onboard state is PX4's own odometry (NED -> ENU, heading), PX4's timestamps
//    in the Agent's Unix epoch (time sync), not PX4's boot time;
//  - after the operator's arm: the offboard handshake, PX4 armed in OFFBOARD, the arm answered
//    done on coflow/mission/reply, a disarm in the air answered refused (not landed);
//  - the setpoints honoured: the vehicle climbs (1.15, 1.16, each mode); stock 1.14 has no
//    reader of the thrust and torque setpoints: the bridge refuses to arm it, with the reason;
//  - the bridge killed: PX4's offboard-loss failsafe (COM_OF_LOSS_T, then COM_OBL_RC_ACT =
//    Land), landing detected, disarmed by PX4 itself;
//  - 1.16: the Agent restarted mid-flight: PX4 back through the new Agent, the bridge matched
//    again, PX4 in OFFBOARD on fresh setpoints (the bridge flying) or failed safe (the bridge
//    handing over), then landed and disarmed.
// Every wait is on something PX4 or the bridge publishes (bounded), never a sleep.
#include "px4_sitl.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/dds/endpoints.hpp"
#include "coflow/dds/participant.hpp"
#include "coflow/dds/topics.hpp"
#include "coflow/px4/constants.hpp"
#include "coflow/px4/io/convert.hpp"
#include "coflow/px4/io/topics.hpp"
#include "coflow/px4/rotor_normalisation.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/testing/support.hpp"
#include "coflow/vehicle/rotors.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace px4 = coflow::px4;
namespace io = coflow::px4::io;
namespace sitl = coflow::testing::px4sitl;
using coflow::testing::Child;
using Clock = std::chrono::steady_clock;

std::string scenario_path() {
  return (fs::path(COFLOW_SOURCE_DIR) / "tests/system/short_hop.yaml").string();
}

std::uint64_t epoch_us() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

// Heading [rad] of a rotation given as w, x, y, z (yaw of a ZYX decomposition).
double heading_rad(double w, double x, double y, double z) {
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

double wrap_rad(double a) { return std::remainder(a, 2.0 * M_PI); }

// A received PX4 odometry sample and when it arrived (system clock, us since the epoch).
struct Sample {
  px4::Px4Odometry o;
  std::uint64_t rx_epoch_us{0};
};

template <px4::Release R>
class Flight {
 public:
  using W = io::Wire<R>;
  using P = io::Px4Topics<R>;

  Flight()
      : rotors_(coflow::vehicle::rotor_params_from(
            coflow::config::load_scenario_file(scenario_path()).manipulator)),
        participant_(options()),
        status_r_(participant_, P::VehicleStatus::in(""), &waiter_),
        odometry_r_(participant_, every_odometry_sample(), &waiter_),
        vcmd_r_(participant_, P::VehicleCommand::in(""), &waiter_),
        mode_r_(participant_, P::OffboardControlMode::in(""), &waiter_),
        agent_w_(participant_, coflow::dds::kCommandTopic.of(1)),
        arm_w_(participant_, coflow::dds::kArmStateTopic.of(1)),
        mission_w_(participant_, coflow::dds::kMissionTopic),
        onboard_r_(participant_, coflow::dds::kOnboardTopic.of(1), &waiter_),
        reply_r_(participant_, coflow::dds::kMissionReplyTopic, &waiter_) {}

  // Starts coflow_px4_bridge (wall clock, PX4's domain 0, no namespace) in `mode`; the
  // vehicle's height is counted from where it stands now.
  void start_bridge(const fs::path& out, const std::string& mode) {
    fs::create_directories(out);
    out_ = out;
    bridge_ = std::make_unique<Child>(
        coflow::testing::binary("hardware_bridge/px4/node/coflow_px4_bridge"),
        std::vector<std::string>{"--id", "1", "--scenario", scenario_path(), "--clock", "wall",
                                 "--out", out.string(), "--domain",
                                 std::to_string(coflow::testing::test_domain_id()), "--px4-release",
                                 std::string(px4::to_string(R)), "--mode", mode});
    onboard_.clear();
    commands_.clear();
    reset_matches();
  }
  void kill_bridge() {
    janitor_.track(bridge_->pid());  // its shared-memory ports outlive a SIGKILL
    bridge_->signal(SIGKILL);
    bridge_->wait_exit(20s);
  }
  Child& bridge() { return *bridge_; }

  // Runs the agent's and the arm bridge's part every 10 ms and takes what comes, until
  // `stop()` or `timeout`; returns whether `stop()` held.
  template <class Stop>
  bool until(std::chrono::milliseconds timeout, Stop stop) {
    const auto end = Clock::now() + timeout;
    auto next_command = Clock::now();
    for (;;) {
      const auto seen = waiter_.generation();
      if (Clock::now() >= next_command) {
        publish_agent();
        next_command = Clock::now() + 10ms;
      }
      take();
      if (stop()) return true;
      if (Clock::now() >= end) return false;
      waiter_.wait_until(seen, std::min(end, next_command));
    }
  }

  // The bridge's final answer to mission `sequence` (done or refused), if it came.
  const coflow::msg::MissionReply* final_reply(std::uint32_t sequence) const {
    for (const auto& r : replies_)
      if (r.sequence_number() == sequence && r.outcome() != coflow::msg::MISSION_REPLY_ACCEPTED)
        return &r;
    return nullptr;
  }
  std::uint32_t sequence() const { return sequence_; }

  void mission(std::uint8_t command) {
    coflow::msg::Mission m;
    m.sequence_number(++sequence_);
    m.sample_time_ns(static_cast<std::uint64_t>(coflow::runtime::WallClock().now_ns()));
    m.command(command);
    mission_w_.write(m);
  }

  // The agent's rotor speeds: every rotor at relative thrust `u` (PX4's control value).
  void set_relative_thrust(double u) { omega_rad_s_ = px4::omega_from_relative_thrust(u, rotors_); }

  bool have_status() const { return have_status_; }
  std::uint64_t status_count() const { return status_count_; }
  const px4::Px4Status& status() const { return status_; }
  const std::deque<Sample>& odometry() const { return odometry_; }
  std::uint64_t odometry_count() const { return odometry_count_; }
  const std::vector<coflow::msg::OnboardState>& onboard() const { return onboard_; }
  const std::vector<std::uint32_t>& commands() const { return commands_; }
  std::uint64_t modes() const { return modes_; }
  // The height is counted from here (PX4's estimate drifts by decimetres over a minute on
  // the ground: only heights over a few seconds mean something).
  void set_ground() {
    if (!odometry_.empty()) ground_z_ned_ = odometry_.back().o.position[2];
    max_height_m_ = 0.0;
  }
  // [m] the highest height since the ground was set.
  double max_height_m() const { return max_height_m_; }
  // [m] PX4's own height above the ground set last (NED z up).
  double height_m() const {
    return odometry_.empty() ? 0.0
                             : static_cast<double>(ground_z_ned_ - odometry_.back().o.position[2]);
  }
  nlohmann::json summary() const {
    std::ifstream in(out_ / "coflow_px4_bridge_1_summary.json");
    return nlohmann::json::parse(in, nullptr, false);
  }

  // Onboard states (since the last reset_matches) that were, when they arrived, one of the
  // PX4 odometry samples this test had seen converted exactly: ENU = (NED y, NED x, -NED z),
  // heading pi/2 - PX4's; `first_mismatch` describes the first that was none.
  std::size_t matched() const { return matched_; }
  std::size_t mismatched() const { return mismatched_; }
  const std::string& first_mismatch() const { return first_mismatch_; }
  void reset_matches() {
    unmatched_.clear();
    matched_ = 0;
    mismatched_ = 0;
    first_mismatch_.clear();
  }

 private:
  // The bridge keeps only PX4's newest sample; this test keeps them all (100 Hz, taken every
  // 10 ms or so), so that whatever the bridge used was seen here too.
  static typename P::VehicleOdometry every_odometry_sample() {
    typename P::VehicleOdometry t = P::VehicleOdometry::in("");
    t.reader_qos.history().depth = 200;
    return t;
  }
  static coflow::dds::ParticipantOptions options() {
    coflow::dds::ParticipantOptions o;
    // PX4's UXRCE_DDS_DOM_ID, set to this test's own: the network namespace isolates UDP,
    // not Fast DDS's shared-memory ports, which are named by domain and host-wide.
    o.domain_id = coflow::testing::test_domain_id();
    o.delivery = coflow::dds::Delivery::kLatestValue;
    return o;
  }

  void publish_agent() {
    coflow::msg::ActuatorCommand c;
    c.agent_id(1);
    c.rotor_count(4);
    for (int k = 0; k < 4; ++k) c.rotor_speed_rad_s()[static_cast<std::size_t>(k)] = omega_rad_s_;
    c.health(coflow::msg::HEALTH_OK);
    agent_w_.write(c);
    coflow::msg::OnboardState a;
    a.agent_id(1);
    a.orientation().w(1.0);
    a.joint_count(2);
    a.health(coflow::msg::HEALTH_OK);
    arm_w_.write(a);
  }

  bool match(const coflow::msg::OnboardState& s, bool last_chance) {
    double nearest_m = 1e9;
    for (const Sample& smp : history_) {
      const Eigen::Vector3d enu(static_cast<double>(smp.o.position[1]),
                                static_cast<double>(smp.o.position[0]),
                                -static_cast<double>(smp.o.position[2]));
      const Eigen::Vector3d mine(s.position_m().x(), s.position_m().y(), s.position_m().z());
      nearest_m = std::min(nearest_m, (mine - enu).norm());
      if ((mine - enu).norm() > 1e-6) continue;
      const auto& pq = smp.o.q;
      const double px4_heading =
          heading_rad(static_cast<double>(pq[0]), static_cast<double>(pq[1]),
                      static_cast<double>(pq[2]), static_cast<double>(pq[3]));
      const auto& q = s.orientation();
      const double enu_heading = heading_rad(q.w(), q.x(), q.y(), q.z());
      if (std::fabs(wrap_rad(enu_heading - (M_PI / 2.0 - px4_heading))) < 1e-4) {
        ++matched_;
        return true;
      }
    }
    if (!last_chance) return false;
    if (mismatched_++ == 0) {
      first_mismatch_ = "onboard state of step " + std::to_string(s.step()) + " at (" +
                        std::to_string(s.position_m().x()) + ", " +
                        std::to_string(s.position_m().y()) + ", " +
                        std::to_string(s.position_m().z()) + ") is none of PX4's last " +
                        std::to_string(history_.size()) + " samples (nearest " +
                        std::to_string(nearest_m) + " m)";
    }
    return false;
  }

  void take() {
    typename W::VehicleStatus sm;
    while (status_r_.take(sm)) {
      px4::Px4Status s;
      const char* why = nullptr;
      if (io::to_core(sm, s, &why)) {
        if (!have_status_ || s.armed() != status_.armed() || s.nav_state != status_.nav_state ||
            s.failsafe != status_.failsafe ||
            s.pre_flight_checks_pass != status_.pre_flight_checks_pass) {
          // PX4's own transitions, for docs/hardware.md ("First flight").
          std::printf(
              "PX4_STATUS t_s=%.3f armed=%d nav_state=%d intention=%d failsafe=%d checks=%d\n",
              std::chrono::duration<double>(Clock::now().time_since_epoch()).count(),
              s.armed() ? 1 : 0, s.nav_state, s.nav_state_user_intention, s.failsafe ? 1 : 0,
              s.pre_flight_checks_pass ? 1 : 0);
        }
        status_ = s;
        have_status_ = true;
        ++status_count_;
      }
    }
    typename W::VehicleOdometry om;
    while (odometry_r_.take(om)) {
      Sample smp;
      io::to_core(om, smp.o);
      smp.rx_epoch_us = epoch_us();
      ++odometry_count_;
      max_height_m_ =
          std::max(max_height_m_, static_cast<double>(ground_z_ned_ - smp.o.position[2]));
      odometry_.push_back(smp);
      history_.push_back(smp);
      if (odometry_.size() > 1000) odometry_.pop_front();
      if (history_.size() > 200) history_.pop_front();
    }
    typename W::VehicleCommand c;
    while (vcmd_r_.take(c)) commands_.push_back(c.command_());
    typename W::OffboardControlMode m;
    while (mode_r_.take(m)) ++modes_;
    coflow::msg::OnboardState o;
    while (onboard_r_.take(o)) {
      onboard_.push_back(o);
      unmatched_.push_back({o, odometry_count_});
    }
    // The bridge may be quicker than this test's reader of the same sample: a state is
    // matched against the samples seen up to 20 after its arrival.
    while (!unmatched_.empty()) {
      const bool last_chance = odometry_count_ > unmatched_.front().second + 20;
      if (!match(unmatched_.front().first, last_chance) && !last_chance) break;
      unmatched_.pop_front();
    }
    coflow::msg::MissionReply r;
    while (reply_r_.take(r)) replies_.push_back(r);
    if (bridge_) bridge_->drain();  // its pipe must never fill
  }

  coflow::testing::ShmJanitor janitor_;  // first: cleans after everything else is gone
  coflow::vehicle::RotorParams rotors_;
  double omega_rad_s_{0.0};
  fs::path out_;
  coflow::dds::Waiter waiter_;
  coflow::dds::Participant participant_;
  coflow::dds::Reader<typename P::VehicleStatus> status_r_;
  coflow::dds::Reader<typename P::VehicleOdometry> odometry_r_;
  coflow::dds::Reader<typename P::VehicleCommand> vcmd_r_;
  coflow::dds::Reader<typename P::OffboardControlMode> mode_r_;
  coflow::dds::Writer<decltype(coflow::dds::kCommandTopic)> agent_w_;
  coflow::dds::Writer<decltype(coflow::dds::kArmStateTopic)> arm_w_;
  coflow::dds::Writer<decltype(coflow::dds::kMissionTopic)> mission_w_;
  coflow::dds::Reader<decltype(coflow::dds::kOnboardTopic)> onboard_r_;
  coflow::dds::Reader<decltype(coflow::dds::kMissionReplyTopic)> reply_r_;
  std::vector<coflow::msg::MissionReply> replies_;
  std::unique_ptr<Child> bridge_;
  px4::Px4Status status_{};
  bool have_status_{false};
  std::uint64_t status_count_{0};
  std::deque<Sample> odometry_;
  std::deque<Sample> history_;
  std::uint64_t odometry_count_{0};
  float ground_z_ned_{0.0F};
  double max_height_m_{0.0};
  std::vector<coflow::msg::OnboardState> onboard_;
  std::vector<std::uint32_t> commands_;
  std::uint64_t modes_{0};
  std::uint32_t sequence_{0};
  std::deque<std::pair<coflow::msg::OnboardState, std::uint64_t>> unmatched_;
  std::size_t matched_{0};
  std::size_t mismatched_{0};
  std::string first_mismatch_;
};

// How a flight ends: the bridge killed, or the Agent killed and started again mid-flight.
enum class Ending : std::uint8_t { kBridgeKilled, kAgentRestarted };

struct Leg {
  std::string mode;
  Ending ending{Ending::kBridgeKilled};
};

struct Case {
  std::string release;
  std::vector<Leg> legs;  // flown one after the other on one PX4 boot
};

// For gtest's names and messages: the release, not the struct's bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << "PX4 " << c.release; }

class Px4Sitl : public ::testing::TestWithParam<Case> {};

// [s] how long each part took, printed for docs/hardware.md.
void report(const std::string& what, Clock::time_point since) {
  std::printf("PX4_SITL %s %.2f s (t_s=%.3f)\n", what.c_str(),
              std::chrono::duration<double>(Clock::now() - since).count(),
              std::chrono::duration<double>(Clock::now().time_since_epoch()).count());
}

template <px4::Release R>
void fly(const Case& c) {
  const auto t0 = Clock::now();
  const std::string domain = std::to_string(coflow::testing::test_domain_id());
  sitl::Px4Sitl firmware(c.release, coflow::testing::test_domain_id(),
                         {{"COM_OBL_RC_ACT", "4"}});  // offboard loss: Land
  Flight<R> f;
  // PX4 up through the Agent: its status and odometry on DDS.
  ASSERT_TRUE(f.until(90s, [&] { return f.have_status() && f.odometry_count() > 50; }))
      << "no status or odometry from PX4\n"
      << firmware.log_tail();
  report(c.release + " odometry_on_dds", t0);
  EXPECT_TRUE(firmware.px4_log_has("COM_OBL_RC_ACT: curr: 0 -> new: 4")) << firmware.log_tail();
  EXPECT_TRUE(firmware.px4_log_has("UXRCE_DDS_DOM_ID: curr: 0 -> new: " + domain));
  // Timestamps: the Agent's epoch after time sync, not PX4's boot time (which is seconds).
  for (const Sample& s : f.odometry()) {
    ASSERT_LT(std::llabs(static_cast<long long>(s.rx_epoch_us) -
                         static_cast<long long>(s.o.timestamp_us)),
              1'000'000LL)
        << "PX4 odometry stamped " << s.o.timestamp_us << " us, received at " << s.rx_epoch_us;
    ASSERT_LE(s.o.timestamp_sample_us, s.o.timestamp_us);
    ASSERT_EQ(s.o.pose_frame, px4::frame::kPoseNed);
    ASSERT_EQ(s.o.velocity_frame, px4::frame::kVelocityNed);
  }
  EXPECT_FALSE(f.status().armed());

  for (std::size_t flight = 0; flight < c.legs.size(); ++flight) {
    const std::string& mode = c.legs[flight].mode;
    SCOPED_TRACE("flight " + std::to_string(flight) + ", mode " + mode);
    const auto tf = Clock::now();
    Flight<R>& g = f;
    g.set_relative_thrust(0.0);
    g.start_bridge(fs::path(firmware.folder()) / ("bridge_" + std::to_string(flight)), mode);
    // Until PX4 would arm (its pre-flight checks pass) and the bridge has streamed its proof
    // of life and published healthy states for 200 odometry samples: nothing but the proof
    // of life goes to PX4, and PX4 stays disarmed.
    std::uint64_t ready_at = 0;
    ASSERT_TRUE(g.until(90s,
                        [&] {
                          const bool ready =
                              g.have_status() && g.status().pre_flight_checks_pass &&
                              !g.onboard().empty() &&
                              g.onboard().back().health() == coflow::msg::HEALTH_OK &&
                              g.modes() > 0;
                          if (ready && ready_at == 0) ready_at = g.odometry_count();
                          return ready_at > 0 && g.odometry_count() > ready_at + 200;
                        }))
        << "PX4 never ready to arm (checks " << g.status().pre_flight_checks_pass << ")\n"
        << firmware.log_tail();
    report(c.release + " " + mode + " ready_to_arm", t0);
    EXPECT_TRUE(g.commands().empty()) << "the bridge commanded PX4 before the operator's arm";
    EXPECT_FALSE(g.status().armed());
    // (After a landing PX4 goes back to the mode the user chose, offboard, by itself while the
    // proof of life runs: only the first boot is out of offboard for sure.)
    if (flight == 0) {
      EXPECT_NE(g.status().nav_state, px4::nav::kOffboard);
    }
    EXPECT_GT(g.matched(), 10U);
    EXPECT_EQ(g.mismatched(), 0U) << g.first_mismatch();

    // Stock 1.14 has no reader of the thrust and torque setpoints: the bridge refuses to arm
    // (it armed, and PX4 sat in OFFBOARD with nothing to fly, before the bridge checked).
    if (R == px4::Release::kV1_14) {
      g.bridge().drain();
      const std::size_t lines = g.bridge().lines().size();
      g.mission(coflow::msg::MISSION_ARM);
      bool refused = false;
      ASSERT_TRUE(g.until(10s, [&] {
        g.bridge().drain();
        for (std::size_t i = lines; i < g.bridge().lines().size() && !refused; ++i)
          refused = g.bridge().lines()[i].find("REFUSED px4_bridge=1 PX4 reads none") !=
                    std::string::npos;
        return refused;
      })) << "no refusal";
      ASSERT_TRUE(g.until(2s, [&] { return g.final_reply(g.sequence()) != nullptr; }));
      EXPECT_EQ(g.final_reply(g.sequence())->outcome(), coflow::msg::MISSION_REPLY_REFUSED);
      const std::uint64_t from = g.odometry_count();
      ASSERT_TRUE(g.until(10s, [&] { return g.odometry_count() > from + 100; }));
      EXPECT_TRUE(g.commands().empty()) << "a vehicle command to a PX4 that reads no setpoints";
      EXPECT_FALSE(g.status().armed());
      g.kill_bridge();
      report(c.release + " " + mode + " refused", tf);
      continue;
    }
    // The operator's arm: DO_SET_MODE offboard, then ARM; PX4 armed in OFFBOARD. PX4 may still
    // deny (an estimator settling): the bridge says so, and the operator asks again.
    g.set_relative_thrust(0.72);
    g.set_ground();
    const double onboard_ground_m = g.onboard().back().position_m().z();
    const auto ta = Clock::now();
    bool armed = false;
    for (int attempt = 0; attempt < 5 && !armed; ++attempt) {
      g.bridge().drain();
      const std::size_t lines = g.bridge().lines().size();
      g.mission(coflow::msg::MISSION_ARM);
      armed = g.until(15s, [&] {
        if (g.status().armed() && g.status().nav_state == px4::nav::kOffboard) return true;
        for (std::size_t i = lines; i < g.bridge().lines().size(); ++i)
          if (g.bridge().lines()[i].find("REFUSED px4_bridge=1") != std::string::npos) return true;
        return false;
      });
      armed = g.status().armed() && g.status().nav_state == px4::nav::kOffboard;
    }
    ASSERT_TRUE(armed) << "PX4 not armed in offboard\n" << firmware.log_tail();
    report(c.release + " " + mode + " armed_offboard_after_request", ta);
    ASSERT_GE(g.commands().size(), 2U);
    EXPECT_EQ(g.commands().front(), px4::cmd::kDoSetMode);
    EXPECT_EQ(g.commands().back(), px4::cmd::kComponentArmDisarm);

    // The setpoints: PX4 climbs on them.
    g.reset_matches();
    {
      ASSERT_TRUE(g.until(10s, [&] { return g.height_m() > 0.5; }))
          << "PX4 did not climb on coflow's " << mode << " setpoints (height " << g.height_m()
          << " m)\n"
          << firmware.log_tail();
      report(c.release + " " + mode + " climbed_0.5m", ta);
      EXPECT_EQ(g.status().nav_state, px4::nav::kOffboard);
      // The operator's arm was answered done; a disarm in the air is refused, and says why.
      ASSERT_NE(g.final_reply(g.sequence()), nullptr);
      EXPECT_EQ(g.final_reply(g.sequence())->outcome(), coflow::msg::MISSION_REPLY_DONE);
      g.mission(coflow::msg::MISSION_DISARM);
      ASSERT_TRUE(g.until(2s, [&] { return g.final_reply(g.sequence()) != nullptr; }));
      EXPECT_EQ(g.final_reply(g.sequence())->outcome(), coflow::msg::MISSION_REPLY_REFUSED);
      EXPECT_EQ(g.final_reply(g.sequence())->reason(), "not landed");
      EXPECT_TRUE(g.status().armed());
      EXPECT_GT(g.matched(), 10U);
      EXPECT_EQ(g.mismatched(), 0U) << g.first_mismatch() << " (in flight)";
      // Its sign: ENU z is up (half the climb: the bridge's newest state is a cycle behind).
      EXPECT_GT(g.onboard().back().position_m().z() - onboard_ground_m, 0.25);
    }

    if (c.legs[flight].ending == Ending::kAgentRestarted) {
      // The Agent dies and comes back mid-flight: PX4's client finds the new one, the bridge
      // re-matches (its states are PX4's samples again), and PX4, which lost the offboard
      // signal meanwhile, either flies offboard on fresh setpoints or fails safe; it must not
      // fly on a stale command: in its failsafe the bridge withholds its setpoints.
      const auto tr = Clock::now();
      firmware.kill_agent();
      firmware.start_agent();
      g.reset_matches();
      const std::uint64_t statuses = g.status_count();
      const std::uint64_t samples = g.odometry_count();
      ASSERT_TRUE(g.until(30s,
                          [&] {
                            return g.status_count() > statuses &&
                                   g.odometry_count() > samples + 100 && g.matched() > 10;
                          }))
          << "PX4 not back through the new Agent\n"
          << firmware.log_tail();
      report(c.release + " " + mode + " px4_back_after_agent_restart", tr);
      EXPECT_EQ(g.mismatched(), 0U) << g.first_mismatch() << " (after the Agent's restart)";
      std::printf("PX4_SITL %s after the Agent's restart: armed=%d nav_state=%d failsafe=%d\n",
                  c.release.c_str(), g.status().armed() ? 1 : 0, g.status().nav_state,
                  g.status().failsafe ? 1 : 0);
      // PX4's log: the failsafe while the Agent was gone (its client: "No ping response").
      EXPECT_TRUE(firmware.px4_log_has("Failsafe activated"));
      const std::string phase = g.status().armed() && g.status().nav_state == px4::nav::kOffboard
                                    ? "phase=flying"
                                    : "phase=px4_flying";
      if (phase == "phase=px4_flying") {
        EXPECT_TRUE(!g.status().armed() || g.status().failsafe);
      }
      // The bridge follows: flying on fresh setpoints when PX4 is back in OFFBOARD (1.16 came
      // back there), else handing over to PX4 (setpoints withheld).
      ASSERT_TRUE(!g.status().armed() ||
                  g.until(5s,
                          [&] {
                            g.bridge().drain();
                            const auto& lines = g.bridge().lines();
                            for (auto l = lines.rbegin(); l != lines.rend(); ++l)
                              if (l->find("PX4 px4_bridge=1 phase=") != std::string::npos)
                                return l->find(phase) != std::string::npos;
                            return false;
                          }))
          << "the bridge's phase is not " << phase;
      // Then the bridge goes: PX4 fails safe and lands, as above.
      g.kill_bridge();
      ASSERT_TRUE(g.until(60s, [&] { return !g.status().armed(); }))
          << "PX4 did not land and disarm after the Agent's restart (nav_state "
          << static_cast<int>(g.status().nav_state) << ")\n"
          << firmware.log_tail();
      report(c.release + " " + mode + " landed_disarmed_after_agent_restart", tr);
      EXPECT_LT(g.height_m(), g.max_height_m() - 1.0);
      report(c.release + " " + mode + " flight", tf);
      continue;
    }

    // The bridge dies: PX4's offboard-loss failsafe, then Land, landed, disarmed.
    const auto tk = Clock::now();
    g.kill_bridge();
    ASSERT_TRUE(g.until(10s, [&] {
      return !g.status().armed() || g.status().nav_state != px4::nav::kOffboard;
    })) << firmware.log_tail();
    report(c.release + " " + mode + " failsafe_after_kill", tk);
    EXPECT_GE(std::chrono::duration<double>(Clock::now() - tk).count(), 0.5)
        << "PX4 left offboard before COM_OF_LOSS_T";
    if (g.status().armed()) {
      EXPECT_TRUE(g.status().failsafe);
      ASSERT_TRUE(g.until(60s, [&] { return !g.status().armed(); }))
          << "PX4 did not land and disarm (nav_state " << static_cast<int>(g.status().nav_state)
          << ", height " << g.height_m() << " m)\n"
          << firmware.log_tail();
    }
    report(c.release + " " + mode + " landed_disarmed_after_kill", tk);
    // Disarmed after coming down, not in the air: at least 1 m below the highest point (the
    // estimate's drift, a few decimetres in a flight, stays out of it).
    std::printf("PX4_SITL %s %s highest %.2f m, disarmed at %.2f m\n", c.release.c_str(),
                mode.c_str(), g.max_height_m(), g.height_m());
    EXPECT_LT(g.height_m(), g.max_height_m() - 1.0);
    report(c.release + " " + mode + " flight", tf);
  }
  report(c.release + " total", t0);
}

TEST_P(Px4Sitl, ArmsOnlyOnRequestFliesAndFailsSafeWhenTheBridgeDies) {
  const Case& c = GetParam();
  if (const std::string why = sitl::missing(c.release); !why.empty()) GTEST_SKIP() << why;
  if (const std::string why = sitl::enter_private_network(); !why.empty()) GTEST_SKIP() << why;
  if (c.release == "1.14") fly<px4::Release::kV1_14>(c);
  if (c.release == "1.15") fly<px4::Release::kV1_15>(c);
  if (c.release == "1.16") fly<px4::Release::kV1_16>(c);
}

INSTANTIATE_TEST_SUITE_P(Releases, Px4Sitl,
                         ::testing::Values(Case{"1.14", {{"thrust_torque"}}},
                                           Case{"1.15", {{"thrust_torque"}, {"actuator_motors"}}},
                                           Case{"1.16",
                                                {{"actuator_motors"},
                                                 {"thrust_torque"},
                                                 {"actuator_motors", Ending::kAgentRestarted}}}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = "v" + i.param.release;
                           for (char& ch : n)
                             if (ch == '.') ch = '_';
                           return n;
                         });

}  // namespace
