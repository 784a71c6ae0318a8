#pragma once
// What `coflow view` shows, built from the samples it reads and serialized as the JSON
// frame it pushes to each page (docs/view.md). Pure: the server hands in plain values
// (no IDL types), times come in as arguments.
#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coflow::view {

struct Xyz {
  double x{0.0}, y{0.0}, z{0.0};  // [m; world, Z-up]
};

// The values of HEALTH_* and PLAN_* (idl/common.idl, idl/planner.idl), as the page names them.
std::string_view mode_name(std::uint8_t health);
std::string_view plan_status_name(std::uint8_t status);
// The names of the set HW_FAULT_* bits (idl/sensing.idl), "not_flying" for HW_NOT_FLYING.
std::vector<std::string> fault_names(std::uint32_t hardware_faults);

// What a scenario says that the page draws (all optional: the view runs without one).
struct ViewSettings {
  std::string scenario_name;
  int agents{0};                                         // 0: as many as the samples show
  std::optional<std::array<double, 2>> start_m, goal_m;  // [m; world xy]
  double omega_max_rad_s{0.0};  // [rad/s] 0: unknown, no per-agent rotor margin
};

struct TruthIn {
  std::uint64_t sample_time_ns{0};  // [ns] the run's clock
  std::uint64_t step{0};
  Xyz payload_m;
  std::vector<Xyz> agents_m;  // agent i at index i-1
  double internal_force_n{0.0};
  double max_rotor_speed_ratio{0.0};
};

struct SetpointIn {
  Xyz position_m;                     // filtered centroid x_c^f
  std::array<double, 2> desired_m{};  // raw desired centroid x_c^d (on the streamline)
  double kappa_per_m{0.0};
  std::uint8_t status{0};  // PLAN_*
};

struct PathIn {
  std::uint32_t revision{0};
  std::vector<std::array<double, 2>> points_m;
  std::uint32_t known_obstacles{0};
  std::uint8_t status{0};
};

// The commands the page's buttons send.
enum class PageCommand { kGo, kHold, kLand };
std::string_view to_string(PageCommand c);

// A page's text frame: {"command":"hold"|"go"|"land"}. nullopt (and why) for anything else.
std::optional<PageCommand> parse_page_command(std::string_view text, std::string& why);

class ViewState {
 public:
  explicit ViewState(ViewSettings settings);

  void on_truth(const TruthIn& t);
  // A motion-capture pose (body 0 the payload, i agent i): where the bodies are drawn from
  // when no truth comes (a flight on hardware); the truth wins when there is one.
  void on_pose(std::uint32_t body_id, const Xyz& position_m, bool valid);
  void on_agent_state(std::uint32_t id, std::uint8_t health, std::uint64_t step);
  void on_onboard(std::uint32_t id, std::uint8_t health, std::uint32_t hardware_faults);
  // rotor speeds [rad/s], the first `count` used.
  void on_command(std::uint32_t id, const double* rotor_rad_s, int count,
                  std::uint32_t saturation_flags);
  void on_setpoint(const SetpointIn& s);
  void on_path(const PathIn& p);
  void on_obstacle(std::uint32_t id, double x_m, double y_m, double radius_m);
  void on_mission(PageCommand c, std::uint32_t sequence_number, std::int64_t sent_wall_ns);
  // The DDS source timestamp of a sample taken [ns since the epoch, CLOCK_REALTIME]: the
  // frame says the newest of all (source_ns) and the oldest taken since the last frame
  // pushed (oldest_new_ns, 0 when none): how long a sample waited for its frame.
  void on_source_time(std::int64_t source_wall_ns);
  // A frame went out to the pages: the next one's oldest_new_ns starts afresh.
  void frame_pushed() { oldest_new_ns_ = 0; }

  // The frame: `seq` its number, `sent_wall_ns` when it is built, `counters` the server's.
  nlohmann::json frame(std::uint64_t seq, std::int64_t sent_wall_ns,
                       const nlohmann::json& counters) const;

  std::uint64_t samples() const { return samples_; }

 private:
  struct Agent {
    bool have_position{false};
    Xyz position_m;
    bool have_state{false};
    std::uint8_t health{0};
    std::uint64_t step{0};
    bool have_onboard{false};
    std::uint8_t onboard_health{0};
    std::uint32_t hardware_faults{0};
    bool have_command{false};
    std::uint32_t saturation_flags{0};
    double max_rotor_rad_s{0.0};  // [rad/s] of its newest command
  };
  Agent& agent(std::uint32_t id);
  nlohmann::json agent_json(std::uint32_t id, const Agent& a) const;

  ViewSettings settings_;
  std::map<std::uint32_t, Agent> agents_;
  std::optional<TruthIn> truth_;
  std::optional<Xyz> pose_payload_m_;  // the payload's motion-capture pose
  bool have_pose_{false};
  std::optional<SetpointIn> setpoint_;
  std::optional<PathIn> path_;
  struct Obstacle {
    double x_m, y_m, radius_m;
  };
  std::map<std::uint32_t, Obstacle> obstacles_;
  struct Mission {
    PageCommand command;
    std::uint32_t sequence_number;
    std::int64_t sent_wall_ns;
  };
  std::optional<Mission> mission_;
  std::int64_t newest_source_ns_{0};
  std::int64_t oldest_new_ns_{0};
  std::uint64_t samples_{0};
};

}  // namespace coflow::view
