#include "cagebench/bench/scene.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/packaged.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cagebench/mesh/wrap.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

namespace cagebench {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kPackagedPrefix = "packaged:";

// A JSON value with the file and the field path it came from, for error messages.
class Field {
 public:
  Field(const json& value, std::string file, std::string path)
      : value_(value), file_(std::move(file)), path_(std::move(path)) {}

  const json& value() const { return value_; }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(file_ + ": " + (path_.empty() ? "" : path_ + ": ") + problem);
  }

  Field member(const std::string& key) const {
    return {value_.at(key), file_, path_.empty() ? key : path_ + "." + key};
  }
  Field element(std::size_t i) const {
    return {value_.at(i), file_, path_ + "[" + std::to_string(i) + "]"};
  }
  bool has(const std::string& key) const { return value_.contains(key); }

  // Requires a JSON object whose keys are all in `known`.
  void require_object(const std::vector<std::string>& known) const {
    if (!value_.is_object()) fail("expected an object");
    for (const auto& item : value_.items())
      if (std::find(known.begin(), known.end(), item.key()) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        member(item.key()).fail("unknown key (known: " + list + ")");
      }
  }
  void require_array(bool non_empty) const {
    if (!value_.is_array()) fail("expected an array");
    if (non_empty && value_.empty()) fail("expected a non-empty array");
  }
  double number() const {
    if (!value_.is_number()) fail("expected a number");
    const double v = value_.get<double>();
    if (!std::isfinite(v)) fail("expected a finite number");
    return v;
  }
  double positive() const {
    if (!value_.is_number() || !(value_.get<double>() > 0) || !std::isfinite(value_.get<double>()))
      fail("expected a positive number");
    return value_.get<double>();
  }
  std::string string() const {
    if (!value_.is_string()) fail("expected a string");
    return value_.get<std::string>();
  }
  std::string non_empty_string() const {
    std::string s = string();
    if (s.empty()) fail("expected a non-empty string");
    return s;
  }
  std::string one_of(const std::vector<std::string>& choices) const {
    const std::string s = string();
    if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
      fail("expected one of " + list + " (got \"" + s + "\")");
    }
    return s;
  }
  std::int64_t integer() const {
    if (!value_.is_number_integer()) fail("expected an integer");
    return value_.get<std::int64_t>();
  }
  Vec3 vector3() const {
    if (!value_.is_array() || value_.size() != 3) fail("expected an array of 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = element(i).number();
    return v;
  }

 private:
  const json& value_;
  std::string file_;
  std::string path_;
};

json parse_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    if (auto pos = what.find("parse error"); pos != std::string::npos) what = what.substr(pos);
    throw InputError(path + ": not valid JSON (" + what + ")");
  }
}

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
    const Field q = f.member("quaternion");
    if (!q.value().is_array() || q.value().size() != 4)
      q.fail("expected an array of 4 numbers [w, x, y, z]");
    Eigen::Quaterniond rotation(q.element(0).number(), q.element(1).number(), q.element(2).number(),
                                q.element(3).number());
    if (!(rotation.norm() > 1e-12)) q.fail("expected a non-zero quaternion");
    return rotation.normalized();
  }
  if (!f.has("axis")) f.fail("missing key \"axis\" (or give \"quaternion\")");
  if (!f.has("degrees")) f.fail("missing key \"degrees\"");
  const Vec3 axis = f.member("axis").vector3();
  if (!(axis.norm() > 1e-12)) f.member("axis").fail("expected a non-zero vector");
  const double degrees = f.member("degrees").number();
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * std::numbers::pi / 180, axis.normalized()));
}

