// Rotor normalisation, motor order and the thrust/torque normalisation for PX4's allocator.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <random>

#include "coflow/px4/motor_map.hpp"
#include "coflow/px4/rotor_normalisation.hpp"
#include "coflow/px4/setpoints.hpp"
#include "coflow/px4/wrench_normalisation.hpp"
#include "coflow/vehicle/mixer.hpp"

namespace {

using namespace coflow::px4;
using coflow::scenario::Airframe;
using coflow::scenario::Manipulator;
using coflow::vehicle::RotorParams;

Manipulator manipulator(Airframe a) {
  Manipulator m;
  m.airframe = a;
  return m;
}

RotorParams rotors(Airframe a) { return coflow::vehicle::rotor_params_from(manipulator(a)); }

// --- rotor speed <-> ActuatorMotors.control

TEST(Px4RotorNormalisation, EndsOfTheSpeedRangeAreZeroAndOne) {
  const RotorParams r = rotors(Airframe::kQuadX);
  EXPECT_DOUBLE_EQ(relative_thrust(r.omega_min_rad_s, r), 0.0);
  EXPECT_DOUBLE_EQ(relative_thrust(r.omega_max_rad_s, r), 1.0);
  EXPECT_DOUBLE_EQ(relative_thrust(0.5 * r.omega_min_rad_s, r), 0.0);  // below idle: clamped
  EXPECT_DOUBLE_EQ(relative_thrust(2.0 * r.omega_max_rad_s, r), 1.0);
  EXPECT_TRUE(std::isnan(relative_thrust(std::nan(""), r)));
}

TEST(Px4RotorNormalisation, IsAffineInThrustAndInvertible) {
  const RotorParams r = rotors(Airframe::kQuadX);
  std::mt19937 rng(1310);
  std::uniform_real_distribution<double> w(r.omega_min_rad_s, r.omega_max_rad_s);
  for (int i = 0; i < 200; ++i) {
    const double omega = w(rng);
    const double u = relative_thrust(omega, r);
    // PX4's contract: control is relative thrust between idle and full.
    const double thrust = r.k_f * omega * omega;
    EXPECT_NEAR(thrust, r.thrust_min_n() + u * (r.thrust_max_n() - r.thrust_min_n()), 1e-9);
    EXPECT_NEAR(omega_from_relative_thrust(u, r), omega, 1e-9);
  }
}

TEST(Px4RotorNormalisation, Px4ThrustCurveWithTheRecommendedFactorIsAnEscLinearInSpeed) {
  // PX4's output driver turns relative thrust u into the signal x in [0, 1] by inverting
  // u = f x^2 + (1 - f) x (FunctionMotors). With f = thrust_model_factor(), an ESC whose speed
  // is omega_min + x (omega_max - omega_min) must spin exactly at the commanded speed.
  const RotorParams r = rotors(Airframe::kHex);
  const double f = thrust_model_factor(r);
  EXPECT_GT(f, 0.0);
  EXPECT_LE(f, 1.0);
  for (int i = 0; i <= 100; ++i) {
    const double omega = r.omega_min_rad_s + (r.omega_max_rad_s - r.omega_min_rad_s) * i / 100.0;
    const double u = relative_thrust(omega, r);
    // PX4's inversion (the root of f x^2 + (1-f) x - u = 0 in [0, 1]).
    const double b = (1.0 - f);
    const double x = (-b + std::sqrt(b * b + 4.0 * f * u)) / (2.0 * f);
    const double esc_omega = r.omega_min_rad_s + x * (r.omega_max_rad_s - r.omega_min_rad_s);
    EXPECT_NEAR(esc_omega, omega, 1e-9 * r.omega_max_rad_s) << "at " << omega << " rad/s";
  }
}

// --- motor order

TEST(Px4MotorMap, StandardPx4SpinsAreTheMirrorOfCoflowsAndAreRefused) {
  for (Airframe a : {Airframe::kQuadX, Airframe::kHex}) {
    const MotorMapResult m = make_motor_map(rotors(a), px4_default_geometry(a));
    EXPECT_EQ(m.error, MotorMapError::kSpinMismatch);
    EXPECT_EQ(m.rotor, 0);
  }
}

TEST(Px4MotorMap, QuadXByPositionOnAVehicleWithCoflowsSpins) {
  const MotorMapResult m = make_motor_map(
      rotors(Airframe::kQuadX), with_reversed_spins(px4_default_geometry(Airframe::kQuadX)));
  ASSERT_EQ(m.error, MotorMapError::kNone);
  // coflow 0 front left -> PX4 motor 3; 1 rear left -> 2; 2 rear right -> 4; 3 front right -> 1.
  EXPECT_EQ(m.map.px4_of_coflow[0], 2);
  EXPECT_EQ(m.map.px4_of_coflow[1], 1);
  EXPECT_EQ(m.map.px4_of_coflow[2], 3);
  EXPECT_EQ(m.map.px4_of_coflow[3], 0);
}

TEST(Px4MotorMap, HexXByPositionOnAVehicleWithCoflowsSpins) {
  const MotorMapResult m = make_motor_map(
      rotors(Airframe::kHex), with_reversed_spins(px4_default_geometry(Airframe::kHex)));
  ASSERT_EQ(m.error, MotorMapError::kNone);
  // coflow 30 deg front left -> PX4 3; 90 left -> 2; 150 rear left -> 6; 210 rear right -> 4;
  // 270 right -> 1; 330 front right -> 5 (PX4 motor n is control[n-1]).
  const std::array<int, 6> expected{2, 1, 5, 3, 0, 4};
  for (int k = 0; k < 6; ++k)
    EXPECT_EQ(m.map.px4_of_coflow[static_cast<std::size_t>(k)],
              expected[static_cast<std::size_t>(k)]);
}

TEST(Px4MotorMap, WrongCountOrPositionIsReported) {
  EXPECT_EQ(make_motor_map(rotors(Airframe::kQuadX), px4_default_geometry(Airframe::kHex)).error,
            MotorMapError::kCountMismatch);
  Px4Geometry g = with_reversed_spins(px4_default_geometry(Airframe::kQuadX));
  g.rotors[0] = {1.0, 0.0, g.rotors[0].spin};  // "front right" moved straight ahead
  const MotorMapResult m = make_motor_map(rotors(Airframe::kQuadX), g);
  EXPECT_EQ(m.error, MotorMapError::kNoRotorAtPosition);
  EXPECT_EQ(m.rotor, 3);  // coflow's front right finds no PX4 rotor
}

TEST(Px4Setpoints, MotorsGoToPx4SlotsAndUnusedSlotsStop) {
  const RotorParams r = rotors(Airframe::kQuadX);
  const MotorMapResult m =
      make_motor_map(r, with_reversed_spins(px4_default_geometry(Airframe::kQuadX)));
  const SetpointBuilder b(r, m.map);
  const double omega[4] = {r.omega_min_rad_s, r.omega_max_rad_s, 600.0, 800.0};
  ASSERT_EQ(b.invalid_reason(omega, 4), nullptr);
  const MotorSetpoint sp = b.motors(omega);
  EXPECT_FLOAT_EQ(sp.control[2], 0.0F);  // coflow 0 -> PX4 motor 3
  EXPECT_FLOAT_EQ(sp.control[1], 1.0F);  // coflow 1 -> PX4 motor 2
  EXPECT_FLOAT_EQ(sp.control[3], static_cast<float>(relative_thrust(600.0, r)));
  EXPECT_FLOAT_EQ(sp.control[0], static_cast<float>(relative_thrust(800.0, r)));
  for (std::size_t i = 4; i < sp.control.size(); ++i) EXPECT_TRUE(std::isnan(sp.control[i]));
  const double bad[4] = {500.0, std::nan(""), 500.0, 500.0};
  EXPECT_NE(b.invalid_reason(bad, 4), nullptr);
  EXPECT_NE(b.invalid_reason(omega, 3), nullptr);
  const double fast[4] = {500.0, 2.0 * r.omega_max_rad_s, 500.0, 500.0};
  EXPECT_NE(b.invalid_reason(fast, 4), nullptr);
}

TEST(Px4Setpoints, DirectActuatorNeeds115) {
  EXPECT_NE(control_mode_problem(Release::kV1_14, ControlMode::kDirectActuator), nullptr);
  EXPECT_EQ(control_mode_problem(Release::kV1_15, ControlMode::kDirectActuator), nullptr);
  EXPECT_EQ(control_mode_problem(Release::kV1_14, ControlMode::kThrustTorque), nullptr);
  EXPECT_EQ(parse_control_mode("thrust_torque"), ControlMode::kThrustTorque);
  EXPECT_FALSE(parse_control_mode("motors").has_value());
  const OffboardModeFlags f = offboard_flags(ControlMode::kDirectActuator);
  EXPECT_TRUE(f.direct_actuator);
  EXPECT_FALSE(f.thrust_and_torque);
}

// --- thrust and torque

// PX4's allocation as its source describes it (ControlAllocationPseudoInverse, 1.14..1.16),
// in PX4's own parameter units (CA_ROTORn_PX/PY, CT, KM), built independently of the bridge.
struct Px4Allocator {
  Eigen::MatrixXd mix;  // n x 4: [roll, pitch, yaw, thrust z] -> relative thrust
  Px4Allocator(const Px4Geometry& g, double arm_m, double ct, double km) {
    const int n = g.count;
    Eigen::MatrixXd b(4, n);
    for (int i = 0; i < n; ++i) {
      const Px4Rotor& r = g.rotors[static_cast<std::size_t>(i)];
      const Eigen::Vector3d p(arm_m * r.px_m, arm_m * r.py_m, 0.0);
      const Eigen::Vector3d axis(0.0, 0.0, -1.0);
      const Eigen::Vector3d moment = ct * p.cross(axis) - ct * km * r.spin * axis;
      b.col(i) << moment, ct * axis.z();
    }
    mix = b.transpose() * (b * b.transpose()).inverse();
    auto nz = [](const Eigen::VectorXd& c) {
      int k = 0;
      for (Eigen::Index i = 0; i < c.size(); ++i) k += std::abs(c[i]) > 1e-3 ? 1 : 0;
      return k;
    };
    const double s_rp = std::max(std::sqrt(mix.col(0).squaredNorm() / (nz(mix.col(0)) / 2.0)),
                                 std::sqrt(mix.col(1).squaredNorm() / (nz(mix.col(1)) / 2.0)));
    const double s_yaw = mix.col(2).maxCoeff();
    double sum = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) sum += std::abs(mix(i, 3));
    const double s_thrust = sum / nz(mix.col(3));
    mix.col(0) /= s_rp;
    mix.col(1) /= s_rp;
    mix.col(2) /= s_yaw;
    mix.col(3) /= s_thrust;
  }
};

