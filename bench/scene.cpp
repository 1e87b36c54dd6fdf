#include "cagebench/bench/scene.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/geometry/json_points.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/intake.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/packaged.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cagebench/mesh/wrap.hpp"
#include "cagebench/plan/escape_planner.hpp"
#include "cagebench/robots/gripper.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

namespace cagebench {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kPackagedPrefix = "packaged:";

using Field = JsonField;

// A scene's "scale" (a mesh in micrometres to metres, or the other way), and the seconds a suite
// simulates or plans per trial or run.
constexpr NumberRange kPositiveScale = above_up_to(0, 1e6);
constexpr NumberRange kDurationRange = above_up_to(0, 3600);

std::string resolve_mesh(const Field& field, const std::string& spec, const fs::path& base_dir) {
  if (spec.rfind(kPackagedPrefix, 0) == 0) {
    const std::string name = spec.substr(std::string(kPackagedPrefix).size());
    if (name.empty() || name.find('/') != std::string::npos)
      field.fail("expected \"packaged:FILE\" with a plain file name");
    try {
      return packaged_mesh(name);
    } catch (const InputError& e) {
      field.fail(e.what());
    }
  }
  fs::path path(spec);
  if (path.is_relative()) path = base_dir / path;
  if (!fs::exists(path)) field.fail("file not found: " + path.string());
  return path.lexically_normal().string();
}

Eigen::Quaterniond parse_rotation(const Field& f) {
  f.require_object({"axis", "degrees", "quaternion"});
  if (f.has("quaternion")) {
    if (f.has("axis") || f.has("degrees"))
      f.fail("give either \"quaternion\" or \"axis\" and \"degrees\"");
    return read_quaternion(f.member("quaternion"));
  }
  if (!f.has("axis")) f.fail_at("axis", "missing (or give \"quaternion\")");
  const Vec3 axis = read_vec3(f.member("axis"));
  if (!(axis.norm() > 1e-12)) f.member("axis").fail("expected a non-zero vector");
  const double degrees = f.member("degrees").number();
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * std::numbers::pi / 180, axis.normalized()));
}

// The object keys beside the source (recipe or mesh): a scene's "object" has them, and so does a
// suite's "objects" entry.
const std::vector<std::string> kObjectOptionKeys{"scale", "units", "fit",    "align",
                                                 "pose",  "wrap",  "repair", "repair_tolerance"};

// Metres per unit of each "units" name.
const std::vector<std::pair<std::string, double>> kUnits{
    {"m", 1}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254}};

SceneFit parse_fit(const Field& f) {
  f.require_object({"height", "diagonal"});
  if (f.has("height") == f.has("diagonal"))
    f.fail("give exactly one of \"height\" and \"diagonal\"");
  SceneFit fit;
  fit.measure = f.has("height") ? FitMeasure::kHeight : FitMeasure::kDiagonal;
  fit.size = f.member(f.has("height") ? "height" : "diagonal").number_in(kPositiveLength);
  return fit;
}