SceneObject parse_object(const Field& f, const fs::path& base_dir) {
  f.require_object({"recipe", "params", "resolution", "mesh", "scale", "align", "pose", "wrap"});
  SceneObject object;
  if (f.has("recipe") == f.has("mesh")) f.fail("give exactly one of \"recipe\" and \"mesh\"");
  if (f.has("recipe")) {
    const Field r = f.member("recipe");
    object.recipe = r.one_of(procedural_recipes());
    const auto defaults = procedural_defaults(object.recipe);
    if (f.has("params")) {
      const Field p = f.member("params");
      if (!p.value().is_object()) p.fail("expected an object");
      for (const auto& item : p.value().items()) {
        const Field value = p.member(item.key());
        if (!defaults.count(item.key())) {
          std::string known;
          for (const auto& [k, _] : defaults) known += (known.empty() ? "" : ", ") + k;
          value.fail("unknown parameter of recipe " + object.recipe + " (known: " + known + ")");
        }
        object.params[item.key()] = value.number();
      }
    }
    if (f.has("resolution")) {
      const Field res = f.member("resolution");
      const std::int64_t n = res.integer();
      if (n != 0 && (n < 8 || n > 1024))
        res.fail("expected 0 (default) or an integer from 8 to 1024");
      object.resolution = static_cast<int>(n);
    }
  } else {
    for (const char* key : {"params", "resolution"})
      if (f.has(key)) f.member(key).fail("only for a \"recipe\" object");
    const Field m = f.member("mesh");
    object.mesh = m.non_empty_string();
    object.mesh_path = resolve_mesh(m, object.mesh, base_dir);
  }
  if (f.has("scale")) object.scale = f.member("scale").positive();
  if (f.has("wrap")) {
    const Field wrap = f.member("wrap");
    wrap.require_object({"alpha", "offset"});
    if (!wrap.has("alpha")) wrap.fail("missing key \"alpha\"");
    object.wrap_alpha = wrap.member("alpha").positive();
    object.wrap_offset =
        wrap.has("offset") ? wrap.member("offset").positive() : object.wrap_alpha / 30;
  }
  if (f.has("align")) object.align = f.member("align").one_of({"none", "base", "center"});
  if (f.has("pose")) {
    const Field pose = f.member("pose");
    pose.require_object({"translation", "rotation"});
    if (pose.has("translation")) object.translation = pose.member("translation").vector3();
    if (pose.has("rotation")) object.rotation = parse_rotation(pose.member("rotation"));
  }
  return object;
}

SceneFeatures parse_features(const Field& f) {
  f.require_object({"find", "d", "cell_size"});
  SceneFeatures features;
  if (f.has("find")) {
    const Field find = f.member("find");
    find.require_array(true);
    features.necks = features.forks = false;
    for (std::size_t i = 0; i < find.value().size(); ++i) {
      const Field item = find.element(i);
      const std::string kind = item.one_of({"necks", "forks"});
      bool& flag = kind == "necks" ? features.necks : features.forks;
      if (flag) item.fail("\"" + kind + "\" listed twice");
      flag = true;
    }
  }
  if (f.has("d")) features.d = f.member("d").positive();
  if (f.has("cell_size")) features.cell_size = f.member("cell_size").positive();
  return features;
}

std::vector<SceneGripper> parse_grippers(const Field& f) {
  f.require_array(true);
  std::vector<SceneGripper> grippers;
  for (std::size_t i = 0; i < f.value().size(); ++i) {
    const Field g = f.element(i);
    g.require_object({"kind", "hands"});
    SceneGripper gripper;
    if (!g.has("kind")) g.fail("missing key \"kind\"");
    gripper.kind = g.member("kind").one_of({"pr2"});
    if (g.has("hands")) {
      const Field hands = g.member("hands");
      const std::int64_t n = hands.integer();
      if (n != 1 && n != 2) hands.fail("expected 1 or 2");
      gripper.hands = static_cast<int>(n);
    }
    grippers.push_back(gripper);
  }
  return grippers;
}

Scene parse_scene(const Field& f, const fs::path& base_dir, const std::string& default_name) {
  f.require_object({"name", "description", "object", "grippers", "features", "seed"});
  Scene scene;
  scene.file = f.file();
  scene.name = f.has("name") ? f.member("name").non_empty_string() : default_name;
  if (f.has("description")) f.member("description").string();
  if (!f.has("object")) f.fail("missing key \"object\"");
  scene.object = parse_object(f.member("object"), base_dir);
  if (f.has("grippers")) scene.grippers = parse_grippers(f.member("grippers"));
  if (f.has("features")) scene.features = parse_features(f.member("features"));
  if (f.has("seed")) {
    const Field seed = f.member("seed");
    const std::int64_t s = seed.integer();
    if (s < 0) seed.fail("expected a non-negative integer");
    scene.seed = static_cast<std::uint64_t>(s);
  }
  return scene;
}

fs::path folder_of(const std::string& path) {
  const fs::path folder = fs::path(path).parent_path();
  return folder.empty() ? fs::path(".") : folder;
}

}  // namespace

const std::vector<std::string>& suite_stages() {
  static const std::vector<std::string> stages{"features", "loops", "synthesis", "escape",
                                               "images"};
  return stages;
}

Scene load_scene(const std::string& path) {
  const json document = parse_file(path);
  return parse_scene(Field(document, path, ""), folder_of(path), fs::path(path).stem().string());
}