// The physical wrench [T along +z FLU, M FLU] of relative thrusts u on PX4's motors, for a
// vehicle with the layout `g` and coflow's rotor model.
Eigen::Vector4d physical(const Px4Geometry& g, const RotorParams& r, const Eigen::VectorXd& u) {
  Eigen::Vector4d w = Eigen::Vector4d::Zero();
  for (int i = 0; i < g.count; ++i) {
    const Px4Rotor& rot = g.rotors[static_cast<std::size_t>(i)];
    const double t = r.thrust_min_n() + u[i] * (r.thrust_max_n() - r.thrust_min_n());
    const Eigen::Vector3d p_flu(r.arm_m * rot.px_m, -r.arm_m * rot.py_m, 0.0);
    const Eigen::Vector3d m =
        p_flu.cross(Eigen::Vector3d(0, 0, t)) - Eigen::Vector3d(0, 0, rot.spin * r.k_m / r.k_f * t);
    w += Eigen::Vector4d(t, m.x(), m.y(), m.z());
  }
  return w;
}

TEST(Px4WrenchNormalisation, Px4AllocatesTheNormalisedSetpointToTheRequestedWrench) {
  // The vehicle is PX4's standard build (its spins, its CT and arm length in its parameters,
  // which differ from the real ones on purpose): the wrench PX4's allocator produces from the
  // bridge's setpoint must be the wrench coflow asked for.
  std::mt19937 rng(1311);
  for (Airframe a : {Airframe::kQuadX, Airframe::kHex}) {
    const RotorParams r = rotors(a);
    const WrenchNormaliser norm(r);
    const Px4Geometry g = px4_default_geometry(a);
    const Px4Allocator px4(g, 0.15, 6.5, 0.05);
    const double hover_n = 0.6 * r.count * r.thrust_max_n() * 0.5;
    std::uniform_real_distribution<double> dm(-0.3, 0.3), dt(-2.0, 2.0), dyaw(-0.02, 0.02);
    for (int i = 0; i < 200; ++i) {
      const double thrust_n = hover_n + dt(rng);
      const Eigen::Vector3d moment(dm(rng), dm(rng), dyaw(rng));
      bool saturated = true;
      const ThrustTorqueSetpoint sp = norm.normalise(thrust_n, moment, &saturated);
      ASSERT_FALSE(saturated);
      EXPECT_EQ(sp.thrust_frd[0], 0.0F);
      EXPECT_EQ(sp.thrust_frd[1], 0.0F);
      EXPECT_LT(sp.thrust_frd[2], 0.0F);  // lift is -z in FRD
      const Eigen::Vector4d c(sp.torque_frd[0], sp.torque_frd[1], sp.torque_frd[2],
                              sp.thrust_frd[2]);
      const Eigen::VectorXd u = px4.mix * c;
      const Eigen::Vector4d w = physical(g, r, u);
      // float setpoints: relative error ~1e-7 of the largest term
      EXPECT_NEAR(w[0], thrust_n, 1e-4 * hover_n) << "airframe " << static_cast<int>(a);
      EXPECT_NEAR(w[1], moment.x(), 2e-5);
      EXPECT_NEAR(w[2], moment.y(), 2e-5);
      EXPECT_NEAR(w[3], moment.z(), 2e-5);
    }
  }
}