// Reads the keys of kObjectOptionKeys that `f` has into `object`.
void parse_object_options(const Field& f, SceneObject& object) {
  if (f.has("fit"))
    for (const char* key : {"scale", "units"})
      if (f.has(key))
        f.member("fit").fail(std::string("\"fit\" and \"") + key +
                             "\" exclude each other (fit sets the size)");
  if (f.has("scale")) object.scale = f.member("scale").number_in(kPositiveScale);
  if (f.has("units")) {
    std::vector<std::string> names;
    for (const auto& [name, _] : kUnits) names.push_back(name);
    const std::string units = f.member("units").one_of(names);
    for (const auto& [name, metres] : kUnits)
      if (name == units) object.units = metres;
  }
  if (f.has("fit")) object.fit = parse_fit(f.member("fit"));
  if (f.has("wrap")) {
    const Field wrap = f.member("wrap");
    wrap.require_object({"alpha", "offset"});
    object.wrap_alpha = wrap.member("alpha").number_in(kPositiveLength);
    object.wrap_offset = wrap.has("offset") ? wrap.member("offset").number_in(kPositiveLength)
                                            : object.wrap_alpha / 30;
    for (const char* key : {"repair", "repair_tolerance"})
      if (f.has(key)) f.member(key).fail("not with \"wrap\" (the wrap makes the surface solid)");
  }
  if (f.has("repair")) {
    const Field repair = f.member("repair");
    if (repair.value().is_boolean())
      object.intake.repair = repair.boolean() ? RepairMode::kAlways : RepairMode::kNever;
    else if (repair.is_string() && repair.string() == "auto")
      object.intake.repair = RepairMode::kAuto;
    else
      repair.fail("expected \"auto\", true or false");
  }
  if (f.has("repair_tolerance")) {
    const Field tolerance = f.member("repair_tolerance");
    object.intake.repair_tolerance = tolerance.number_in({0, 1, true, true});
  }
  if (f.has("align")) object.align = f.member("align").one_of({"none", "base", "center"});
  if (f.has("pose")) {
    const Field pose = f.member("pose");
    pose.require_object({"translation", "rotation"});
    if (pose.has("translation")) object.translation = read_vec3(pose.member("translation"));
    if (pose.has("rotation")) object.rotation = parse_rotation(pose.member("rotation"));
  }
}

std::vector<std::string> with_keys(std::vector<std::string> keys,
                                   const std::vector<std::string>& more) {
  keys.insert(keys.end(), more.begin(), more.end());
  return keys;
}

SceneObject parse_object(const Field& f, const fs::path& base_dir) {
  f.require_object(with_keys({"recipe", "params", "resolution", "mesh"}, kObjectOptionKeys));
  SceneObject object;
  if (f.has("recipe") == f.has("mesh")) f.fail("give exactly one of \"recipe\" and \"mesh\"");
  if (f.has("recipe")) {
    const Field r = f.member("recipe");
    object.recipe = r.one_of(procedural_recipes());
    const auto defaults = procedural_defaults(object.recipe);
    if (f.has("params")) {
      const Field p = f.member("params");
      for (const std::string& key : p.keys()) {
        const Field value = p.member(key);
        if (!defaults.count(key)) {
          std::string known;
          for (const auto& [k, _] : defaults) known += (known.empty() ? "" : ", ") + k;
          value.fail("unknown parameter of recipe " + object.recipe + " (known: " + known + ")");
        }
        object.params[key] = value.number();
      }
    }
    if (f.has("resolution")) {
      const Field res = f.member("resolution");
      object.resolution = static_cast<int>(res.integer_in(IntegerRange{8, 1024, 0}));
    }
    for (const char* key : {"repair", "repair_tolerance"})
      if (f.has(key)) f.member(key).fail("only for a \"mesh\" object");
  } else {
    for (const char* key : {"params", "resolution"})
      if (f.has(key)) f.member(key).fail("only for a \"recipe\" object");
    const Field m = f.member("mesh");
    object.mesh = m.non_empty_string();
    object.mesh_path = resolve_mesh(m, object.mesh, base_dir);
  }
  parse_object_options(f, object);
  return object;
}

SceneFeatures parse_features(const Field& f) {
  f.require_object({"find", "d", "cell_size"});
  SceneFeatures features;
  if (f.has("find")) {
    features.necks = features.forks = false;
    for (const Field& item : f.member("find").elements(true)) {
      const std::string kind = item.one_of({"necks", "forks", "handles"});
      bool& flag = kind == "necks"   ? features.necks
                   : kind == "forks" ? features.forks
                                     : features.handles;
      if (flag) item.fail("\"" + kind + "\" listed twice");
      flag = true;
    }
  }
  if (f.has("d")) features.d = f.member("d").number_in(kPositiveLength);
  if (f.has("cell_size")) features.cell_size = f.member("cell_size").number_in(kPositiveLength);
  return features;
}

