#pragma once
// Reading points, point lists and rotations from JSON fields (base/json_read.hpp), with the same
// "FILE: FIELD: expected ..." errors. Every coordinate and component is a number in [-1e6, 1e6]
// ("path[1][2]: expected a number in [-1e6, 1e6], got 1e+300").

#include "cagebench/base/json_read.hpp"
#include "cagebench/geometry/types.hpp"

namespace cagebench {

// [x, y, z]: "expected 3 numbers".
Vec3 read_vec3(const JsonField& field);

// [[x, y, z], ...]; at least `min_points` points ("expected at least N points").
Polyline read_polyline(const JsonField& field, std::size_t min_points = 0);

// Three rows of three numbers forming a rotation (orthonormal within 1e-6, determinant +1):
// "expected 3 rows", "expected a rotation matrix".
Eigen::Matrix3d read_rotation_rows(const JsonField& field);

// [w, x, y, z], not zero; returned normalised ("expected a non-zero quaternion").
Eigen::Quaterniond read_quaternion(const JsonField& field);

}  // namespace cagebench
