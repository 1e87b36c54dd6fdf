#include "cagebench/features/distance_field.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

namespace cagebench {

std::vector<double> distance_field(const TetMesh& mesh, const SurfaceQueries& surface) {
  const std::size_t n = mesh.vertices.size();
  std::vector<double> result(n, 0.0);
  // Fixed chunks (simple_partitioner), each in index order with the previous vertex's nearest
  // triangle as the hint: the mesher numbers vertices cell by cell, so consecutive vertices are
  // usually close. The hints change only the work, and the chunks do not depend on the threads.
  constexpr std::size_t kChunk = 512;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, kChunk),
      [&](const tbb::blocked_range<std::size_t>& range) {
        int hint = -1;
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          if (i < mesh.on_boundary.size() && mesh.on_boundary[i]) continue;
          const SurfaceQueries::Nearest nearest = surface.nearest(mesh.vertices[i], hint);
          result[i] = nearest.distance;
          hint = nearest.triangle;
        }
      },
      tbb::simple_partitioner());
  return result;
}

}  // namespace cagebench
