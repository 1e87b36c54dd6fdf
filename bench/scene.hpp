#pragma once
// Scene and suite files (JSON, documented in scenes/README.md): which object, in which size and
// pose, handled by which grippers, searched for which features, with which seed; a suite lists
// scenes and the stages to run on them.

#include "cagebench/base/error.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/mesh/intake.hpp"
#include "cagebench/sim/certified_synthesis.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cagebench {

// What "fit" sets the size of (after the rotation): the bounding box's extent along z, or its
// diagonal.
enum class FitMeasure { kHeight, kDiagonal };

// Scaling the object uniformly so that one measure of its bounding box has a given size.
struct SceneFit {
  FitMeasure measure = FitMeasure::kHeight;
  double size = 1;  // metres
};

// The object of a scene: a procedural recipe with parameters, or a mesh file.
struct SceneObject {
  std::string recipe;                    // procedural recipe name; empty for a mesh file
  std::map<std::string, double> params;  // recipe parameters given in the file (others default)
  int resolution = 0;                    // recipe resolution; 0 = the recipe's default
  // The "mesh" value as written ("packaged:bear.off", a path); for a file a suite's "objects"
  // glob matched, its path relative to the glob's folder.
  std::string mesh;
  std::string mesh_path;  // the mesh file it names, resolved (absolute or cwd-relative)
  double scale = 1;       // multiplies the object's coordinates to give metres
  double units = 1;       // metres per unit of the file ("units": m, cm, mm, in); multiplies too
  // Instead of scale and units: the size the rotated object is scaled to.
  std::optional<SceneFit> fit;
  // How a mesh file is taken in ("repair", "repair_tolerance"); not used for a recipe or a
  // wrapped mesh (the wrap makes the surface solid).
  IntakeOptions intake;
  // Placement after scaling: "none" keeps the coordinates; "base" moves the rotated object so its
  // bounding box is centred on the z axis with its lowest point at z = 0; "center" moves the
  // bounding-box centre to the origin. Applied after the rotation, before the translation.
  std::string align = "none";
  // Alpha wrapping (mesh/wrap.hpp) after scaling and rotating, before aligning, in metres;
  // 0 = no wrapping. Turns a flawed mesh (self-intersecting, open) into a solid surface.
  double wrap_alpha = 0;
  double wrap_offset = 0;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit quaternion
  Vec3 translation = Vec3::Zero();                               // metres
};

// A gripper taking part in the scene: the packaged PR2 (kind "pr2") or the gripper of a
// description file (kind "file": a JSON description or a URDF annotation, robots/README.md).
struct SceneGripper {
  std::string kind = "pr2";
  std::string description;  // kind "file": the file's path, resolved against the naming file
  int hands = 1;            // 1 or 2 (0 in a suite's synthesis.grippers: the scene's)
};

// The description file of a scene gripper: its own, or the packaged PR2's.
std::string scene_gripper_path(const SceneGripper& gripper);

// A short name of a scene gripper for tables: "pr2", or the description's file name without
// ".urdf.json", ".json" or ".urdf" ("parallel_jaw").
std::string scene_gripper_label(const SceneGripper& gripper);

// Which features to look for and with which thresholds.
struct SceneFeatures {
  bool necks = true;
  bool forks = true;
  bool handles = false;     // "handles" in "find": the object's holes are caging candidates too
  std::optional<double> d;  // distance threshold d (metres); unset: the detector's default
  std::optional<double> cell_size;  // grid cell size (metres); unset: the detector's default
};

struct Scene {
  // "name" in the file, else the file's stem. It names the result files (NAME.json, NAME.png),
  // so load_scene and load_suite refuse a name that is not a plain file name: empty, over 200
  // bytes, starting with '.', or holding '/', '\' or a control character.
  std::string name;
  std::string file;  // the file it was read from (empty for a scene built in code)
  SceneObject object;
  std::vector<SceneGripper> grippers{SceneGripper{}};
  SceneFeatures features;
  std::uint64_t seed = 0;
};

// The description file of a scene's first gripper (the packaged PR2's when it lists none).
std::string scene_gripper_path(const Scene& scene);

// The stages a suite may run, in their fixed order.
const std::vector<std::string>& suite_stages();

// Seconds a scene's synthesis may take (synth --time-limit, the suite's synthesis.time_limit).
inline constexpr NumberRange kSynthesisTimeRange = above_up_to(0, 3600);

// Attempts a synthesis run may make (synth --max-attempts, the suite's synthesis.max_attempts;
// 0: no bound).
inline const IntegerRange kAttemptBudgetRange{0, 10000000, std::nullopt};

// Options of a suite's "synthesis" stage (suite key "synthesis").
struct SuiteSynthesisOptions {
  // The methods to run, each once ("region" and/or "loop" in the file); one table row each.
  std::vector<SynthesisMethod> methods{SynthesisMethod::kRegion};
  int seeds = 1;            // runs with seeds scene.seed, scene.seed + 1, ...: the success rate
  int tries_per_edge = 50;  // Algorithm 6
  double time_limit = 10;   // seconds per synthesis run (per seed and method)
  // Attempts per synthesis run (0: no bound): a budget that ends each run at the same attempt on
  // any machine, so that the tables do not depend on its speed (with the time limit as a cap).
  std::size_t max_attempts = 0;
  std::vector<std::string> scenes;  // names of the scenes the stage runs on; empty: every scene
  // The hands to try on every scene, in order ("grippers" as in a scene; hands 0: the scene's
  // hand count); empty: each scene's own grippers.
  std::vector<SceneGripper> grippers;
};

