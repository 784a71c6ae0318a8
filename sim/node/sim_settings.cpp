#include "coflow/sim/node/sim_settings.hpp"

namespace coflow::sim {

SimConfig load_sim_config(const config::Node& root) {
  const config::Node n = root.optional_child("sim");
  n.reject_unknown({"step_s", "seed", "gravity", "body_drag", "payload_drag", "mocap", "wind",
                    "downwash", "grasp", "sense_from", "natnet", "answer_window", "catch_up",
                    "offboard_loss"});
  SimConfig c;
  c.step_s = n.optional_double("step_s", c.step_s, 1e-5, 0.001);
  c.seed = static_cast<std::uint64_t>(n.optional_int("seed", static_cast<int>(c.seed), 0));
  c.gravity_mps2 = n.optional_double("gravity", c.gravity_mps2, 0.0, 100.0);
  c.body_drag_n_s_per_m = n.optional_double("body_drag", c.body_drag_n_s_per_m, 0.0, 100.0);
  c.payload_drag_n_s_per_m =
      n.optional_double("payload_drag", c.payload_drag_n_s_per_m, 0.0, 100.0);
  const config::Node m = n.optional_child("mocap");
  m.reject_unknown({"rate_hz", "position_noise", "orientation_noise", "latency", "latency_jitter",
                    "drop_probability", "occlusion_probability"});
  c.mocap.rate_hz = m.optional_double("rate_hz", c.mocap.rate_hz, 1.0, 1000.0);
  c.mocap.position_noise_std_m =
      m.optional_double("position_noise", c.mocap.position_noise_std_m, 0.0, 1.0);
  c.mocap.orientation_noise_std_rad =
      m.optional_double("orientation_noise", c.mocap.orientation_noise_std_rad, 0.0, 1.0);
  c.mocap.latency_s = m.optional_double("latency", c.mocap.latency_s, 0.0, 1.0);
  c.mocap.latency_jitter_std_s =
      m.optional_double("latency_jitter", c.mocap.latency_jitter_std_s, 0.0, 1.0);
  c.mocap.drop_probability =
      m.optional_double("drop_probability", c.mocap.drop_probability, 0.0, 1.0);
  c.mocap.occlusion_probability =
      m.optional_double("occlusion_probability", c.mocap.occlusion_probability, 0.0, 1.0);
  const config::Node w = n.optional_child("wind");
  w.reject_unknown({"mean", "gust_std", "gust_time_constant"});
  c.wind.mean_mps = w.optional_vec3("mean", c.wind.mean_mps);
  c.wind.gust_std_mps = w.optional_double("gust_std", c.wind.gust_std_mps, 0.0, 50.0);
  c.wind.gust_time_constant_s =
      w.optional_double("gust_time_constant", c.wind.gust_time_constant_s, 0.01, 100.0);
  const config::Node d = n.optional_child("downwash");
  d.reject_unknown({"enabled", "max_thrust_loss"});
  c.downwash.enabled = d.optional_bool("enabled", c.downwash.enabled);
  c.downwash.max_thrust_loss =
      d.optional_double("max_thrust_loss", c.downwash.max_thrust_loss, 0.0, 1.0);
  const config::Node g = n.optional_child("grasp");
  g.reject_unknown({"stiffness", "damping"});
  c.grasp.stiffness_n_per_m = g.optional_double("stiffness", c.grasp.stiffness_n_per_m, 1.0, 1e7);
  c.grasp.damping_n_s_per_m = g.optional_double("damping", c.grasp.damping_n_s_per_m, 0.0, 1e5);
  return c;
}

NatNetEmitterSettings load_natnet_emitter(const config::Node& root) {
  const config::Node n = root.optional_child("sim").optional_child("natnet");
  n.reject_unknown({"enabled", "command_port", "data_port", "up_axis"});
  NatNetEmitterSettings s;
  s.enabled = n.optional_bool("enabled", s.enabled);
  s.command_port =
      static_cast<std::uint16_t>(n.optional_int("command_port", s.command_port, 1, 65535));
  s.data_port = static_cast<std::uint16_t>(n.optional_int("data_port", s.data_port, 1, 65535));
  const std::string up = n.optional_string("up_axis", "y");
  if (up != "y" && up != "z") n.fail("up_axis", "must be y or z");
  s.up_axis_z = up == "z";
  return s;
}

SimSettings load_sim_settings(const config::Node& root) {
  SimSettings s;
  s.sim = load_sim_config(root);
  const config::Node n = root.optional_child("sim");
  const std::string from = n.optional_string("sense_from", "desired");
  if (from != "desired" && from != "payload") n.fail("sense_from", "must be desired or payload");
  s.sense_from_payload = from == "payload";
  s.answer_window = n.optional_double("answer_window", s.answer_window, 0.0, 0.9);
  s.catch_up_s = n.optional_double("catch_up", s.catch_up_s, 0.0, 10.0);
  s.offboard_loss_s = n.optional_double("offboard_loss", s.offboard_loss_s, 0.0, 60.0);
  s.natnet = load_natnet_emitter(root);
  return s;
}

}  // namespace coflow::sim
