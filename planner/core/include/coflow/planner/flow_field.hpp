#pragma once
// Direction field of the streamline harmonic potential flow (paper eqs. 12-21), with
// the readings of paper-notes.md:
//  - goal term: unit vector towards the goal (erratum 2);
//  - obstacle term: the doublet of f_cyn = r^2/z with the corrected x-term (erratum 1),
//    oriented by the stream direction AT THE OBSTACLE (the goal direction seen from its
//    centre), so that each obstacle term is a fixed harmonic field and the sum is a
//    gradient field: no closed orbits (turning the doublet with the robot breaks that).
//
// Two obstacle models (ObstacleModel):
//  - kPaperDoublet: F = unit attraction + sum_k doublet_k (the paper's superposition).
//    Its circle is a streamline only for a uniform stream; the unit attraction converges
//    on the goal, and with the goal a few radii behind an obstacle streamlines enter it
//    (tests show it). Kept for the oracles and for comparison.
//  - kCircleTheorem (default): the exact form of that doublet. Milne-Thomson's circle
//    theorem for the goal sink -ln(z - z_f) outside |z - c| = r adds a source at c and a
//    sink at the inverse point c + r^2 / conj(z_f - c); far from the goal this pair IS
//    the doublet above (strength r^2 / |z_f - c|, direction e^{j alpha}), and near it the
//    inflated circle stays an exact streamline. F = |z - z_f| * H(z) with H the harmonic
//    velocity: the factor |z - z_f| (positive) turns the sink into the unit attraction
//    without changing streamlines or their curvature, and makes the last approach to the
//    goal radial (the obstacle terms vanish linearly in |z - z_f|).
// Speed (activation, cap, arrival) is applied by Planner: scaling a field by a positive
// scalar changes neither its streamlines nor their curvature.
// Fixed capacity, no allocation; evaluation is O(number of obstacles).

#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace coflow::planner {

inline constexpr std::size_t kMaxObstacles = 128;

enum class ObstacleModel { kCircleTheorem, kPaperDoublet };

struct KnownObstacle {
  int id{-1};
  Eigen::Vector2d center_m{0.0, 0.0};    // [m; world xy]
  double radius_m{0.0};                  // [m] inflated radius (scenario::inflated_radius_m)
  Eigen::Vector2d stream_dir{1.0, 0.0};  // unit; e^{j alpha}: goal direction at the centre
  Eigen::Vector2d image_m{0.0, 0.0};     // [m] image sink, relative to the centre
  // Moving obstacles (docs/planner.md, "Moving obstacles"): the centre is
  // origin_m + velocity_mps (t - origin_t_s) at the field's time; 0 for a static one.
  Eigen::Vector2d velocity_mps{0.0, 0.0};  // [m/s; world xy]
  Eigen::Vector2d origin_m{0.0, 0.0};      // [m] centre at origin_t_s
  double origin_t_s{0.0};                  // [s] planner time of origin_m
  double margin_m{0.0};  // [m] of radius_m, the planner's own margin for motion (0: static)
};

// Field value and its Jacobian dF/dx at one point.
struct FieldSample {
  Eigen::Vector2d direction{0.0, 0.0};  // F (dimensionless; |F| = 1 far from obstacles)
  Eigen::Matrix2d jacobian{Eigen::Matrix2d::Zero()};  // [1/m] dF/dx
};

// Curvature of the streamline through a point, eq. (21) with a = J F:
// kappa = (F x J F) / |F|^3 [1/m], signed (positive: turning left). 0 where F = 0.
double streamline_curvature(const FieldSample& s);

class FlowField {
 public:
  FlowField() = default;
  // goal_fade_radius_m: kPaperDoublet only, doublets fade out inside this disc round
  // the goal (kept clear of every inflated obstacle) so that the last approach is radial.
  explicit FlowField(const Eigen::Vector2d& goal_m,
                     ObstacleModel model = ObstacleModel::kCircleTheorem,
                     double goal_fade_radius_m = 0.5);

  // Adds an obstacle (inflated radius); false when full or the id is already known.
  bool add(int id, const Eigen::Vector2d& center_m, double inflated_radius_m);
  // A moving obstacle: centre center_m at the field's time time_s(), constant velocity.
  // margin_m: how much of inflated_radius_m is the planner's margin for the motion.
  bool add_moving(int id, const Eigen::Vector2d& center_m, double inflated_radius_m,
                  const Eigen::Vector2d& velocity_mps, double margin_m);
  // Moves every moving obstacle to its centre at t_s (images, stream directions and the
  // fade radius follow). Nothing changes while every known obstacle is static.
  void set_time(double t_s);
  double time_s() const { return t_s_; }
  bool any_moving() const { return moving_ > 0; }
  // The carrier velocity u(p) [m/s]: each obstacle's velocity on its inflated circle,
  // blended out to 0 band_radii inflated radii beyond it (weights 1 - h_g), shared by
  // w_k / d_k^2 where the bands of several overlap (exactly u_k on circle k, static ones
  // 0). The planner flies s F/|F| + u(p), so relative to an obstacle it follows F, whose
  // circle is a streamline. Zero while none moves.
  Eigen::Vector2d carrier_velocity(const Eigen::Vector2d& p_m) const;
  // Width of the carrier's band, in inflated radii of each moving obstacle (> 0).
  void set_carrier_band_radii(double radii) { band_radii_ = radii; }
  bool contains(int id) const;
  std::size_t size() const { return count_; }
  const KnownObstacle& obstacle(std::size_t i) const { return obstacles_[i]; }
  const Eigen::Vector2d& goal_m() const { return goal_m_; }
  ObstacleModel model() const { return model_; }
  // Radius of the disc round the goal in which doublets fade out [m] (kPaperDoublet);
  // also where streamline roll-outs stop.
  double fade_radius_m() const { return fade_radius_m_; }

  // F and J at p. p must not be the goal or an obstacle centre (returns zeros there).
  FieldSample evaluate(const Eigen::Vector2d& p_m) const;
  // F only (cheaper: no Jacobian).
  Eigen::Vector2d direction(const Eigen::Vector2d& p_m) const;
  // A potential that increases along every streamline (for tests): kPaperDoublet: phi
  // with F = grad phi (outside the fade disc); kCircleTheorem: Re w with F = |z - z_f| grad.
  double potential(const Eigen::Vector2d& p_m) const;

  // Signed distance from p to the nearest inflated surface [m] (+inf without obstacles),
  // and which obstacle that is (index, -1 when none).
  double clearance_m(const Eigen::Vector2d& p_m, int* nearest_index = nullptr) const;
  // The same to the circles without the planner's motion margins (the sensed inflated
  // radii): what the flown path must clear.
  double sensed_clearance_m(const Eigen::Vector2d& p_m) const;

 private:
  void update_fade_radius();
  void place(KnownObstacle& o, const Eigen::Vector2d& center_m) const;
  // Fade factor of the obstacle terms near the goal and its derivative in dist (in .x()).
  void fade(double dist, double& sigma, Eigen::Vector2d& dsigma_ddist) const;

  Eigen::Vector2d goal_m_{0.0, 0.0};
  ObstacleModel model_{ObstacleModel::kCircleTheorem};
  double fade_radius_limit_m_{0.5};
  double fade_radius_m_{0.5};
  std::array<KnownObstacle, kMaxObstacles> obstacles_{};
  std::size_t count_{0};
  std::size_t moving_{0};
  double t_s_{0.0};
  double band_radii_{1.0};
};

}  // namespace coflow::planner
