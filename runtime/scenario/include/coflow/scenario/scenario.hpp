#pragma once
// The scenario: the physical world and the mission, as read from a scenario file.
// Pure data plus validation; no file I/O here (runtime/config reads YAML into it).
// Units are SI, angles in radians; world frame is Z-up (x east, y north, z up).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace coflow::scenario {

// Largest team a scenario may have (team.agents in 2..kMaxTeamSize). Every per-agent
// array in the cores (agent/core, sim/core) and on the wire (idl/truth.idl) is sized by it.
constexpr int kMaxTeamSize = 16;

// Fastest obstacle a scenario may have [m/s]: a person running. Above it a velocity is
// a typo (or cm/s), not a plan.
constexpr double kMaxObstacleSpeedMps = 5.0;

struct Obstacle {
  Eigen::Vector2d center_m{0.0, 0.0};      // [m; world xy] axis of a vertical cylinder, at t = 0
  double radius_m{0.0};                    // [m] physical radius
  Eigen::Vector2d velocity_mps{0.0, 0.0};  // [m/s; world xy] constant; 0: static

  // Axis at time t_s since the start (exactly center_m for a static one).
  Eigen::Vector2d center_at(double t_s) const {
    return velocity_mps.isZero(0.0) ? center_m : Eigen::Vector2d(center_m + t_s * velocity_mps);
  }
  bool moving() const { return !velocity_mps.isZero(0.0); }
};

struct Constraints {
  double v_max_mps{0.8};        // [m/s] centroid speed limit
  double kappa_max_per_m{2.5};  // [1/m] curvature limit of the flown (filtered) path
};

struct Team {
  int agents{2};                 // N aerial manipulators, 2 <= N <= kMaxTeamSize
  double grasp_distance_m{1.2};  // [m] between neighbouring grasp points
  double robot_radius_m{0.3};    // [m] one manipulator with its rotors
};

enum class Airframe { kQuadX, kHex };

// One aerial manipulator: multirotor plus an n-DOF arm whose joints pitch about the
// body y axis (the paper's planar arm). The arm hangs from the body's centre.
struct Manipulator {
  Airframe airframe{Airframe::kQuadX};
  double body_mass_kg{1.5};                             // [kg] multirotor without arm
  Eigen::Vector3d body_inertia_kgm2{0.03, 0.03, 0.05};  // [kg m^2] principal, body frame
  double rotor_arm_m{0.25};                             // [m] rotor distance from the body centre
  double k_f{8.5e-6};                                   // [N/(rad/s)^2] thrust = k_f omega^2
  double k_m{1.4e-7};                                   // [N m/(rad/s)^2] drag torque = k_m omega^2
  double omega_min_rad_s{100.0};                        // [rad/s] idle speed of a rotor
  double omega_max_rad_s{1100.0};                       // [rad/s] maximum speed of a rotor
  double rotor_time_constant_s{0.02};                   // [s] first-order lag of rotor speed
  int arm_dof{2};                                       // n joints
  std::vector<double> link_length_m{0.2, 0.2};          // [m] one per joint
  std::vector<double> link_mass_kg{0.1, 0.1};           // [kg] one per joint, mass at link centre
  std::vector<double> joint_min_rad{-2.6, -2.6};        // [rad]
  std::vector<double> joint_max_rad{2.6, 2.6};          // [rad]

  int rotor_count() const { return airframe == Airframe::kHex ? 6 : 4; }
  double arm_mass_kg() const;
  double total_mass_kg() const { return body_mass_kg + arm_mass_kg(); }
};

// The defaults are the bar of a two-agent team; default_payload() gives the one that
// follows the team (a plate for N >= 3), which is what the scenario loader starts from.
struct Payload {
  double mass_kg{0.5};                              // [kg]
  Eigen::Vector3d inertia_kgm2{0.002, 0.06, 0.06};  // [kg m^2] principal, payload frame
};

// Default payload mass per grasp point: 0.25 kg, the two-agent bar's 0.5 kg shared by two.
// Kept for every N so that each agent carries the same m_o g / N (same hover point, rotor
// margin and gains) whatever the team size.
constexpr double kPayloadMassPerGraspKg = 0.25;

struct Scenario {
  std::string name;
  Eigen::Vector2d start_m{0.0, 0.0};  // [m; world xy] centroid start
  Eigen::Vector2d goal_m{0.0, 0.0};   // [m; world xy] centroid goal
  double altitude_m{1.0};             // [m] flight altitude of the payload
  Constraints constraints;
  std::vector<Obstacle> obstacles;  // unknown to the planner until sensed
  double sensing_range_m{2.0};      // [m] from the centroid to an obstacle's surface
  Team team;
  double obstacle_margin_m{0.1};  // [m] extra clearance added to every inflated radius
  Manipulator manipulator;
  Payload payload;
};

// Radius of the circle on which the N grasp points sit (regular polygon with side
// grasp_distance; N = 2 gives half the grasp distance).
double formation_radius_m(const Team& team);

// Principal inertia [kg m^2; payload frame, z normal, x towards grasp point 1] of a thin
// uniform plate of mass_kg whose outline is the regular polygon of the n >= 3 grasp
// points (circumradius circumradius_m, a vertex on +x). Integrated exactly over the
// polygon (second moments of area), not approximated by a disc; Izz = Ixx + Iyy.
Eigen::Vector3d polygon_plate_inertia_kgm2(int n, double circumradius_m, double mass_kg);

// The payload's inertia when `payload.inertia` is not given: N = 2, the bar of today,
// {0.002, 0.06, 0.06} kg m^2 (a 1.2 m tube of 0.5 kg, kept unchanged whatever the mass so
// that two-agent runs are unchanged); N >= 3, the plate spanning the polygon of the grasp
// points (polygon_plate_inertia_kgm2 on formation_radius_m) with the given mass.
Eigen::Vector3d default_payload_inertia_kgm2(const Team& team, double mass_kg);

// The payload when the scenario's `payload:` says nothing: mass kPayloadMassPerGraspKg
// per agent (0.5 kg for two) and default_payload_inertia_kgm2() for it.
Payload default_payload(const Team& team);

// Obstacle radius as the centroid planner must see it (paper-notes.md erratum 9):
// physical radius + formation radius + robot radius + margin.
double inflated_radius_m(const Scenario& s, const Obstacle& o);

// A problem found by validate(): the dotted key and what is wrong with it.
struct Problem {
  std::string key;
  std::string what;
};

// Checks the rules of contracts.md that the types alone do not carry
// (finite numbers, signs, N >= 2, start and goal outside inflated obstacles, ...).
std::optional<Problem> validate(const Scenario& s);

}  // namespace coflow::scenario