TEST(Px4WrenchNormalisation, EqualRotorsAreZeroTorqueAndMinusTheirRelativeThrust) {
  for (Airframe a : {Airframe::kQuadX, Airframe::kHex}) {
    const RotorParams r = rotors(a);
    const SetpointBuilder b(r, MotorMap{});
    std::array<double, 6> omega{};
    omega.fill(700.0);
    const ThrustTorqueSetpoint sp = b.thrust_torque(omega.data());
    for (float t : sp.torque_frd) EXPECT_NEAR(t, 0.0F, 1e-6F);
    EXPECT_NEAR(sp.thrust_frd[2], -static_cast<float>(relative_thrust(700.0, r)), 1e-6F);
  }
}

TEST(Px4WrenchNormalisation, InverseAndRelativeThrustsMatchCoflowsMixer) {
  const RotorParams r = rotors(Airframe::kQuadX);
  const WrenchNormaliser norm(r);
  const coflow::vehicle::Mixer mixer(r);
  coflow::vehicle::VectorR omega(4);
  omega << 650.0, 700.0, 720.0, 680.0;
  const Eigen::Vector4d w = mixer.wrench_from_speeds(omega);
  const ThrustTorqueSetpoint sp = norm.normalise(w[0], w.tail<3>());
  EXPECT_TRUE(norm.physical_wrench(sp).isApprox(w, 1e-5));
  // PX4 (on a vehicle with coflow's spins) gives back each rotor's relative thrust.
  const coflow::vehicle::VectorR u = norm.relative_thrusts(sp);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(u[k], relative_thrust(omega[k], r), 1e-5);
}

