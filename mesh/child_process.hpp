#pragma once
// Running a mesh computation that may crash or never finish (experimental or input-sensitive CGAL
// routines) apart from the program, in a child process with a time limit.

#include "cagebench/geometry/types.hpp"

#include <functional>
#include <optional>

namespace cagebench {

// Runs `compute` in a child process and returns its mesh, or nothing when it gives none, throws,
// crashes or runs longer than `timeout_seconds` (then it is killed). The child sends the mesh back
// through a pipe (counts, then raw coordinates and indices). When no child can be started,
// `compute` runs in this process.
std::optional<SurfaceMesh> compute_in_child_process(
    const std::function<std::optional<SurfaceMesh>()>& compute, int timeout_seconds);

}  // namespace cagebench
