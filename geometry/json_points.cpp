#include "cagebench/geometry/json_points.hpp"

namespace cagebench {

namespace {

// `count` numbers in [-1e6, 1e6] ("expected COUNT numbers"; an element names itself).
std::vector<double> bounded_numbers(const JsonField& field, std::size_t count) {
  if (!field.is_array() || field.require_array() != count)
    field.fail("expected " + std::to_string(count) + " numbers");
  const NumberRange coordinate = closed_range(-kLargestLength, kLargestLength);
  std::vector<double> v;
  for (std::size_t i = 0; i < count; ++i) v.push_back(field.element(i).number_in(coordinate));
  return v;
}

}  // namespace

Vec3 read_vec3(const JsonField& field) {
  const std::vector<double> v = bounded_numbers(field, 3);
  return {v[0], v[1], v[2]};
}

Polyline read_polyline(const JsonField& field, std::size_t min_points) {
  const std::size_t n = field.require_array();
  if (n < min_points) field.fail("expected at least " + std::to_string(min_points) + " points");
  Polyline points;
  for (std::size_t i = 0; i < n; ++i) points.push_back(read_vec3(field.element(i)));
  return points;
}

Eigen::Matrix3d read_rotation_rows(const JsonField& field) {
  if (!field.is_array() || field.require_array() != 3) field.fail("expected 3 rows");
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) r.row(i) = read_vec3(field.element(i)).transpose();
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0)
    field.fail("expected a rotation matrix");
  return r;
}

Eigen::Quaterniond read_quaternion(const JsonField& field) {
  const std::vector<double> q = bounded_numbers(field, 4);
  const Eigen::Quaterniond quaternion(q[0], q[1], q[2], q[3]);
  if (!(quaternion.norm() > 1e-9)) field.fail("expected a non-zero quaternion");
  return quaternion.normalized();
}

}  // namespace cagebench