// `default_hands` is the hand count of an entry without "hands".
std::vector<SceneGripper> parse_grippers(const Field& f, int default_hands = 1) {
  std::vector<SceneGripper> grippers;
  for (const Field& g : f.elements(true)) {
    g.require_object({"kind", "hands", "description"});
    SceneGripper gripper;
    gripper.hands = default_hands;
    gripper.kind = g.member("kind").one_of({"pr2", "file"});
    if (gripper.kind == "file") {
      const Field description = g.member("description");
      const std::filesystem::path named(description.non_empty_string());
      gripper.description =
          (named.is_absolute() ? named
                               : std::filesystem::path(description.file()).parent_path() / named)
              .lexically_normal()
              .string();
      if (!std::filesystem::is_regular_file(gripper.description))
        description.fail("no gripper description file " + gripper.description);
    } else if (g.has("description")) {
      g.fail_at("description", "only for kind \"file\"");
    }
    if (g.has("hands")) {
      const Field hands = g.member("hands");
      gripper.hands = static_cast<int>(hands.integer_in(IntegerRange{1, 2, std::nullopt}));
    }
    grippers.push_back(gripper);
  }
  return grippers;
}

}  // namespace

std::string scene_gripper_path(const SceneGripper& gripper) {
  return gripper.kind == "file" ? gripper.description : default_gripper_path();
}

std::string scene_gripper_label(const SceneGripper& gripper) {
  if (gripper.kind != "file") return gripper.kind;
  std::string name = std::filesystem::path(gripper.description).filename().string();
  for (const char* suffix : {".urdf.json", ".json", ".urdf"}) {
    const std::string end(suffix);
    if (name.size() > end.size() && name.compare(name.size() - end.size(), end.size(), end) == 0) {
      name.resize(name.size() - end.size());
      break;
    }
  }
  return name;
}

std::string scene_gripper_path(const Scene& scene) {
  return scene.grippers.empty() ? default_gripper_path()
                                : scene_gripper_path(scene.grippers.front());
}

