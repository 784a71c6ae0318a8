#include "coflow/config/scenario_loader.hpp"

#include <iostream>

namespace coflow::config {

namespace {

// Keys of the scenario file; component sections are read by their own loaders.
const std::vector<std::string> kTopKeys = {
    "name",
    "start",
    "goal",
    "altitude",
    "constraints",
    "obstacles",
    "sensing_range",
    "team",
    "obstacle_margin",
    "manipulator",
    "payload",
    "planner",
    "agent",
    "sim",
    "mocap",
    "run",
    "failsafe",
    "arm_servos",  // arm_servos: hardware_bridge/dynamixel/io (arm_servos_loader.hpp)
    "px4"};        // px4: hardware_bridge/px4/core (coflow/px4/settings.hpp)

scenario::Manipulator load_manipulator(const Node& n, scenario::Manipulator m) {
  n.reject_unknown({"airframe", "body_mass", "body_inertia", "rotor_arm", "k_f", "k_m", "omega_min",
                    "omega_max", "rotor_time_constant", "arm_dof", "link_length", "link_mass",
                    "joint_min", "joint_max"});
  const std::string frame = n.optional_string("airframe", "quad_x");
  if (frame == "quad_x") {
    m.airframe = scenario::Airframe::kQuadX;
  } else if (frame == "hex") {
    m.airframe = scenario::Airframe::kHex;
  } else {
    n.fail("airframe", "must be quad_x or hex, not '" + frame + "'");
  }
  m.body_mass_kg = n.optional_double("body_mass", m.body_mass_kg, 1e-3, 1e3);
  m.body_inertia_kgm2 = n.optional_vec3("body_inertia", m.body_inertia_kgm2);
  m.rotor_arm_m = n.optional_double("rotor_arm", m.rotor_arm_m, 1e-3, 10.0);
  m.k_f = n.optional_double("k_f", m.k_f, 1e-12, 1.0);
  m.k_m = n.optional_double("k_m", m.k_m, 1e-14, 1.0);
  m.omega_min_rad_s = n.optional_double("omega_min", m.omega_min_rad_s, 0.0, 1e5);
  m.omega_max_rad_s = n.optional_double("omega_max", m.omega_max_rad_s, 1.0, 1e5);
  m.rotor_time_constant_s =
      n.optional_double("rotor_time_constant", m.rotor_time_constant_s, 1e-4, 10.0);
  const int dof = n.optional_int("arm_dof", m.arm_dof, 1, 6);
  if (dof != m.arm_dof) {
    // A different DOF without explicit links gets equal links of the default length.
    m.arm_dof = dof;
    m.link_length_m.assign(static_cast<std::size_t>(dof), 0.2);
    m.link_mass_kg.assign(static_cast<std::size_t>(dof), 0.1);
    m.joint_min_rad.assign(static_cast<std::size_t>(dof), -2.6);
    m.joint_max_rad.assign(static_cast<std::size_t>(dof), 2.6);
  }
  m.link_length_m = n.optional_doubles("link_length", m.link_length_m, 1e-3, 10.0);
  m.link_mass_kg = n.optional_doubles("link_mass", m.link_mass_kg, 0.0, 100.0);
  m.joint_min_rad = n.optional_doubles("joint_min", m.joint_min_rad, -7.0, 7.0);
  m.joint_max_rad = n.optional_doubles("joint_max", m.joint_max_rad, -7.0, 7.0);
  const auto n_dof = static_cast<std::size_t>(m.arm_dof);
  if (m.link_length_m.size() != n_dof) n.fail("link_length", "needs arm_dof entries");
  if (m.link_mass_kg.size() != n_dof) n.fail("link_mass", "needs arm_dof entries");
  if (m.joint_min_rad.size() != n_dof) n.fail("joint_min", "needs arm_dof entries");
  if (m.joint_max_rad.size() != n_dof) n.fail("joint_max", "needs arm_dof entries");
  return m;
}

}  // namespace

scenario::Scenario load_scenario(const Node& root) {
  root.reject_unknown(kTopKeys);
  scenario::Scenario s;
  s.name = root.optional_string("name", "unnamed");
  s.start_m = root.required_vec2("start");
  s.goal_m = root.required_vec2("goal");
  s.altitude_m = root.required_double("altitude", 0.05, 1e4);
  const Node c = root.child("constraints");
  c.reject_unknown({"v_max", "kappa_max"});
  s.constraints.v_max_mps = c.required_double("v_max", 1e-3, 100.0);
  s.constraints.kappa_max_per_m = c.required_double("kappa_max", 1e-3, 1e3);
  for (const Node& o : root.list("obstacles", false)) {
    o.reject_unknown({"center", "radius", "velocity"});
    scenario::Obstacle ob;
    ob.center_m = o.required_vec2("center");
    ob.radius_m = o.required_double("radius", 0.0, 1e4);
    if (o.has("velocity")) ob.velocity_mps = o.required_vec2("velocity");
    s.obstacles.push_back(ob);
  }
  s.sensing_range_m = root.required_double("sensing_range", 1e-3, 1e4);
  const Node t = root.child("team");
  t.reject_unknown({"agents", "grasp_distance", "robot_radius"});
  s.team.agents = t.required_int("agents", 2, scenario::kMaxTeamSize);
  s.team.grasp_distance_m = t.required_double("grasp_distance", 1e-3, 100.0);
  s.team.robot_radius_m = t.required_double("robot_radius", 0.0, 100.0);
  s.obstacle_margin_m = root.optional_double("obstacle_margin", s.obstacle_margin_m, 0.0, 100.0);
  s.manipulator = load_manipulator(root.optional_child("manipulator"), s.manipulator);
  const Node p = root.optional_child("payload");
  p.reject_unknown({"mass", "inertia"});
  // The payload follows the team (a bar for two, a plate for more) unless it is given.
  s.payload = scenario::default_payload(s.team);
  s.payload.mass_kg = p.optional_double("mass", s.payload.mass_kg, 1e-4, 1e4);
  s.payload.inertia_kgm2 = p.has("inertia")
                               ? p.optional_vec3("inertia", s.payload.inertia_kgm2)
                               : scenario::default_payload_inertia_kgm2(s.team, s.payload.mass_kg);
  if (const auto problem = scenario::validate(s)) {
    throw ConfigError(root.file(), problem->key, problem->what);
  }
  return s;
}

scenario::Scenario load_scenario_file(const std::string& path) {
  return load_scenario(Node::load_file(path));
}

int report_config_error(const ConfigError& e) {
  // One write, so that no other thread's output (Fast DDS's logger) splits the line.
  const std::string line = std::string("coflow: ") + e.what() + "\n";
  std::cerr.write(line.data(), static_cast<std::streamsize>(line.size()));
  return 2;
}

}  // namespace coflow::config
