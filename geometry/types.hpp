#pragma once
// The plain values that flow between the modules. Units are metres everywhere.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace cagebench {

using Vec3 = Eigen::Vector3d;

// A triangle surface mesh: vertex positions and faces as vertex index triples, counter-clockwise
// seen from outside for a closed, outward-oriented surface.
struct SurfaceMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
};

// An open, ordered point sequence.
using Polyline = std::vector<Vec3>;

// An axis-aligned box.
struct Box {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  Vec3 size() const { return max - min; }
  Vec3 center() const { return 0.5 * (min + max); }
  double diagonal() const { return size().norm(); }
};

// A closed caging loop made of tool curves and the virtual gap segments between them. The loop
// runs tools[0], gap, tools[1], gap, ..., tools[n-1], gap back to tools[0].front(). A gap is the
// segment from tools[i].back() to tools[(i+1) % n].front(); for a plain loop every gap has length
// zero (each tool ends where the next begins), so the loop is one closed polyline.
struct Loop {
  std::vector<Polyline> tools;
};

// A neck N_{epsilon,d}(path) (Definition 14): a path inside the object whose two end points are
// at least d from the surface, and every point of which is at least epsilon from the surface.
struct Neck {
  Polyline path;           // from path.front() to path.back(), inside the object
  double d = 0;            // min(distance to surface of the two end points)
  double epsilon = 0;      // min distance to surface along the path
  double persistence = 0;  // birth level minus merge level of the younger component
};

// A double fork (Definition 12): paths p (u -> v) and p_prime (u' -> v') that meet, with
// dist(p, {u', v'}) > d and dist(p_prime, {u, v}) > d.
struct DoubleFork {
  Polyline p;
  Polyline p_prime;
  double d = 0;
  double epsilon = 0;         // min distance to surface along p and p_prime
  std::vector<Vec3> central;  // skeleton vertices shared by p and p_prime
};

// The kinds of feature a loop cages.
enum class FeatureKind { kNeck, kDoubleFork };

}  // namespace cagebench
