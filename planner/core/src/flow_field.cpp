#include "coflow/planner/flow_field.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "coflow/planner/activation.hpp"

namespace coflow::planner {

namespace {
using cd = std::complex<double>;

// 1/z without the library's inf/nan-careful complex division (z != 0 is checked by callers).
// [m] below this clearance the carrier's shares treat p as on the circle (no 1/0).
constexpr double kCarrierFloorM = 1e-6;

inline cd inverse(const cd& z) {
  const double n = std::norm(z);
  return cd(z.real() / n, -z.imag() / n);
}
}  // namespace

double streamline_curvature(const FieldSample& s) {
  const Eigen::Vector2d& f = s.direction;
  const double n2 = f.squaredNorm();
  if (!(n2 > 0.0)) return 0.0;
  const Eigen::Vector2d a = s.jacobian * f;
  return (f.x() * a.y() - f.y() * a.x()) / (n2 * std::sqrt(n2));
}

FlowField::FlowField(const Eigen::Vector2d& goal_m, ObstacleModel model, double goal_fade_radius_m)
    : goal_m_(goal_m),
      model_(model),
      fade_radius_limit_m_(goal_fade_radius_m),
      fade_radius_m_(goal_fade_radius_m) {}

bool FlowField::contains(int id) const {
  for (std::size_t i = 0; i < count_; ++i)
    if (obstacles_[i].id == id) return true;
  return false;
}

bool FlowField::add(int id, const Eigen::Vector2d& center_m, double inflated_radius_m) {
  if (count_ >= kMaxObstacles || contains(id)) return false;
  KnownObstacle& o = obstacles_[count_];
  o.id = id;
  o.radius_m = inflated_radius_m;
  place(o, center_m);
  ++count_;
  update_fade_radius();
  return true;
}

void FlowField::place(KnownObstacle& o, const Eigen::Vector2d& center_m) const {
  o.center_m = center_m;
  const Eigen::Vector2d to_goal = goal_m_ - center_m;
  const double n = to_goal.norm();
  o.stream_dir = n > 0.0 ? Eigen::Vector2d(to_goal / n) : Eigen::Vector2d(1.0, 0.0);
  // Inverse point of the goal in the circle: r^2 / conj(z_f - c).
  o.image_m = n > 0.0 ? Eigen::Vector2d(o.radius_m * o.radius_m * to_goal / (n * n))
                      : Eigen::Vector2d::Zero();
}

bool FlowField::add_moving(int id, const Eigen::Vector2d& center_m, double inflated_radius_m,
                           const Eigen::Vector2d& velocity_mps, double margin_m) {
  if (!velocity_mps.allFinite()) return false;
  if (!add(id, center_m, inflated_radius_m)) return false;
  if (velocity_mps.isZero(0.0)) return true;  // a static one: the static field, exactly
  KnownObstacle& o = obstacles_[count_ - 1];
  o.velocity_mps = velocity_mps;
  o.origin_m = center_m;
  o.origin_t_s = t_s_;
  o.margin_m = margin_m;
  ++moving_;
  return true;
}

void FlowField::set_time(double t_s) {
  t_s_ = t_s;
  if (moving_ == 0) return;
  for (std::size_t i = 0; i < count_; ++i) {
    KnownObstacle& o = obstacles_[i];
    if (o.velocity_mps.isZero(0.0)) continue;
    place(o, o.origin_m + (t_s - o.origin_t_s) * o.velocity_mps);
  }
  update_fade_radius();
}

Eigen::Vector2d FlowField::carrier_velocity(const Eigen::Vector2d& p_m) const {
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  if (moving_ == 0) return u;
  // Each obstacle whose band holds p brings its velocity with weight w_k = 1 - h_g(x_k)
  // (1 on the circle, 0 at the band's end, zero slope at both), shared among them in
  // proportion to a_k = w_k / d_k^2 (d_k: clearance to the circle): on circle k its share
  // is 1 and every other's 0, so u = u_k there exactly even where bands overlap (and
  // 1 - share_k = O(d_k^2) near it); with one band it is w_k u_k, as before.
  double shares = 0.0;
  for (std::size_t i = 0; i < count_; ++i) {
    const KnownObstacle& o = obstacles_[i];
    const double band = band_radii_ * o.radius_m;
    const double d = (p_m - o.center_m).norm() - o.radius_m;
    const double x = d / band;
    if (x >= 1.0) continue;
    const double w = 1.0 - h_g(std::max(x, 0.0));
    const double a = w / (std::max(d, kCarrierFloorM) * std::max(d, kCarrierFloorM));
    shares += a;
    u += (a * w) * o.velocity_mps;
  }
  return shares > 0.0 ? Eigen::Vector2d(u / shares) : u;
}

void FlowField::update_fade_radius() {
  double r = fade_radius_limit_m_;
  for (std::size_t i = 0; i < count_; ++i) {
    const double gap = (goal_m_ - obstacles_[i].center_m).norm() - obstacles_[i].radius_m;
    r = std::min(r, 0.5 * gap);
  }
  fade_radius_m_ = std::max(r, 1e-3);
}

namespace {
// Sum over obstacles of w'(z) and w''(z) of the obstacle terms (u - jv convention).
template <bool kWithSecond>
inline bool obstacle_terms(const std::array<KnownObstacle, kMaxObstacles>& obs, std::size_t count,
                           ObstacleModel model, const Eigen::Vector2d& p, cd& w1, cd& w2) {
  w1 = cd(0.0, 0.0);
  w2 = cd(0.0, 0.0);
  for (std::size_t i = 0; i < count; ++i) {
    const KnownObstacle& o = obs[i];
    const cd z(p.x() - o.center_m.x(), p.y() - o.center_m.y());
    if (std::norm(z) == 0.0) return false;
    const cd iz = inverse(z);
    if (model == ObstacleModel::kPaperDoublet) {
      // w = r^2 e^{j alpha} / z: w' = -r^2 e / z^2, w'' = 2 r^2 e / z^3.
      const cd k = (o.radius_m * o.radius_m) * cd(o.stream_dir.x(), o.stream_dir.y()) * iz * iz;
      w1 -= k;
      if (kWithSecond) w2 += 2.0 * k * iz;
    } else {
      // w = -ln(r^2/z - conj(z_f - c)) = ln z - ln(z - z_i) + const:
      // w' = 1/z - 1/(z - z_i), w'' = -1/z^2 + 1/(z - z_i)^2.
      const cd zi = z - cd(o.image_m.x(), o.image_m.y());
      if (std::norm(zi) == 0.0) return false;
      const cd izi = inverse(zi);
      w1 += iz - izi;
      if (kWithSecond) w2 += izi * izi - iz * iz;
    }
  }
  return true;
}

// Velocity (u, v) and Jacobian of an analytic u - jv = w'(z) with w'' = P + jQ.
inline Eigen::Vector2d velocity_of(const cd& w1) { return {w1.real(), -w1.imag()}; }
inline Eigen::Matrix2d jacobian_of(const cd& w2) {
  Eigen::Matrix2d j;
  j << w2.real(), -w2.imag(), -w2.imag(), -w2.real();
  return j;
}
}  // namespace

FieldSample FlowField::evaluate(const Eigen::Vector2d& p_m) const {
  FieldSample s;
  const Eigen::Vector2d d = p_m - goal_m_;
  const double dist = d.norm();
  if (!(dist > 0.0)) return s;
  const Eigen::Vector2d n = d / dist;
  cd w1;
  cd w2;
  if (!obstacle_terms<true>(obstacles_, count_, model_, p_m, w1, w2)) return s;
  const Eigen::Vector2d v_obs = velocity_of(w1);
  const Eigen::Matrix2d j_obs = jacobian_of(w2);
  // Unit attraction F_g = -n, J_g = -(I - n n^T) / dist.
  s.direction = -n;
  s.jacobian = -(Eigen::Matrix2d::Identity() - n * n.transpose()) / dist;
  // Obstacle part: sigma * scale * H_obs, with scale = dist (circle theorem: F = dist * H)
  // or 1 (paper doublet), and sigma the fade near the goal.
  const bool circle = model_ == ObstacleModel::kCircleTheorem;
  const double scale = circle ? dist : 1.0;
  const Eigen::Vector2d grad_scale = circle ? n : Eigen::Vector2d::Zero();
  double sigma = 1.0;
  Eigen::Vector2d grad_sigma = Eigen::Vector2d::Zero();
  fade(dist, sigma, grad_sigma);
  grad_sigma = grad_sigma.x() * n;
  s.direction += sigma * scale * v_obs;
  s.jacobian += sigma * (scale * j_obs + v_obs * grad_scale.transpose()) +
                scale * v_obs * grad_sigma.transpose();
  return s;
}

void FlowField::fade(double dist, double& sigma, Eigen::Vector2d& dsigma_ddist) const {
  // kPaperDoublet: h_g(d / R) on [0, R]. kCircleTheorem: its obstacle terms already vanish
  // at the goal; they fade on [R/2, R] and are zero inside R/2, so that the last part
  // of the approach is a straight line (a filtered path that ends on a curve would
  // sharpen into a cusp as it comes to rest).
  const double inner = model_ == ObstacleModel::kCircleTheorem ? 0.5 * fade_radius_m_ : 0.0;
  sigma = 1.0;
  dsigma_ddist = Eigen::Vector2d::Zero();
  if (dist >= fade_radius_m_) return;
  const double width = fade_radius_m_ - inner;
  const double x = (dist - inner) / width;
  sigma = h_g(x);
  dsigma_ddist.x() = h_g_derivative(x) / width;
}

Eigen::Vector2d FlowField::direction(const Eigen::Vector2d& p_m) const {
  const Eigen::Vector2d d = p_m - goal_m_;
  const double dist = d.norm();
  if (!(dist > 0.0)) return Eigen::Vector2d::Zero();
  cd w1;
  cd w2;
  if (!obstacle_terms<false>(obstacles_, count_, model_, p_m, w1, w2))
    return Eigen::Vector2d::Zero();
  const Eigen::Vector2d v_obs = velocity_of(w1);
  double sigma = 1.0;
  Eigen::Vector2d unused;
  fade(dist, sigma, unused);
  const double scale = model_ == ObstacleModel::kCircleTheorem ? dist : 1.0;
  return -d / dist + sigma * scale * v_obs;
}

double FlowField::potential(const Eigen::Vector2d& p_m) const {
  const double dist = (p_m - goal_m_).norm();
  double phi = model_ == ObstacleModel::kCircleTheorem ? -std::log(dist) : -dist;
  for (std::size_t i = 0; i < count_; ++i) {
    const KnownObstacle& o = obstacles_[i];
    const cd z(p_m.x() - o.center_m.x(), p_m.y() - o.center_m.y());
    if (model_ == ObstacleModel::kCircleTheorem) {
      const cd zi = z - cd(o.image_m.x(), o.image_m.y());
      phi += std::log(std::abs(z)) - std::log(std::abs(zi));
    } else {
      phi +=
          ((o.radius_m * o.radius_m) * cd(o.stream_dir.x(), o.stream_dir.y()) * inverse(z)).real();
    }
  }
  return phi;
}

double FlowField::sensed_clearance_m(const Eigen::Vector2d& p_m) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count_; ++i) {
    const KnownObstacle& o = obstacles_[i];
    best = std::min(best, (p_m - o.center_m).norm() - (o.radius_m - o.margin_m));
  }
  return best;
}

double FlowField::clearance_m(const Eigen::Vector2d& p_m, int* nearest_index) const {
  // Squared distances first; one square root for the nearest surface.
  double best = std::numeric_limits<double>::infinity();
  int best_i = -1;
  for (std::size_t i = 0; i < count_; ++i) {
    const double r = obstacles_[i].radius_m;
    const double d2 = (p_m - obstacles_[i].center_m).squaredNorm();
    const double reach = best + r;  // closer than `best` iff d < best + r
    if (best_i >= 0 && reach > 0.0 && d2 >= reach * reach) continue;
    const double c = std::sqrt(d2) - r;
    if (c < best) {
      best = c;
      best_i = static_cast<int>(i);
    }
  }
  if (nearest_index != nullptr) *nearest_index = best_i;
  return best;
}

}  // namespace coflow::planner
