#include "coflow/px4/settings.hpp"

namespace coflow::px4 {

Px4Settings load_px4_settings(const config::Node& root) {
  Px4Settings s;
  if (!root.has("px4")) return s;
  const config::Node n = root.optional_child("px4");
  n.reject_unknown(
      {"release", "mode", "namespace", "com_of_loss_t", "loss_action", "arm_within_s"});
  s.enabled = true;
  s.release_text = n.optional_string("release", s.release_text);
  const auto r = parse_release(s.release_text);
  if (!r) n.fail("release", "unknown release '" + s.release_text + "' (1.14, 1.15, 1.16)");
  s.release = *r;
  s.mode_text = n.optional_string("mode", s.mode_text);
  const auto m =
      parse_control_mode(s.mode_text == "actuator_motors" ? "direct_actuator" : s.mode_text);
  if (!m) n.fail("mode", "unknown mode '" + s.mode_text + "' (actuator_motors, thrust_torque)");
  s.mode = *m;
  if (const char* why = control_mode_problem(s.release, s.mode)) n.fail("mode", why);
  s.namespace_prefix = n.optional_string("namespace", s.namespace_prefix);
  // The longest vehicle namespace (prefix + "_16") must still be one PX4 accepts.
  if (!valid_namespace(s.vehicle_namespace(16))) {
    n.fail("namespace", "'" + s.namespace_prefix +
                            "' is not a PX4 namespace (a letter, then letters, digits or _)");
  }
  s.com_of_loss_t_s = n.optional_double("com_of_loss_t", s.com_of_loss_t_s, 0.05, 60.0);
  const std::string a = n.optional_string("loss_action", "position");
  if (a == "position") {
    s.loss_action = LossAction::kPosition;
  } else if (a == "land") {
    s.loss_action = LossAction::kLand;
  } else if (a == "hold") {
    s.loss_action = LossAction::kHold;
  } else {
    n.fail("loss_action", "must be position, land or hold, not '" + a + "'");
  }
  s.arm_within_s = n.optional_double("arm_within_s", s.arm_within_s, 1.0, 3600.0);
  return s;
}

}  // namespace coflow::px4