namespace {

// The longest scene name: it and ".json" plus write_file_atomic's ".tmp.PID" fit in a file name.
constexpr std::size_t kMaxSceneNameBytes = 200;

// Why `name` cannot name a scene's result files (NAME.json, NAME.png in the output folder), or
// "" when it can: a plain file name, not hidden, without separators or control characters.
std::string scene_name_problem(const std::string& name) {
  if (name.empty()) return "expected a non-empty name";
  if (name.size() > kMaxSceneNameBytes)
    return "longer than " + std::to_string(kMaxSceneNameBytes) + " bytes";
  for (unsigned char c : name) {
    if (c == '/' || c == '\\') return "must not contain '/' or '\\' (it names the result files)";
    if (c < 0x20 || c == 0x7f) return "must not contain control characters";
  }
  if (name.front() == '.') return "must not start with '.' (it names the result files)";
  return "";
}

// Reads a scene's "grippers", "features" and "seed" (each that `f` has) into `scene`.
void parse_scene_settings(const Field& f, Scene& scene) {
  if (f.has("grippers")) scene.grippers = parse_grippers(f.member("grippers"));
  if (f.has("features")) scene.features = parse_features(f.member("features"));
  if (f.has("seed")) {
    scene.seed = static_cast<std::uint64_t>(f.member("seed").integer_in(kSeedRange));
  }
}

Scene parse_scene(const Field& f, const fs::path& base_dir, const std::string& default_name) {
  f.require_object({"name", "description", "object", "grippers", "features", "seed"});
  Scene scene;
  scene.file = f.file();
  if (f.has("name")) {
    const Field name = f.member("name");
    scene.name = name.string();
    if (const std::string problem = scene_name_problem(scene.name); !problem.empty())
      name.fail(problem);
  } else {
    scene.name = default_name;
    if (const std::string problem = scene_name_problem(scene.name); !problem.empty())
      f.fail_at("name", "missing, and the default name from the file name " + problem);
  }
  if (f.has("description")) f.member("description").string();
  scene.object = parse_object(f.member("object"), base_dir);
  parse_scene_settings(f, scene);
  return scene;
}

// One '/'-separated name of a glob: '*' any bytes, '?' one byte; a wildcard never matches a
// leading '.'.
bool name_matches(const std::string& pattern, const std::string& name) {
  if (!name.empty() && name.front() == '.' && (pattern.empty() || pattern.front() != '.'))
    return false;
  std::size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p;
      ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

// Whether the names parts[j..] match the pattern's components pattern[i..]; "**" matches zero or
// more names, none of them hidden.
bool components_match(const std::vector<std::string>& pattern, std::size_t i,
                      const std::vector<std::string>& parts, std::size_t j) {
  if (i == pattern.size()) return j == parts.size();
  if (pattern[i] == "**") {
    for (std::size_t k = j; k <= parts.size(); ++k) {
      if (components_match(pattern, i + 1, parts, k)) return true;
      if (k < parts.size() && parts[k].front() == '.') return false;
    }
    return false;
  }
  return j < parts.size() && name_matches(pattern[i], parts[j]) &&
         components_match(pattern, i + 1, parts, j + 1);
}

bool has_wildcard(const std::string& component) {
  return component.find_first_of("*?") != std::string::npos;
}

// The scenes a suite's "objects" entry gives: one per file its glob matches.
std::vector<Scene> parse_objects_entry(const Field& f, const fs::path& base_dir) {
  f.require_object(with_keys({"glob", "grippers", "features", "seed"}, kObjectOptionKeys));
  const Field glob = f.member("glob");
  const std::string pattern = glob.non_empty_string();
  Scene common;
  common.file = f.file();
  parse_object_options(f, common.object);
  parse_scene_settings(f, common);
  std::vector<GlobMatch> matches;
  try {
    matches = glob_files(pattern, base_dir.string());
  } catch (const InputError& e) {
    glob.fail(e.what());
  }
  if (matches.empty()) glob.fail("no file matches \"" + pattern + "\"");
  std::vector<Scene> scenes;
  for (const GlobMatch& match : matches) {
    Scene scene = common;
    scene.name = globbed_scene_name(match.relative);
    if (const std::string problem = scene_name_problem(scene.name); !problem.empty())
      glob.fail("the scene name \"" + scene.name + "\" of " + match.path + ": " + problem);
    scene.object.mesh = match.relative;
    scene.object.mesh_path = match.path;
    scenes.push_back(std::move(scene));
  }
  return scenes;
}

fs::path folder_of(const std::string& path) {
  const fs::path folder = fs::path(path).parent_path();
  return folder.empty() ? fs::path(".") : folder;
}

}  // namespace

const std::vector<std::string>& suite_stages() {
  static const std::vector<std::string> stages{"features", "loops",   "synthesis",
                                               "escape",   "planner", "images"};
  return stages;
}

Scene load_scene(const std::string& path) {
  const json document = read_json_file(path);
  return parse_scene(Field(document, path, ""), folder_of(path), fs::path(path).stem().string());
}

Suite load_suite(const std::string& path) {
  const json document = read_json_file(path);
  const Field f(document, path, "");
  f.require_object(
      {"name", "description", "scenes", "objects", "stages", "synthesis", "escape", "planner"});
  Suite suite;
  suite.file = path;
  std::string stem = fs::path(path).stem().string();  // "x.suite.json" is suite "x"
  if (stem.ends_with(".suite")) stem.resize(stem.size() - 6);
  suite.name = f.has("name") ? f.member("name").non_empty_string() : stem;
  if (f.has("description")) f.member("description").string();
  if (!f.has("scenes") && !f.has("objects"))
    f.fail_at("scenes", "missing (give \"scenes\", \"objects\" or both)");
  // Where each scene came from, for the message about a name used twice.
  std::vector<std::string> origins;
  auto add = [&](const Field& item, Scene scene, const std::string& origin) {
    for (std::size_t j = 0; j < suite.scenes.size(); ++j)
      if (suite.scenes[j].name == scene.name)
        item.fail("scene name \"" + scene.name + "\"" +
                  (origin.empty() ? "" : " (" + origin + ")") + " already used by " + origins[j]);
    suite.scenes.push_back(std::move(scene));
    origins.push_back(item.path() + (origin.empty() ? "" : " (" + origin + ")"));
  };
  if (f.has("scenes")) {
    const Field scenes = f.member("scenes");
    for (std::size_t i = 0; i < scenes.require_array(true); ++i) {
      const Field item = scenes.element(i);
      if (item.is_string()) {
        fs::path scene_path(item.non_empty_string());
        if (scene_path.is_relative()) scene_path = folder_of(path) / scene_path;
        if (!fs::exists(scene_path)) item.fail("file not found: " + scene_path.string());
        add(item, load_scene(scene_path.lexically_normal().string()), "");
      } else if (item.is_object()) {
        add(item, parse_scene(item, folder_of(path), suite.name + "-" + std::to_string(i)), "");
      } else {
        item.fail("expected a scene file name or an inline scene object");
      }
    }
  }
  if (f.has("objects")) {
    const Field objects = f.member("objects");
    for (std::size_t i = 0; i < objects.require_array(true); ++i) {
      const Field item = objects.element(i);
      for (Scene& scene : parse_objects_entry(item, folder_of(path))) {
        const std::string origin = scene.object.mesh;
        add(item, std::move(scene), origin);
      }
    }
  }
  if (f.has("stages")) {
    for (const Field& item : f.member("stages").elements(true)) {
      const std::string stage = item.one_of(suite_stages());
      if (std::find(suite.stages.begin(), suite.stages.end(), stage) != suite.stages.end())
        item.fail("\"" + stage + "\" listed twice");
      suite.stages.push_back(stage);
    }
  } else {
    suite.stages = suite_stages();
  }
  auto scene_names = [&](const Field& list) {
    std::vector<std::string> names;
    for (const Field& item : list.elements()) {
      const std::string name = item.non_empty_string();
      if (std::none_of(suite.scenes.begin(), suite.scenes.end(),
                       [&](const Scene& s) { return s.name == name; }))
        item.fail("no scene named \"" + name + "\" in the suite");
      names.push_back(name);
    }
    return names;
  };
  auto count = [](const Field& field) { return static_cast<int>(field.integer_in(kCountRange)); };
  // A count, or 0 for none.
  auto count_or_none = [](const Field& field) {
    return static_cast<int>(field.integer_in(IntegerRange{1, 100000, 0}));
  };
  if (f.has("synthesis")) {
    const Field s = f.member("synthesis");
    s.require_object(
        {"methods", "seeds", "tries", "time_limit", "max_attempts", "scenes", "grippers"});
    if (s.has("methods")) {
      suite.synthesis.methods.clear();
      for (const Field& item : s.member("methods").elements(true)) {
        const std::string name = item.one_of(synthesis_method_names());
        const SynthesisMethod method = synthesis_method_from_string(name);
        if (std::find(suite.synthesis.methods.begin(), suite.synthesis.methods.end(), method) !=
            suite.synthesis.methods.end())
          item.fail("\"" + name + "\" listed twice");
        suite.synthesis.methods.push_back(method);
      }
    }
    if (s.has("seeds")) suite.synthesis.seeds = count(s.member("seeds"));
    if (s.has("tries")) suite.synthesis.tries_per_edge = count(s.member("tries"));
    if (s.has("time_limit"))
      suite.synthesis.time_limit = s.member("time_limit").number_in(kSynthesisTimeRange);
    if (s.has("max_attempts"))
      suite.synthesis.max_attempts =
          static_cast<std::size_t>(s.member("max_attempts").integer_in(kAttemptBudgetRange));
    if (s.has("scenes")) suite.synthesis.scenes = scene_names(s.member("scenes"));
    if (s.has("grippers")) suite.synthesis.grippers = parse_grippers(s.member("grippers"), 0);
  }
  if (f.has("escape")) {
    const Field e = f.member("escape");
    e.require_object({"trials", "deformable_trials", "control", "sim_time", "cell_size", "scenes"});
    if (e.has("trials")) suite.escape.trials = count(e.member("trials"));
    if (e.has("deformable_trials")) {
      suite.escape.deformable_trials = count_or_none(e.member("deformable_trials"));
    }
    if (e.has("cell_size"))
      suite.escape.cell_size = e.member("cell_size").number_in(kPositiveLength);
    if (e.has("control")) suite.escape.control = e.member("control").boolean();
    if (e.has("sim_time")) suite.escape.sim_time = e.member("sim_time").number_in(kDurationRange);
    if (e.has("scenes")) suite.escape.scenes = scene_names(e.member("scenes"));
  }
  if (f.has("planner")) {
    const Field p = f.member("planner");
    p.require_object({"planner", "runs", "time", "states", "control", "undecided", "undecided_runs",
                      "undecided_time", "undecided_states", "loops", "scenes"});
    auto states = [](const Field& field) {
      return static_cast<std::uint64_t>(
          field.integer_in(IntegerRange{0, std::uint64_t(1) << 50, std::nullopt}));
    };
    SuitePlannerOptions& o = suite.planner;
    if (p.has("planner")) o.planner = p.member("planner").one_of(planner_names());
    if (p.has("runs")) o.runs = count(p.member("runs"));
    if (p.has("time")) o.time = p.member("time").number_in(kDurationRange);
    if (p.has("states")) o.states = states(p.member("states"));
    if (p.has("control")) o.control = p.member("control").boolean();
    if (p.has("undecided")) {
      o.undecided = count_or_none(p.member("undecided"));
    }
    if (p.has("undecided_runs")) o.undecided_runs = count(p.member("undecided_runs"));
    if (p.has("undecided_time"))
      o.undecided_time = p.member("undecided_time").number_in(kDurationRange);
    if (p.has("undecided_states")) o.undecided_states = states(p.member("undecided_states"));
    if (p.has("loops")) o.loops = p.member("loops").boolean();
    if (p.has("scenes")) o.scenes = scene_names(p.member("scenes"));
  }
  return suite;
}

bool stage_runs_on(const std::vector<std::string>& scenes, const std::string& name) {
  return scenes.empty() || std::find(scenes.begin(), scenes.end(), name) != scenes.end();
}

std::string globbed_scene_name(const std::string& relative) {
  std::string path = relative;
  const std::size_t slash = path.rfind('/');
  const std::size_t dot = path.rfind('.');
  const std::size_t name_start = slash == std::string::npos ? 0 : slash + 1;
  if (dot != std::string::npos && dot > name_start) path.resize(dot);
  std::string name;
  for (char c : path) name += c == '/' ? std::string("__") : std::string(1, c);
  return name;
}

std::vector<GlobMatch> glob_files(const std::string& pattern, const std::string& base_dir) {
  std::vector<std::string> components;
  for (std::size_t start = 0; start <= pattern.size();) {
    std::size_t end = pattern.find('/', start);
    if (end == std::string::npos) end = pattern.size();
    const std::string component = pattern.substr(start, end - start);
    if (component.find("**") != std::string::npos && component != "**")
      throw InputError("\"**\" must be a whole path component (got \"" + component + "\")");
    if (!component.empty() && component != ".") components.push_back(component);
    start = end + 1;
  }
  if (components.empty()) return {};
  // The leading folders without wildcards (never the last component, the file's name) give the
  // folder to search; the rest is matched against the paths below it.
  fs::path folder = !pattern.empty() && pattern.front() == '/' ? fs::path("/") : fs::path(base_dir);
  std::size_t first = 0;
  while (first + 1 < components.size() && !has_wildcard(components[first]))
    folder /= components[first++];
  const std::vector<std::string> rest(components.begin() + static_cast<std::ptrdiff_t>(first),
                                      components.end());
  const bool any_depth = std::find(rest.begin(), rest.end(), "**") != rest.end();
  const bool hidden_named =
      std::any_of(rest.begin(), rest.end(), [](const std::string& c) { return c.front() == '.'; });
  std::vector<GlobMatch> matches;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return matches;
  fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path& entry = it->path();
    const std::string name = entry.filename().string();
    std::error_code type_ec;
    if (it->is_directory(type_ec)) {
      // Below this folder, paths have more components than a pattern without "**" has.
      const bool too_deep = !any_depth && it.depth() + 2 > static_cast<int>(rest.size());
      if (too_deep || (!hidden_named && name.front() == '.')) it.disable_recursion_pending();
      continue;
    }
    if (!fs::is_regular_file(entry, type_ec)) continue;
    const std::string relative = entry.lexically_relative(folder).generic_string();
    std::vector<std::string> parts;
    for (const auto& part : fs::path(relative)) parts.push_back(part.string());
    if (components_match(rest, 0, parts, 0))
      matches.push_back({entry.lexically_normal().string(), relative});
  }
  if (ec) throw InputError("cannot list the folder " + folder.string() + ": " + ec.message());
  std::sort(matches.begin(), matches.end(),
            [](const GlobMatch& a, const GlobMatch& b) { return a.relative < b.relative; });
  return matches;
}

