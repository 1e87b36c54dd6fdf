#include "cagebench/bench/scene_features.hpp"

namespace cagebench {

FeatureOptions scene_feature_options(const Scene& scene) {
  FeatureOptions options;
  options.necks = scene.features.necks;
  options.forks = scene.features.forks;
  if (scene.features.d) options.neck.min_d = *scene.features.d;
  if (scene.features.cell_size) {
    options.neck.tet.cell_size = *scene.features.cell_size;
    options.neck.tet.cell_size_name =
        (scene.file.empty() ? scene.name : scene.file) + ": features.cell_size";
  }
  return options;
}

}  // namespace cagebench
