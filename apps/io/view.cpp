// The default camera of the renders (see io/render.hpp): pure geometry, no VTK.
#include "io/render.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace io {

View default_view(const std::vector<Eigen::Vector3d>& points, const std::optional<Eigen::Vector3d>& direction,
                  const std::optional<Eigen::Vector3d>& up) {
  // Principal axes, largest first (identity for fewer than two points).
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  if (points.size() >= 2) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& p : points) centre += p;
    centre /= static_cast<double>(points.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const auto& p : points) covariance += (p - centre) * (p - centre).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    if (solver.info() == Eigen::Success) axes = solver.eigenvectors().rowwise().reverse();
  }
  const Eigen::Vector3d y_axis = Eigen::Vector3d::UnitY(), z_axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d u;
  if (up) {
    u = up->normalized();
  } else {
    // Of the two largest axes, the one nearer +Y, pointing that way.
    u = std::abs(axes.col(0).dot(y_axis)) >= std::abs(axes.col(1).dot(y_axis)) ? axes.col(0) : axes.col(1);
    if (u.dot(y_axis) < 0) u = -u;
  }
  Eigen::Vector3d d;
  if (direction) {
    d = direction->normalized();
  } else {
    // Towards the widest side: the smallest axis orthogonal to up, from +Z's side.
    Eigen::Vector3d front = axes.col(2) - axes.col(2).dot(u) * u;
    if (front.norm() < 1e-6) front = axes.col(1) - axes.col(1).dot(u) * u;
    front.normalize();
    if (front.dot(z_axis) < 0) front = -front;
    const Eigen::Vector3d side = u.cross(front);
    constexpr double pi = 3.14159265358979323846;
    const double turn = 30 * pi / 180, lift = 20 * pi / 180;
    const Eigen::Vector3d camera =
        std::cos(lift) * (std::cos(turn) * front + std::sin(turn) * side) + std::sin(lift) * u;
    d = -camera;
  }
  // An up along the view direction cannot orient the image: take the
  // principal axis most across the view instead.
  if (std::abs(u.dot(d)) > 0.99) {
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(axes.col(k).dot(d)) < std::abs(axes.col(best).dot(d))) best = k;
    u = axes.col(best);
  }
  u = (u - u.dot(d) * d).normalized();
  return {d, u};
}

View matched_view(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& partner,
                  const View& view) {
  if (points.size() != partner.size()) {
    throw std::invalid_argument("matched_view: " + std::to_string(points.size()) + " points but " +
                                std::to_string(partner.size()) + " partners (need one each)");
  }
  if (points.size() < 3) return view;
  Eigen::Vector3d c = Eigen::Vector3d::Zero(), c_partner = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    c += points[i];
    c_partner += partner[i];
  }
  c /= static_cast<double>(points.size());
  c_partner /= static_cast<double>(points.size());
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) h += (partner[i] - c_partner) * (points[i] - c).transpose();
  if (!h.allFinite() || !(h.norm() > 0)) return view;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // A rotation, never a reflection: a mirrored camera would show B from inside.
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d rotation = svd.matrixV() * fix * svd.matrixU().transpose();
  const Eigen::Vector3d d = (rotation * view.direction).normalized();
  const Eigen::Vector3d u = rotation * view.up;
  return {d, (u - u.dot(d) * d).normalized()};
}

std::array<float, 3> quality_color(double scaled_jacobian) {
  if (!(scaled_jacobian > 0)) return {0.85f, 0.05f, 0.05f};
  // 0 -> orange, 0.5 -> yellow, 1 -> green.
  const float t = static_cast<float>(std::min(scaled_jacobian, 1.0));
  if (t < 0.5f) return {1.0f, 0.45f + 1.1f * t, 0.1f};
  return {1.0f - 1.6f * (t - 0.5f), 1.0f - 0.3f * (t - 0.5f), 0.1f + 0.2f * (t - 0.5f)};
}

}  // namespace io
