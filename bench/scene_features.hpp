#pragma once
// The feature detection a scene asks for ("features" in its file), in one place for the suite
// and for every command given a scene.

#include "cagebench/bench/scene.hpp"
#include "cagebench/features/analysis.hpp"

namespace cagebench {

// Detection options from a scene's "features": its necks / forks switches; "d" as the smallest
// neck d (NeckOptions::min_d); "cell_size" as the neck detector's tetrahedron size
// (NeckOptions::tet.cell_size, named "FILE: features.cell_size" in messages). What the scene
// leaves unset keeps the detector's default.
FeatureOptions scene_feature_options(const Scene& scene);

}  // namespace cagebench