Suite load_suite(const std::string& path) {
  const json document = parse_file(path);
  const Field f(document, path, "");
  f.require_object({"name", "description", "scenes", "stages", "synthesis", "escape"});
  Suite suite;
  suite.file = path;
  std::string stem = fs::path(path).stem().string();  // "x.suite.json" is suite "x"
  if (stem.ends_with(".suite")) stem.resize(stem.size() - 6);
  suite.name = f.has("name") ? f.member("name").non_empty_string() : stem;
  if (f.has("description")) f.member("description").string();
  if (!f.has("scenes")) f.fail("missing key \"scenes\"");
  const Field scenes = f.member("scenes");
  scenes.require_array(true);
  for (std::size_t i = 0; i < scenes.value().size(); ++i) {
    const Field item = scenes.element(i);
    if (item.value().is_string()) {
      fs::path scene_path(item.non_empty_string());
      if (scene_path.is_relative()) scene_path = folder_of(path) / scene_path;
      if (!fs::exists(scene_path)) item.fail("file not found: " + scene_path.string());
      suite.scenes.push_back(load_scene(scene_path.lexically_normal().string()));
    } else if (item.value().is_object()) {
      suite.scenes.push_back(
          parse_scene(item, folder_of(path), suite.name + "-" + std::to_string(i)));
    } else {
      item.fail("expected a scene file name or an inline scene object");
    }
    for (std::size_t j = 0; j + 1 < suite.scenes.size(); ++j)
      if (suite.scenes[j].name == suite.scenes.back().name)
        item.fail("scene name \"" + suite.scenes.back().name + "\" already used by scenes[" +
                  std::to_string(j) + "]");
  }
  if (f.has("stages")) {
    const Field stages = f.member("stages");
    stages.require_array(true);
    for (std::size_t i = 0; i < stages.value().size(); ++i) {
      const Field item = stages.element(i);
      const std::string stage = item.one_of(suite_stages());
      if (std::find(suite.stages.begin(), suite.stages.end(), stage) != suite.stages.end())
        item.fail("\"" + stage + "\" listed twice");
      suite.stages.push_back(stage);
    }
  } else {
    suite.stages = suite_stages();
  }
  auto scene_names = [&](const Field& list) {
    list.require_array(false);
    std::vector<std::string> names;
    for (std::size_t i = 0; i < list.value().size(); ++i) {
      const Field item = list.element(i);
      const std::string name = item.non_empty_string();
      if (std::none_of(suite.scenes.begin(), suite.scenes.end(),
                       [&](const Scene& s) { return s.name == name; }))
        item.fail("no scene named \"" + name + "\" in the suite");
      names.push_back(name);
    }
    return names;
  };
  auto count = [](const Field& field) {
    const std::int64_t n = field.integer();
    if (n < 1 || n > 100000) field.fail("expected an integer from 1 to 100000");
    return static_cast<int>(n);
  };
  auto boolean = [](const Field& field) {
    if (!field.value().is_boolean()) field.fail("expected true or false");
    return field.value().get<bool>();
  };
  if (f.has("synthesis")) {
    const Field s = f.member("synthesis");
    s.require_object({"methods", "seeds", "tries", "scenes"});
    if (s.has("methods")) {
      const Field methods = s.member("methods");
      methods.require_array(true);
      suite.synthesis.methods.clear();
      for (std::size_t i = 0; i < methods.value().size(); ++i) {
        const Field item = methods.element(i);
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
    if (s.has("scenes")) suite.synthesis.scenes = scene_names(s.member("scenes"));
  }
  if (f.has("escape")) {
    const Field e = f.member("escape");
    e.require_object({"trials", "deformable_trials", "control", "sim_time", "cell_size", "scenes"});
    if (e.has("trials")) suite.escape.trials = count(e.member("trials"));
    if (e.has("deformable_trials")) {
      const Field n = e.member("deformable_trials");
      suite.escape.deformable_trials = n.integer() == 0 ? 0 : count(n);
    }
    if (e.has("cell_size")) suite.escape.cell_size = e.member("cell_size").positive();
    if (e.has("control")) suite.escape.control = boolean(e.member("control"));
    if (e.has("sim_time")) suite.escape.sim_time = e.member("sim_time").positive();
    if (e.has("scenes")) suite.escape.scenes = scene_names(e.member("scenes"));
  }
  return suite;
}

bool stage_runs_on(const std::vector<std::string>& scenes, const std::string& name) {
  return scenes.empty() || std::find(scenes.begin(), scenes.end(), name) != scenes.end();
}

SurfaceMesh scene_object_mesh(const Scene& scene) {
  const SceneObject& o = scene.object;
  const std::string where = (scene.file.empty() ? scene.name : scene.file) + ": object: ";
  SurfaceMesh mesh;
  try {
    mesh = o.recipe.empty() ? read_mesh(o.mesh_path)
                            : make_procedural(o.recipe, o.params, o.resolution).mesh;
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
  const Eigen::Matrix3d rotation = o.rotation.normalized().toRotationMatrix();
  for (auto& v : mesh.vertices) v = rotation * (o.scale * v);
  if (o.wrap_alpha > 0) {
    try {
      mesh = alpha_wrap(mesh, o.wrap_alpha, o.wrap_offset);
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
  return mesh;
}

}  // namespace cagebench