TEST(Px4WrenchNormalisation, BeyondThePx4RangeIsClampedAndReported) {
  const WrenchNormaliser norm(rotors(Airframe::kQuadX));
  bool saturated = false;
  const ThrustTorqueSetpoint sp = norm.normalise(10.0, Eigen::Vector3d(50.0, 0.0, 0.0), &saturated);
  EXPECT_TRUE(saturated);
  EXPECT_FLOAT_EQ(sp.torque_frd[0], 1.0F);
  const ThrustTorqueSetpoint bad = norm.normalise(std::nan(""), Eigen::Vector3d::Zero());
  EXPECT_TRUE(std::isnan(bad.thrust_frd[2]));
}

TEST(Px4WrenchNormalisation, ScalesDoNotDependOnSpinDirection) {
  // The standard PX4 build and a build with coflow's spins normalise the same way, so the
  // bridge may use coflow's model for either.
  const RotorParams r = rotors(Airframe::kHex);
  RotorParams mirrored = r;
  for (int k = 0; k < r.count; ++k) mirrored.spin[static_cast<std::size_t>(k)] *= -1.0;
  EXPECT_TRUE(WrenchNormaliser(r).scales().isApprox(WrenchNormaliser(mirrored).scales(), 1e-12));
}

}  // namespace
