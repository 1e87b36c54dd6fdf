#pragma once
// The stages a suite runs on one scene, and what they hand on to each other.

#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/bench/suite.hpp"
#include "cagebench/certificate/caging_loops.hpp"
#include "cagebench/features/analysis.hpp"
#include "cagebench/features/handles.hpp"
#include "cagebench/render/render.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/robots/urdf_gripper.hpp"

#include <optional>
#include <string>
#include <vector>

namespace cagebench::cli {

// A feature of the features stage: the index-th neck or double fork of its analysis.
struct FeatureIndex {
  FeatureKind kind = FeatureKind::kNeck;
  std::size_t index = 0;
};

// What the stages of one scene hand on. Built by make_pipeline_state, filled stage by stage.
struct PipelineState {
  Scene scene;
  SurfaceMesh mesh;                           // the scene's object in metres
  IntakeReport intake;                        // how its file came in (scene_object)
  std::string out_dir;                        // the suite's result folder
  std::optional<FeatureAnalysis> features;    // "features"
  std::optional<HandleAnalysis> handles;      // "features", when the scene finds handles
  std::vector<FeatureLoop> loops;             // "loops": necks first, then forks
  std::vector<FeatureIndex> feature_of_loop;  // the feature of each loop
  const Suite* suite = nullptr;               // the suite's stage options (defaults when null)
  std::optional<GripperModel> gripper;        // "synthesis": the scene's gripper model
  std::vector<LinkMesh> gripper_visuals;      // "synthesis": its visual meshes (URDF only)
  // "synthesis": the run the escape trials and the image use (the first method's first seed
  // that caged, else its first seed).
  std::optional<SceneSynthesis> synthesis;
};

// Reads the scene's object (scene_object: throws IntakeRefused when the intake refuses its file,
// InputError when the object is not a solid surface). `suite` (may be null) gives the stage
// options.
PipelineState make_pipeline_state(const Scene& scene, const std::string& out_dir,
                                  const Suite* suite = nullptr);

// The stages by name: features, loops, images (and those other modules register).
std::map<std::string, StageFunction> pipeline_stages();

// Draws a synthesis into `scene`: the grippers in their final configuration (the certified
// cage, else the last attempt that reached the verifier), the caging loop read off them (gaps
// dashed), the feature caged (a handle: its h and surface loop, add_handle); fills the caption's
// verdict, theorem, d, epsilon, diam_S and gap from that configuration's certificate (a handle
// certificate: no d, no diam_S). Returns false (drawing nothing) when no attempt
// reached the verifier. The grippers are drawn with `visuals` (load_gripper_visuals) when given,
// else as their link boxes.
bool draw_synthesis(render::RenderScene& scene, render::ResultCaption& caption,
                    const GripperModel& model, const SceneSynthesis& synthesis,
                    const std::vector<LinkMesh>& visuals = {});

// Median of the values (the lower middle for an even count); 0 for none.
double median(std::vector<double> values);

}  // namespace cagebench::cli