SceneObjectMesh scene_object(const Scene& scene) {
  const SceneObject& o = scene.object;
  const std::string file = scene.file.empty() ? scene.name : scene.file;
  const std::string where = file + ": object: ";
  SceneObjectMesh result;
  SurfaceMesh& mesh = result.mesh;
  if (!o.recipe.empty()) {
    try {
      mesh = make_procedural(o.recipe, o.params, o.resolution).mesh;
    } catch (const InputError& e) {
      throw InputError(where + e.what());
    }
  } else if (o.wrap_alpha > 0) {  // read as it is: the wrap makes it solid
    MeshReadInfo info;
    try {
      mesh = read_mesh(o.mesh_path, &info);
    } catch (const InputError& e) {
      throw IntakeRefused(where + e.what());
    }
    result.intake.format = info.format;
  } else {
    try {
      IntakeResult intake = intake_file(o.mesh_path, o.intake);
      mesh = std::move(intake.mesh);
      result.intake = std::move(intake.report);
    } catch (const InputError& e) {
      // The reason names the mesh as the scene writes it ("packaged:cow.off"), not where this
      // machine keeps it, so that results read the same everywhere.
      std::string reason = e.what();
      if (reason.rfind(o.mesh_path, 0) == 0) reason = o.mesh + reason.substr(o.mesh_path.size());
      throw IntakeRefused(where + reason);
    }
  }
  double factor = o.units * o.scale;  // metres per unit of the input
  const Eigen::Matrix3d rotation = o.rotation.normalized().toRotationMatrix();
  for (auto& v : mesh.vertices) v = rotation * (factor * v);
  if (o.fit) {
    const Box box = bounding_box(mesh);
    const bool height = o.fit->measure == FitMeasure::kHeight;
    const double measure = height ? box.size().z() : box.diagonal();
    if (!(measure > 0) || !std::isfinite(o.fit->size / measure))
      throw InputError(file + ": object.fit: the object has no " +
                       (height ? "height (its extent along z is 0)" : "extent") + " to scale");
    const double fit = o.fit->size / measure;
    for (auto& v : mesh.vertices) v *= fit;
    factor *= fit;
  }
  result.intake.deviation.hausdorff *= factor;
  if (o.wrap_alpha > 0) {
    try {
      mesh = alpha_wrap(mesh, o.wrap_alpha, o.wrap_offset, "wrap.alpha");
    } catch (const InputError& e) {
      throw InputError(where + e.what());
    }
  }
  if (o.align != "none" && !mesh.vertices.empty()) {
    const Box box = bounding_box(mesh);
    Vec3 shift = -box.center();
    if (o.align == "base") shift.z() = -box.min.z();
    for (auto& v : mesh.vertices) v += shift;
  }
  for (auto& v : mesh.vertices) v += o.translation;
  return result;
}

SurfaceMesh scene_object_mesh(const Scene& scene) {
  return scene_object(scene).mesh;
}

}  // namespace cagebench
