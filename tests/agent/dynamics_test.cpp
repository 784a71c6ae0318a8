// Decentralized dynamics (paper (1)-(8)): structure and agreement with an independent
// energy computation done here from first principles (finite differences of positions).
#include "coflow/agent/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "coflow/agent/rotation.hpp"
#include "test_support.hpp"

namespace coflow::agent {
namespace {

struct Fixture {
  ManipulatorParams params;
  PayloadShare payload;
  explicit Fixture(int dof, scenario::Airframe frame = scenario::Airframe::kQuadX) {
    params = manipulator_params_from(test::manipulator(frame, dof));
    scenario::Payload p;
    scenario::Team team;
    payload = payload_share_from(p, team, 0.3);  // turned payload frame: full 3x3 inertia
    // A share away from the grasp point exercises the grasp matrix and the lever arm.
    payload.com_in_ee_m = Eigen::Vector3d(0.6, 0.05, -0.02);
  }
};

VectorQ random_q(std::mt19937_64& rng, int n) {
  VectorQ q(n);
  for (int i = 0; i < 3; ++i) q[i] = test::uniform(rng, -2.0, 2.0);
  q[3] = test::uniform(rng, -0.5, 0.5);
  q[4] = test::uniform(rng, -0.5, 0.5);
  q[5] = test::uniform(rng, -M_PI, M_PI);
  for (int i = 6; i < n; ++i) q[i] = test::uniform(rng, -1.2, 1.2);
  return q;
}

VectorQ random_qd(std::mt19937_64& rng, int n) {
  VectorQ v(n);
  for (int i = 0; i < n; ++i) v[i] = test::uniform(rng, -1.0, 1.0);
  return v;
}

// Independent description of the same bodies, written out here: pose of each part.
struct PartPose {
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation;
};

int part_count(const Fixture& f) { return 2 + f.params.arm.dof; }  // body, links, payload

PartPose part_pose(const Fixture& f, const VectorQ& q, int part) {
  const Eigen::Matrix3d r = rotation_from_euler(q[3], q[4], q[5]);
  const Eigen::Vector3d p = q.head<3>();
  if (part == 0) return {p, r};
  const int n = f.params.arm.dof;
  Eigen::Vector3d joint = Eigen::Vector3d::Zero();
  double phi = 0.0;
  for (int j = 0; j < n; ++j) {
    const double l = f.params.arm.link_length_m[static_cast<std::size_t>(j)];
    phi += q[6 + j];
    const Eigen::Vector3d dir(-std::sin(phi), 0.0, -std::cos(phi));
    if (part == 1 + j) return {p + r * (joint + 0.5 * l * dir), r * rot_y(phi)};
    joint += l * dir;
  }
  return {p + r * (joint + rot_y(phi) * f.payload.com_in_ee_m), r * rot_y(phi)};
}

double part_mass(const Fixture& f, int part) {
  if (part == 0) return f.params.body_mass_kg;
  if (part <= f.params.arm.dof)
    return f.params.arm.link_mass_kg[static_cast<std::size_t>(part - 1)];
  return f.payload.mass_kg;
}

Eigen::Matrix3d part_inertia(const Fixture& f, int part) {  // in the part's frame
  if (part == 0) return f.params.body_inertia_kgm2.asDiagonal();
  if (part <= f.params.arm.dof) return Eigen::Matrix3d::Zero();
  return f.payload.inertia_kgm2;
}

// Kinetic energy by central differences of the part poses along qd.
double kinetic_energy(const Fixture& f, const VectorQ& q, const VectorQ& qd) {
  const double h = 1e-6;
  double t = 0.0;
  for (int b = 0; b < part_count(f); ++b) {
    const PartPose plus = part_pose(f, q + h * qd, b);
    const PartPose minus = part_pose(f, q - h * qd, b);
    const PartPose mid = part_pose(f, q, b);
    const Eigen::Vector3d v = (plus.position - minus.position) / (2 * h);
    const Eigen::Matrix3d r_dot = (plus.rotation - minus.rotation) / (2 * h);
    const Eigen::Vector3d w = vee(r_dot * mid.rotation.transpose());
    const Eigen::Matrix3d i_w = mid.rotation * part_inertia(f, b) * mid.rotation.transpose();
    t += 0.5 * part_mass(f, b) * v.squaredNorm() + 0.5 * w.dot(i_w * w);
  }
  return t;
}

double potential_energy(const Fixture& f, const VectorQ& q) {
  double v = 0.0;
  for (int b = 0; b < part_count(f); ++b)
    v += part_mass(f, b) * f.params.gravity_mps2 * part_pose(f, q, b).position.z();
  return v;
}

MatrixQ inertia(const DynamicsModel& m, const VectorQ& q) {
  DynamicsTerms t;
  m.compute(q, VectorQ::Zero(q.size()), t);
  return t.D;
}

class AgentDynamicsStructure : public ::testing::TestWithParam<int> {};

TEST_P(AgentDynamicsStructure, InertiaIsSymmetricPositiveDefinite) {
  const Fixture f(GetParam());
  const DynamicsModel model(f.params, f.payload);
  std::mt19937_64 rng(11);
  for (int c = 0; c < test::property_cases(200); ++c) {
    const VectorQ q = random_q(rng, model.dof());
    const MatrixQ d = inertia(model, q);
    ASSERT_LT((d - d.transpose()).norm(), 1e-12 * d.norm());
    const Eigen::MatrixXd dense = d;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(dense);
    ASSERT_GT(eig.eigenvalues().minCoeff(), 0.0) << "case " << c;
  }
}

TEST_P(AgentDynamicsStructure, InertiaMatchesKineticEnergyFromFirstPrinciples) {
  const Fixture f(GetParam());
  const DynamicsModel model(f.params, f.payload);
  std::mt19937_64 rng(12);
  for (int c = 0; c < test::property_cases(200); ++c) {
    const VectorQ q = random_q(rng, model.dof());
    const VectorQ qd = random_qd(rng, model.dof());
    const double t_model = 0.5 * qd.dot(inertia(model, q) * qd);
    // Central differences with h = 1e-6: truncation ~1e-12, round-off ~1e-10 of |v|.
    ASSERT_NEAR(t_model, kinetic_energy(f, q, qd), 1e-8 * (1.0 + t_model)) << "case " << c;
  }
}

TEST_P(AgentDynamicsStructure, CoriolisVectorIsTheEulerLagrangeOne) {
  // C q' must equal D' q' - 1/2 d/dq (q'^T D q'), both right-hand terms taken by central
  // differences of D (h = 1e-5: truncation ~1e-10, round-off ~1e-11; bound 1e-7).
  const Fixture f(GetParam());
  const DynamicsModel model(f.params, f.payload);
  std::mt19937_64 rng(13);
  const double h = 1e-5;
  for (int c = 0; c < test::property_cases(100); ++c) {
    const int n = model.dof();
    const VectorQ q = random_q(rng, n);
    const VectorQ qd = random_qd(rng, n);
    DynamicsTerms t;
    model.compute(q, qd, t);
    const MatrixQ d_dot = (inertia(model, q + h * qd) - inertia(model, q - h * qd)) / (2 * h);
    VectorQ grad(n);
    for (int k = 0; k < n; ++k) {
      VectorQ e = VectorQ::Zero(n);
      e[k] = h;
      grad[k] = 0.5 * qd.dot((inertia(model, q + e) - inertia(model, q - e)) * qd) / (2 * h);
    }
    const VectorQ expected = d_dot * qd - grad;
    ASSERT_LT((t.C * qd - expected).norm(), 1e-7) << "case " << c;
    // And the structural property: D' - 2C is skew-symmetric.
    const MatrixQ skew_part = d_dot - 2.0 * t.C;
    ASSERT_LT((skew_part + skew_part.transpose()).norm(), 1e-7) << "case " << c;
  }
}

TEST_P(AgentDynamicsStructure, GravityIsTheGradientOfThePotential) {
  const Fixture f(GetParam());
  const DynamicsModel model(f.params, f.payload);
  std::mt19937_64 rng(14);
  const double h = 1e-6;
  for (int c = 0; c < test::property_cases(100); ++c) {
    const int n = model.dof();
    const VectorQ q = random_q(rng, n);
    DynamicsTerms t;
    model.compute(q, VectorQ::Zero(n), t);
    for (int k = 0; k < n; ++k) {
      VectorQ e = VectorQ::Zero(n);
      e[k] = h;
      const double fd = (potential_energy(f, q + e) - potential_energy(f, q - e)) / (2 * h);
      ASSERT_NEAR(t.G[k], fd, 1e-7) << "case " << c << " coordinate " << k;
    }
  }
}

TEST_P(AgentDynamicsStructure, PayloadShareThroughTheGraspMatrixAgrees) {
  // (3), (5), (8): c_i J^T E^-1 H_o E^-T J equals the payload share built part-wise.
  const Fixture f(GetParam());
  const DynamicsModel model(f.params, f.payload);
  std::mt19937_64 rng(15);
  for (int c = 0; c < test::property_cases(100); ++c) {
    const VectorQ q = random_q(rng, model.dof());
    DynamicsTerms t;
    model.compute(q, VectorQ::Zero(model.dof()), t);
    ASSERT_LT((model.payload_share_via_grasp_matrix(q) - t.D_payload).norm(), 1e-12)
        << "case " << c;
  }
}

INSTANTIATE_TEST_SUITE_P(ArmDof, AgentDynamicsStructure, ::testing::Values(1, 2, 3));

TEST(AgentDynamics, HoverStaticsCarryTheManipulatorAndThePayloadShare) {
  Fixture f(1);
  f.payload.com_in_ee_m = Eigen::Vector3d(0.6, 0.0, 0.0);  // share at the payload centre
  const DynamicsModel model(f.params, f.payload);
  VectorQ q = VectorQ::Zero(7);
  q[2] = 1.0;
  q[6] = 0.3;  // arm dipped 0.3 rad
  DynamicsTerms t;
  model.compute(q, VectorQ::Zero(7), t);
  const double g = f.params.gravity_mps2;
  const double weight_n = (f.params.total_mass_kg() + f.payload.mass_kg) * g;
  EXPECT_NEAR(t.G[0], 0.0, 1e-12);
  EXPECT_NEAR(t.G[1], 0.0, 1e-12);
  EXPECT_NEAR(t.G[2], weight_n, 1e-12);
  // Joint at q from hanging: link centre z = -L/2 cos q, share centre (rho along the
  // end-effector x axis) z = -L cos q - rho sin q, so
  // dV/dq = g (m_1 L/2 sin q + c m_o (L sin q - rho cos q)).
  const double l = f.params.arm.link_length_m[0], m1 = f.params.arm.link_mass_kg[0];
  const double rho = f.payload.com_in_ee_m.x();
  const double qj = 0.3;
  EXPECT_NEAR(
      t.G[6],
      g * (m1 * l / 2 * std::sin(qj) + f.payload.mass_kg * (l * std::sin(qj) - rho * std::cos(qj))),
      1e-12);
  // Body pitch row carries the same moment (the arm hangs from the body centre).
  EXPECT_NEAR(t.G[4], t.G[6], 1e-12);
}

TEST(AgentDynamics, JointArmatureAddsToTheJointDiagonalOnly) {
  Fixture f(2);
  const DynamicsModel plain(f.params, f.payload);
  f.params.arm.joint_armature_kgm2 = 1e-4;
  const DynamicsModel with(f.params, f.payload);
  std::mt19937_64 rng(16);
  const VectorQ q = random_q(rng, 8);
  MatrixQ diff = inertia(with, q) - inertia(plain, q);
  // One rounding of a diagonal entry of order 0.1 (ulp ~1.4e-17) separates them.
  EXPECT_NEAR(diff(6, 6), 1e-4, 1e-15);
  EXPECT_NEAR(diff(7, 7), 1e-4, 1e-15);
  diff(6, 6) = diff(7, 7) = 0.0;
  EXPECT_EQ(diff.norm(), 0.0);
}

TEST(AgentDynamics, GraspMatrixMapsEndEffectorWrenchToPayloadCentre) {
  const Eigen::Vector3d r(0.5, 0.0, 0.0);  // end effector 0.5 m along x from the centre
  const Eigen::Matrix<double, 6, 1> lambda =
      (Eigen::Matrix<double, 6, 1>() << 0, 0, 1, 0, 0, 0).finished();
  const Eigen::Matrix<double, 6, 1> w = grasp_matrix(r) * lambda;
  // 1 N up at +x gives -0.5 N m about y at the centre.
  EXPECT_NEAR(w[2], 1.0, 1e-15);
  EXPECT_NEAR(w[4], -0.5, 1e-15);
}

}  // namespace
}  // namespace coflow::agent