// Options of a suite's "escape" stage (suite key "escape").
struct SuiteEscapeOptions {
  int trials = 8;             // rigid trials per run
  int deformable_trials = 2;  // deformable trials per run; 0: none
  bool control = true;        // also run them with the grippers opened (phi max)
  double sim_time = 1.0;      // simulated seconds per trial
  // Cell size of the object's tetrahedral mesh (metres); 0: deformable_cell_size
  // (bench/escape_json.hpp), the same as `cagebench escape` uses for a deformable object.
  double cell_size = 0;
  std::vector<std::string> scenes;  // names of the scenes the stage runs on; empty: every scene
};

// The suite's planner stage (plan/escape_planner.hpp) on every synthesis scene: the configuration
// the escape trials test, its opened control and a sample of the attempts the verifier refused.
struct SuitePlannerOptions {
  std::string planner = "rrtconnect";
  int runs = 20;             // runs on the tested configuration and on the control
  double time = 10;          // seconds per run
  std::uint64_t states = 0;  // collision queries per run (0: no bound): results alike anywhere
  bool control = true;
  int undecided = 3;  // refused attempts planned against (evenly spaced among them); 0: none
  int undecided_runs = 4;
  double undecided_time = 2;
  std::uint64_t undecided_states = 0;
  // Also plan against the loops stage's surface loops as wires: per feature kind the loop the
  // tables show, with the runs above when verified (its opened control, half left out, and an
  // unverified candidate with the undecided runs).
  bool loops = false;
  std::vector<std::string> scenes;  // names of the scenes the stage runs on; empty: every scene
};

struct Suite {
  std::string name;  // "name" in the file, else the file name without ".suite.json"
  std::string file;
  // Scene files and inline scenes in the file's order ("scenes"), then the files each "objects"
  // entry matches (in the entries' order, each entry's files sorted by path).
  std::vector<Scene> scenes;
  std::vector<std::string> stages;  // a subset of suite_stages(), in the file's order
  SuiteSynthesisOptions synthesis;
  SuiteEscapeOptions escape;
  SuitePlannerOptions planner;
};

// True when the stage whose scene list is `scenes` (empty: every scene) runs on scene `name`.
bool stage_runs_on(const std::vector<std::string>& scenes, const std::string& name);

// Reads and validates a scene file. Throws InputError "<file>: <field path>: <problem>" for a
// missing or malformed file, a wrong type or value, a missing required key or an unknown key,
// e.g. "scenes/x.json: object.scale: expected a positive number".
Scene load_scene(const std::string& path);

// Reads and validates a suite file; scene paths are relative to the suite file. Errors as for
// load_scene, with paths like "scenes[2].object.scale" for inline scenes.
Suite load_suite(const std::string& path);

// The name a suite's "objects" entry gives the file at `relative` (its path relative to the glob's
// folder, '/'-separated): the path without the file's extension, each '/' written as "__", e.g.
// "chairs/wood/c1.obj" is "chairs__wood__c1".
std::string globbed_scene_name(const std::string& relative);

// A file a suite's "objects" glob matched.
struct GlobMatch {
  std::string path;      // the file (the base folder joined with the match, normalised)
  std::string relative;  // '/'-separated, relative to the pattern's leading literal folders
};

// The files a suite's "objects" glob matches: `pattern` is '/'-separated, relative to `base_dir`
// (or absolute); `*` matches any bytes within a name, `?` one byte, a whole component `**` any
// number of folders (zero included); a wildcard never matches a leading '.' (hidden files and
// folders are left out). Regular files only (links followed), sorted by `relative` (byte order).
// Throws InputError for a `**` that is not a whole component.
std::vector<GlobMatch> glob_files(const std::string& pattern, const std::string& base_dir);

// Thrown by scene_object when the intake refuses the object's mesh file (unreadable, not solid
// with "repair": false, beyond repair within the tolerance): the message names the scene file and
// the reason. The suite records such a scene as refused and runs no stage on it.
class IntakeRefused : public InputError {
 public:
  using InputError::InputError;
};

// A scene's object and how its file came in.
struct SceneObjectMesh {
  SurfaceMesh mesh;  // in metres
  // The intake's report (kind kAsIs for a recipe and for a wrapped mesh, which skip the intake),
  // its Hausdorff distance converted to metres with the object's scale.
  IntakeReport intake;
};

// The scene's object as a triangle mesh in metres: the recipe built (or the mesh file taken in
// through intake_file with the scene's repair options), scaled by units and scale (or fitted),
// rotated, wrapped (when asked), aligned and translated. Throws IntakeRefused when the intake
// refuses the file, InputError naming the scene file for invalid recipe parameters, an object of
// zero size to fit or a failed wrap.
SceneObjectMesh scene_object(const Scene& scene);

// The mesh of scene_object(scene).
SurfaceMesh scene_object_mesh(const Scene& scene);

}  // namespace cagebench
