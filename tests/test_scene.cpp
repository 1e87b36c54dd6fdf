// Scene and suite files: the packaged ones load; every kind of mistake is reported with the exact
// field path; the object mesh comes out in metres, scaled and posed.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace cagebench {
namespace {

namespace fs = std::filesystem;

const fs::path kScenes = fs::path(CAGEBENCH_SOURCE_DIR) / "scenes";

bool is_suite(const fs::path& p) {
  return p.filename().string().ends_with(".suite.json");
}

std::vector<fs::path> scene_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kScenes))
    if (entry.path().extension() == ".json" && !is_suite(entry.path()))
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("cagebench_scene_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// The message of the InputError `f` throws (fails when it throws nothing or something else).
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

TEST(SceneFiles, EveryPackagedSceneLoads) {
  const auto files = scene_files();
  std::set<std::string> names;
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const Scene scene = load_scene(file.string());
    EXPECT_EQ(scene.name, file.stem().string());
    EXPECT_FALSE(scene.grippers.empty());
    EXPECT_TRUE(scene.features.necks || scene.features.forks || scene.features.handles);
    names.insert(scene.name);
    if (!scene.object.recipe.empty()) {  // procedural scenes: the solid surface of the recipe
      const SurfaceMesh mesh = scene_object_mesh(scene);
      EXPECT_TRUE(is_solid_surface(analyze_mesh(mesh)));
    }
  }
  for (const char* required : {"dumbbell", "goblet", "queen", "table", "monitor", "mug", "torus",
                               "bottle", "bear", "cow", "elephant"})
    EXPECT_TRUE(names.count(required)) << required;
  // Every recipe has a scene.
  for (const auto& recipe : procedural_recipes()) EXPECT_TRUE(names.count(recipe)) << recipe;
}

TEST(SceneFiles, PackagedSuiteLoadsItsScenes) {
  const Suite suite = load_suite((kScenes / "default.suite.json").string());
  EXPECT_EQ(suite.name, "default");
  EXPECT_EQ(suite.scenes.size(), scene_files().size());
  ASSERT_FALSE(suite.stages.empty());
  for (const auto& stage : suite.stages)
    EXPECT_NE(std::find(suite_stages().begin(), suite_stages().end(), stage), suite_stages().end())
        << stage;
}

TEST(SceneFiles, SuiteStageOptionsAreRead) {
  const Suite paper = load_suite((kScenes / "paper.suite.json").string());
  EXPECT_EQ(paper.synthesis.methods,
            (std::vector<SynthesisMethod>{SynthesisMethod::kRegion, SynthesisMethod::kLoop}));
  EXPECT_EQ(paper.synthesis.seeds, 3);
  EXPECT_EQ(paper.synthesis.time_limit, 10);    // the default
  EXPECT_EQ(paper.synthesis.max_attempts, 0u);  // the default: no bound
  const Suite wild = load_suite((kScenes / "wild.suite.json").string());
  EXPECT_EQ(wild.synthesis.max_attempts, 200u);
  EXPECT_EQ(wild.synthesis.time_limit, 120);
  EXPECT_EQ(paper.synthesis.scenes,
            (std::vector<std::string>{"queen", "monitor_two_hands", "bear_synth"}));
  EXPECT_EQ(paper.escape.trials, 8);
  EXPECT_EQ(paper.escape.deformable_trials, 2);
  EXPECT_TRUE(stage_runs_on(paper.escape.scenes, "queen"));
  EXPECT_FALSE(stage_runs_on(paper.escape.scenes, "bear"));
  EXPECT_TRUE(stage_runs_on({}, "bear"));
  // Defaults without the keys.
  const Suite quick_defaults = load_suite((kScenes / "default.suite.json").string());
  EXPECT_EQ(quick_defaults.escape.sim_time, 1.0);
  EXPECT_TRUE(quick_defaults.escape.control);
}

TEST(SceneFiles, BearIsFortyCentimetresTall) {
  const Scene scene = load_scene((kScenes / "bear.json").string());
  EXPECT_EQ(scene.object.mesh, "packaged:bear.off");
  const SurfaceMesh mesh = scene_object_mesh(scene);
  const Box box = bounding_box(mesh);
  EXPECT_NEAR(box.size().z(), 0.4, 1e-9);
  EXPECT_NEAR(box.min.z(), 0, 1e-12);
  EXPECT_NEAR(box.center().x(), 0, 1e-12);
  EXPECT_NEAR(box.center().y(), 0, 1e-12);
  // The raw mesh is 1.67104 tall along y; the scene keeps its proportions.
  const Box raw = bounding_box(read_mesh(scene.object.mesh_path));
  EXPECT_NEAR(box.size().x(), raw.size().x() * 0.4 / raw.size().y(), 1e-9);
  EXPECT_TRUE(is_solid_surface(analyze_mesh(mesh)));
}

TEST(SceneFiles, SizesOfTheRealMeshesAreSensible) {
  for (const char* name : {"cow", "elephant"}) {
    const SurfaceMesh mesh =
        scene_object_mesh(load_scene((kScenes / (std::string(name) + ".json")).string()));
    const Box box = bounding_box(mesh);
    EXPECT_GE(box.size().maxCoeff(), 0.3) << name;
    EXPECT_LE(box.size().maxCoeff(), 0.5) << name;
    EXPECT_NEAR(box.min.z(), 0, 1e-12) << name;
    EXPECT_TRUE(is_solid_surface(analyze_mesh(mesh))) << name;  // the cow through its wrap
  }
}

TEST(SceneFiles, WrapMakesOverlappingPartsOneSolid) {
  // Two overlapping cubes as separate closed parts: self-intersecting until wrapped.
  SurfaceMesh parts;
  for (const Vec3& corner : {Vec3(0, 0, 0), Vec3(0.05, 0.05, 0.05)}) {
    const int base = static_cast<int>(parts.vertices.size());
    for (int i = 0; i < 8; ++i)
      parts.vertices.push_back(corner + 0.1 * Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      parts.faces.push_back({base + q[0], base + q[1], base + q[2]});
      parts.faces.push_back({base + q[0], base + q[2], base + q[3]});
    }
  }
  ASSERT_TRUE(analyze_mesh(parts).self_intersecting);
  TempDir dir;
  write_mesh((dir.path() / "parts.off").string(), parts);
  const std::string path =
      dir.write("wrapped.json",
                R"({"object": {"mesh": "parts.off", "wrap": {"alpha": 0.01, "offset": 0.0005}}})");
  const Scene scene = load_scene(path);
  EXPECT_EQ(scene.object.wrap_alpha, 0.01);
  const SurfaceMesh mesh = scene_object_mesh(scene);
  const MeshReport report = analyze_mesh(mesh);
  EXPECT_TRUE(is_solid_surface(report));
  EXPECT_EQ(report.components, 1u);
  const double union_volume = 2 * 0.001 - 0.05 * 0.05 * 0.05;
  EXPECT_NEAR(report.volume, union_volume, 0.05 * union_volume);
  EXPECT_EQ(load_scene(dir.write("w2.json",
                                 R"({"object": {"mesh": "parts.off", "wrap": {"alpha": 0.03}}})"))
                .object.wrap_offset,
            0.001);
}

TEST(SceneFiles, DefaultsAndPose) {
  TempDir dir;
  const std::string path = dir.write("plain.json", R"({"object": {"recipe": "dumbbell"}})");
  const Scene scene = load_scene(path);
  EXPECT_EQ(scene.name, "plain");
  EXPECT_EQ(scene.object.scale, 1);
  EXPECT_EQ(scene.grippers.size(), 1u);
  EXPECT_EQ(scene.grippers[0].kind, "pr2");
  EXPECT_EQ(scene.grippers[0].hands, 1);
  EXPECT_TRUE(scene.features.necks && scene.features.forks);
  EXPECT_FALSE(scene.features.d.has_value());
  EXPECT_EQ(scene.seed, 0u);
  const Box plain = bounding_box(scene_object_mesh(scene));

  // Scale 2, a quarter turn about y (z goes to x), then a shift.
  const std::string posed = dir.write("posed.json", R"({
    "name": "lying", "seed": 7,
    "object": {"recipe": "dumbbell", "params": {"L": 0.2}, "resolution": 32, "scale": 2,
               "pose": {"translation": [1, 2, 3], "rotation": {"axis": [0, 1, 0], "degrees": 90}}},
    "grippers": [{"kind": "pr2", "hands": 2}],
    "features": {"find": ["necks"], "d": 0.01, "cell_size": 0.002}})");
  const Scene s = load_scene(posed);
  EXPECT_EQ(s.name, "lying");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.object.params.at("L"), 0.2);
  EXPECT_EQ(s.object.resolution, 32);
  EXPECT_EQ(s.grippers[0].hands, 2);
  EXPECT_TRUE(s.features.necks);
  EXPECT_FALSE(s.features.forks);
  EXPECT_EQ(*s.features.d, 0.01);
  EXPECT_EQ(*s.features.cell_size, 0.002);
  const Box box = bounding_box(scene_object_mesh(s));
  const double height = 2 * (4 * 0.05 + 0.2);  // scaled dumbbell length, now along x
  EXPECT_NEAR(box.size().x(), height, 1e-9);
  EXPECT_NEAR(box.max.x(), 1 + height, 1e-9);  // z in [0, h] maps to x in [0, h]
  EXPECT_NEAR(box.center().y(), 2, 1e-9);
  EXPECT_NEAR(box.center().z(), 3, 1e-9);
  EXPECT_GT(plain.size().z(), plain.size().x());

  // The same turn as a quaternion [w, x, y, z].
  const double h = std::sqrt(0.5);
  const std::string quat = dir.write("quat.json", R"({"object": {"recipe": "dumbbell", "pose":
      {"rotation": {"quaternion": [)" + std::to_string(h) +
                                                      ", 0, " + std::to_string(h) + R"(, 0]}}}})");
  const Box qbox = bounding_box(scene_object_mesh(load_scene(quat)));
  EXPECT_NEAR(qbox.size().x(), plain.size().z(), 1e-6);
}

TEST(SceneFiles, MeshPathsAreRelativeToTheSceneFile) {
  TempDir dir;
  const ProceduralObject torus = make_procedural("torus", {}, 16);
  write_mesh((dir.path() / "meshes" / "ring.off").string(), torus.mesh);
  const std::string path =
      dir.write("scenes/ring.json", R"({"object": {"mesh": "../meshes/ring.off", "scale": 10}})");
  const Scene scene = load_scene(path);
  EXPECT_TRUE(fs::equivalent(scene.object.mesh_path, dir.path() / "meshes" / "ring.off"));
  const Box box = bounding_box(scene_object_mesh(scene));
  EXPECT_NEAR(box.size().x(), 10 * bounding_box(torus.mesh).size().x(), 1e-9);

  const std::string suite = dir.write("all.suite.json", R"({"scenes": ["scenes/ring.json",
      {"name": "inline", "object": {"mesh": "meshes/ring.off"}}], "stages": ["loops", "features"]})");
  const Suite s = load_suite(suite);
  EXPECT_EQ(s.name, "all");
  ASSERT_EQ(s.scenes.size(), 2u);
  EXPECT_EQ(s.scenes[0].name, "ring");
  EXPECT_EQ(s.scenes[1].name, "inline");
  EXPECT_TRUE(fs::equivalent(s.scenes[1].object.mesh_path, dir.path() / "meshes" / "ring.off"));
  EXPECT_EQ(s.stages, (std::vector<std::string>{"loops", "features"}));
}

struct BadScene {
  std::string json;
  std::string message;  // expected after "<file>: "
};

// A box from (0, 0, 0) to `size`, closed and outward.
SurfaceMesh box_mesh(const Vec3& size) {
  SurfaceMesh box;
  for (int i = 0; i < 8; ++i)
    box.vertices.push_back(Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1).cwiseProduct(size));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    box.faces.push_back({q[0], q[1], q[2]});
    box.faces.push_back({q[0], q[2], q[3]});
  }
  return box;
}

void expect_relative(double value, double expected) {
  EXPECT_NEAR(value, expected, 1e-9 * std::abs(expected)) << "expected " << expected;
}

TEST(SceneFiles, UnitsAndFitGiveTheSizes) {
  TempDir dir;
  const Vec3 raw(20, 30, 40);  // a box in centimetres, say
  write_mesh((dir.path() / "box.off").string(), box_mesh(raw));
  auto size = [&](const std::string& object) {
    const std::string path =
        dir.write("s.json", R"({"object": {"mesh": "box.off", )" + object + "}}");
    return bounding_box(scene_object_mesh(load_scene(path))).size();
  };
  for (const auto& [units, metres] : std::vector<std::pair<std::string, double>>{
           {"m", 1}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254}}) {
    SCOPED_TRACE(units);
    const Vec3 s = size(R"("units": ")" + units + "\"");
    for (int k = 0; k < 3; ++k) expect_relative(s[k], metres * raw[k]);
  }
  // Units and scale multiply.
  const Vec3 inches = size(R"("units": "in", "scale": 2)");
  for (int k = 0; k < 3; ++k) expect_relative(inches[k], 2 * 0.0254 * raw[k]);
  // Height is the extent along z after the rotation; the proportions stay.
  const Vec3 tall = size(R"("fit": {"height": 0.3})");
  expect_relative(tall.z(), 0.3);
  expect_relative(tall.x(), 0.3 * raw.x() / raw.z());
  const Vec3 lying = size(R"("fit": {"height": 0.3},
      "pose": {"rotation": {"axis": [0, 1, 0], "degrees": 90}})");  // z becomes x
  expect_relative(lying.z(), 0.3);
  expect_relative(lying.x(), 0.3 * raw.z() / raw.x());
  const Vec3 diagonal = size(R"("fit": {"diagonal": 0.5})");
  expect_relative(diagonal.norm(), 0.5);
  expect_relative(diagonal.y(), 0.5 * raw.y() / raw.norm());
  // Fitting a recipe works the same way.
  const std::string recipe = dir.write("r.json", R"({"object": {"recipe": "dumbbell",
      "fit": {"height": 1.5}, "align": "base"}})");
  expect_relative(bounding_box(scene_object_mesh(load_scene(recipe))).size().z(), 1.5);
  // A flat object has no height to fit (read as it is, since it is wrapped after the fit).
  write_mesh((dir.path() / "flat.off").string(), box_mesh(Vec3(1, 1, 0)));
  const std::string flat_scene = dir.write("flat.json", R"({"object": {"mesh": "flat.off",
      "wrap": {"alpha": 0.1}, "fit": {"height": 1}}})");
  const std::string message = input_error([&] { scene_object_mesh(load_scene(flat_scene)); });
  EXPECT_EQ(message.rfind(flat_scene + ": object.fit: the object has no height", 0), 0u) << message;
}

TEST(SceneFiles, RepairKeysGiveTheIntakeOptions) {
  TempDir dir;
  write_mesh((dir.path() / "box.off").string(), box_mesh(Vec3(1, 2, 3)));
  auto intake = [&](const std::string& keys) {
    const std::string path = dir.write("s.json", R"({"object": {"mesh": "box.off")" + keys + "}}");
    return load_scene(path).object.intake;
  };
  EXPECT_EQ(intake("").repair, RepairMode::kAuto);
  EXPECT_EQ(intake("").repair_tolerance, kDefaultRepairTolerance);
  EXPECT_EQ(intake(R"(, "repair": "auto")").repair, RepairMode::kAuto);
  EXPECT_EQ(intake(R"(, "repair": true)").repair, RepairMode::kAlways);
  EXPECT_EQ(intake(R"(, "repair": false)").repair, RepairMode::kNever);
  EXPECT_EQ(intake(R"(, "repair_tolerance": 0.05)").repair_tolerance, 0.05);
  // A solid box comes in as it is, its format recorded.
  const SceneObjectMesh object =
      scene_object(load_scene(dir.write("k.json", R"({"object": {"mesh": "box.off"}})")));
  EXPECT_EQ(object.intake.kind, IntakeKind::kAsIs);
  EXPECT_EQ(object.intake.format, "off");
  EXPECT_EQ(object.mesh.faces.size(), 12u);
  // An open box with "repair": false is refused, naming the scene file and the mesh.
  SurfaceMesh open = box_mesh(Vec3(1, 1, 1));
  open.faces.resize(10);
  write_mesh((dir.path() / "open.off").string(), open);
  const std::string refused =
      dir.write("open.json", R"({"object": {"mesh": "open.off", "repair": false}})");
  try {
    scene_object(load_scene(refused));
    ADD_FAILURE() << "not refused";
  } catch (const IntakeRefused& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(refused + ": object: ", 0), 0u) << message;
    EXPECT_NE(message.find("open.off"), std::string::npos) << message;
  }
}

// a/b.off, a/c/d.off, e.obj, Z.off, notes.txt and a hidden folder, under `root`.
void write_object_tree(const TempDir& dir) {
  const SurfaceMesh box = box_mesh(Vec3(1, 1, 1));
  for (const char* file : {"a/b.off", "a/c/d.off", "e.obj", "Z.off", ".hidden/h.off"}) {
    fs::create_directories((dir.path() / "models" / file).parent_path());
    write_mesh((dir.path() / "models" / file).string(), box);
  }
  dir.write("models/notes.txt", "not a mesh\n");
}

std::vector<std::string> relative_paths(const std::vector<GlobMatch>& matches) {
  std::vector<std::string> paths;
  for (const GlobMatch& m : matches) paths.push_back(m.relative);
  return paths;
}

std::vector<std::string> scene_names(const Suite& suite) {
  std::vector<std::string> names;
  for (const Scene& s : suite.scenes) names.push_back(s.name);
  return names;
}

TEST(SceneFiles, GlobsMatchFilesSortedByPath) {
  TempDir dir;
  write_object_tree(dir);
  const std::string base = dir.path().string();
  using Paths = std::vector<std::string>;
  EXPECT_EQ(relative_paths(glob_files("models/**/*.off", base)),
            (Paths{"Z.off", "a/b.off", "a/c/d.off"}));  // byte order: 'Z' before 'a'
  EXPECT_EQ(relative_paths(glob_files("models/**", base)),
            (Paths{"Z.off", "a/b.off", "a/c/d.off", "e.obj", "notes.txt"}));
  // "**" matches zero folders as well as several.
  EXPECT_EQ(relative_paths(glob_files("models/a/**/*.off", base)), (Paths{"b.off", "c/d.off"}));
  EXPECT_EQ(relative_paths(glob_files("models/**/e.obj", base)), (Paths{"e.obj"}));
  EXPECT_EQ(relative_paths(glob_files("models/*/*.off", base)), (Paths{"a/b.off"}));
  EXPECT_EQ(relative_paths(glob_files("models/?.o*", base)), (Paths{"Z.off", "e.obj"}));
  EXPECT_EQ(relative_paths(glob_files("models/a/c/d.off", base)), (Paths{"d.off"}));
  EXPECT_EQ(relative_paths(glob_files("models/.hidden/*.off", base)), (Paths{"h.off"}));
  EXPECT_EQ(relative_paths(glob_files("m*/a/*.off", base)), (Paths{"models/a/b.off"}));
  EXPECT_EQ(relative_paths(glob_files(base + "/models/*.obj", "/elsewhere")), (Paths{"e.obj"}));
  EXPECT_TRUE(glob_files("models/**/*.stl", base).empty());
  EXPECT_TRUE(glob_files("nothing/*.off", base).empty());
  EXPECT_TRUE(glob_files("models/a", base).empty());  // a folder, not a file
  EXPECT_EQ(glob_files("models/*.obj", base).at(0).path, (dir.path() / "models/e.obj").string());
  EXPECT_NE(input_error([&] { glob_files("models/a**/*.off", base); }).find("whole path component"),
            std::string::npos);
  EXPECT_EQ(globbed_scene_name("a/c/d.off"), "a__c__d");
  EXPECT_EQ(globbed_scene_name("e.obj"), "e");
  EXPECT_EQ(globbed_scene_name("v1.2/noext"), "v1.2__noext");
  EXPECT_EQ(globbed_scene_name("x.tar.gz"), "x.tar");
}

TEST(SceneFiles, SuiteObjectsBecomeScenesNamedAfterTheirPaths) {
  TempDir dir;
  write_object_tree(dir);
  const std::string path = dir.write("folder.suite.json", R"({
    "scenes": [{"name": "dumbbell", "object": {"recipe": "dumbbell"}}],
    "objects": [{"glob": "models/**/*.off", "units": "cm", "repair": false, "seed": 4,
                 "grippers": [{"kind": "pr2", "hands": 2}], "features": {"find": ["necks"]}},
                {"glob": "models/*.obj", "fit": {"height": 0.2}, "align": "base"}],
    "synthesis": {"scenes": ["a__c__d"]}})");
  const Suite suite = load_suite(path);
  EXPECT_EQ(scene_names(suite),
            (std::vector<std::string>{"dumbbell", "Z", "a__b", "a__c__d", "e"}));
  const Scene& d = suite.scenes[3];
  EXPECT_EQ(d.file, path);
  EXPECT_EQ(d.object.mesh, "a/c/d.off");
  EXPECT_TRUE(fs::equivalent(d.object.mesh_path, dir.path() / "models/a/c/d.off"));
  EXPECT_EQ(d.object.units, 0.01);
  EXPECT_EQ(d.object.intake.repair, RepairMode::kNever);
  EXPECT_EQ(d.seed, 4u);
  EXPECT_EQ(d.grippers.at(0).hands, 2);
  EXPECT_FALSE(d.features.forks);
  const Scene& e = suite.scenes[4];
  ASSERT_TRUE(e.object.fit.has_value());
  EXPECT_EQ(e.object.align, "base");
  EXPECT_EQ(e.seed, 0u);
  expect_relative(bounding_box(scene_object_mesh(e)).size().z(), 0.2);
  EXPECT_EQ(suite.synthesis.scenes, (std::vector<std::string>{"a__c__d"}));
  // "objects" alone is a suite.
  const Suite only =
      load_suite(dir.write("only.suite.json", R"({"objects": [{"glob": "models/a/**/*.off"}]})"));
  EXPECT_EQ(scene_names(only), (std::vector<std::string>{"b", "c__d"}));
}

TEST(SceneFiles, SuiteObjectMistakesNameTheExactField) {
  TempDir dir;
  write_object_tree(dir);
  const SurfaceMesh box = box_mesh(Vec3(1, 1, 1));
  write_mesh((dir.path() / "models/a/b.obj").string(), box);
  write_mesh((dir.path() / "models/a__b.off").string(), box);
  const std::vector<BadScene> cases{
      {R"({"objects": [{"glob": "models/**/*.stl"}]})",
       "objects[0].glob: no file matches \"models/**/*.stl\""},
      {R"({"objects": [{"glob": "models/x**/*.off"}]})",
       "objects[0].glob: \"**\" must be a whole path component (got \"x**\")"},
      {R"({"objects": []})", "objects: expected a non-empty array"},
      {R"({"objects": [{"units": "cm"}]})", "objects[0].glob: missing"},
      {R"({"objects": [{"glob": "models/*.obj", "name": "x"}]})", "objects[0].name: unknown key"},
      {R"({"objects": [{"glob": "models/*.obj", "mesh": "e.obj"}]})",
       "objects[0].mesh: unknown key"},
      {R"({"objects": [{"glob": "models/*.obj", "fit": {"height": 1}, "scale": 2}]})",
       "objects[0].fit: \"fit\" and \"scale\" exclude each other"},
      {R"({"objects": [{"glob": "models/*.obj", "seed": -1}]})",
       "objects[0].seed: expected an integer in [0, 2^63 - 1], got -1"},
      {R"({"objects": [{"glob": "models/a/*"}]})",
       "objects[0]: scene name \"b\" (b.off) already used by objects[0] (b.obj)"},
      {R"({"objects": [{"glob": "models/**/*.off"}]})",
       "objects[0]: scene name \"a__b\" (a__b.off) already used by objects[0] (a/b.off)"},
      {R"({"scenes": [{"name": "e", "object": {"recipe": "mug"}}], "objects": [{"glob": "models/*.obj"}]})",
       "objects[0]: scene name \"e\" (e.obj) already used by scenes[0]"},
      {R"({"name": "x"})", "scenes: missing (give \"scenes\", \"objects\" or both)"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir.write("bad" + std::to_string(i) + ".suite.json", cases[i].json);
    const std::string message = input_error([&] { load_suite(path); });
    EXPECT_EQ(message.rfind(path + ": " + cases[i].message, 0), 0u)
        << "got: " << message << "\nwanted: " << path << ": " << cases[i].message;
  }
}

TEST(SceneFiles, MistakesNameTheExactField) {
  const std::vector<BadScene> cases{
      {R"({"object": {"recipe": "dumbbell", "scale": -1}})",
       "object.scale: expected a number in (0, 1e6]"},
      {R"({"object": {"recipe": "dumbbell", "scale": "big"}})",
       "object.scale: expected a number in (0, 1e6]"},
      {R"({"object": {"recipe": "dumbbell", "scale": "x"}})",
       "object.scale: expected a number in (0, 1e6]"},
      {R"({"object": {"recipe": "dumbbell", "scale": 1e400}})",
       "not valid JSON (number overflow parsing '1e400')"},
      {R"({"object": {"recipe": "dumbbell", "pose": {"translation": [0, 0, -1e400]}}})",
       "not valid JSON (number overflow parsing '-1e400')"},
      {R"({"object": {"recipe": "dumbbell"}, "seed": 18446744073709551615})",
       "seed: expected an integer in [0, 2^63 - 1], got 18446744073709551615"},
      {R"({"object": {"recipe": "dumbbell"}, "seed": 9223372036854775808})",
       "seed: expected an integer in [0, 2^63 - 1], got 9223372036854775808"},
      {R"({"object": {"recipe": "dumbbell"}, "seed": 1e30})",
       "seed: expected an integer in [0, 2^63 - 1], got 1e+30"},
      {R"({"object": {"recipe": "dumbbell", "resolution": 2.5}})",
       "object.resolution: expected 0 or an integer in [8, 1024], got 2.5"},
      {R"({"object": {"recipe": "dumbbell", "resolution": "64"}})",
       "object.resolution: expected 0 or an integer in [8, 1024], got \"64\""},
      {R"({"object": {"recipe": "dumbbell", "scal": 1}})", "object.scal: unknown key"},
      {R"({"objct": {"recipe": "dumbbell"}})", "objct: unknown key"},
      {R"({"name": "x"})", "object: missing"},
      {R"({"object": {"recipe": "teapot"}})", "object.recipe: expected one of"},
      {R"({"object": {"recipe": "dumbbell", "params": {"Q": 1}}})",
       "object.params.Q: unknown parameter of recipe dumbbell"},
      {R"({"object": {"recipe": "dumbbell", "params": {"R": "wide"}}})",
       "object.params.R: expected a number"},
      {R"({"object": {"recipe": "dumbbell", "resolution": 3}})",
       "object.resolution: expected 0 or an integer in [8, 1024], got 3"},
      {R"({"object": {"recipe": "dumbbell", "mesh": "a.off"}})",
       "object: give exactly one of \"recipe\" and \"mesh\""},
      {R"({"object": {}})", "object: give exactly one of \"recipe\" and \"mesh\""},
      {R"({"object": {"mesh": "no/such/file.off"}})", "object.mesh: file not found"},
      {R"({"object": {"mesh": "packaged:no_such_mesh.off"}})",
       "object.mesh: packaged mesh no_such_mesh.off"},
      {R"({"object": {"mesh": "x.off", "params": {}}})",
       "object.params: only for a \"recipe\" object"},
      {R"({"object": {"recipe": "dumbbell", "align": "top"}})", "object.align: expected one of"},
      {R"({"object": {"recipe": "dumbbell", "pose": {"translation": [1, 2]}}})",
       "object.pose.translation: expected 3 numbers"},
      {R"({"object": {"recipe": "dumbbell", "pose": {"translation": [1, 2, "z"]}}})",
       "object.pose.translation[2]: expected a number"},
      {R"({"object": {"recipe": "dumbbell", "pose": {"rotation": {"axis": [0, 0, 0], "degrees": 5}}}})",
       "object.pose.rotation.axis: expected a non-zero vector"},
      {R"({"object": {"recipe": "dumbbell", "pose": {"rotation": {"axis": [0, 0, 1]}}}})",
       "object.pose.rotation.degrees: missing"},
      {R"({"object": {"recipe": "dumbbell", "pose": {"rotation": {"quaternion": [1, 0, 0]}}}})",
       "object.pose.rotation.quaternion: expected 4 numbers"},
      {R"({"object": {"recipe": "dumbbell", "pose": {"rotation": {"angle": 3}}}})",
       "object.pose.rotation.angle: unknown key"},
      {R"({"object": {"recipe": "dumbbell"}, "grippers": []})",
       "grippers: expected a non-empty array"},
      {R"({"object": {"recipe": "dumbbell"}, "grippers": [{"kind": "pr2"}, {"kind": "pr2", "hands": 3}]})",
       "grippers[1].hands: expected an integer in [1, 2], got 3"},
      {R"({"object": {"recipe": "dumbbell"}, "grippers": [{"kind": "claw"}]})",
       "grippers[0].kind: expected one of \"pr2\""},
      {R"({"object": {"recipe": "dumbbell"}, "grippers": [{"kind": "file"}]})",
       "grippers[0].description: missing"},
      {R"({"object": {"recipe": "dumbbell"}, "grippers": [{"kind": "file", "description": "no.json"}]})",
       "grippers[0].description: no gripper description file"},
      {R"({"object": {"recipe": "dumbbell"}, "grippers": [{"kind": "pr2", "description": "a.json"}]})",
       "grippers[0].description: only for kind \"file\""},
      {R"({"object": {"recipe": "dumbbell"}, "features": {"find": ["necks", "nacks"]}})",
       "features.find[1]: expected one of \"necks\", \"forks\""},
      {R"({"object": {"recipe": "dumbbell"}, "features": {"find": ["necks", "necks"]}})",
       "features.find[1]: \"necks\" listed twice"},
      {R"({"object": {"recipe": "dumbbell"}, "features": {"d": 0}})",
       "features.d: expected a number in (0, 1e6]"},
      {R"({"object": {"recipe": "dumbbell"}, "seed": 1.5})",
       "seed: expected an integer in [0, 2^63 - 1], got 1.5"},
      {R"({"object": {"recipe": "dumbbell"}, "seed": -1})",
       "seed: expected an integer in [0, 2^63 - 1], got -1"},
      {R"({"object": {"recipe": "dumbbell", "wrap": {"offset": 0.001}}})",
       "object.wrap.alpha: missing"},
      {R"({"object": {"recipe": "dumbbell", "wrap": {"alpha": -1}}})",
       "object.wrap.alpha: expected a number in (0, 1e6]"},
      {R"({"object": {"recipe": "dumbbell", "fit": {"height": 0.3}, "scale": 2}})",
       "object.fit: \"fit\" and \"scale\" exclude each other (fit sets the size)"},
      {R"({"object": {"recipe": "dumbbell", "units": "cm", "fit": {"height": 0.3}}})",
       "object.fit: \"fit\" and \"units\" exclude each other (fit sets the size)"},
      {R"({"object": {"recipe": "dumbbell", "fit": {"height": 0.3, "diagonal": 1}}})",
       "object.fit: give exactly one of \"height\" and \"diagonal\""},
      {R"({"object": {"recipe": "dumbbell", "fit": {}}})",
       "object.fit: give exactly one of \"height\" and \"diagonal\""},
      {R"({"object": {"recipe": "dumbbell", "fit": {"width": 1}}})",
       "object.fit.width: unknown key"},
      {R"({"object": {"recipe": "dumbbell", "fit": {"height": 0}}})",
       "object.fit.height: expected a number in (0, 1e6]"},
      {R"({"object": {"recipe": "dumbbell", "units": "ft"}})",
       "object.units: expected one of \"m\", \"cm\", \"mm\", \"in\""},
      {R"({"object": {"recipe": "dumbbell", "repair": false}})",
       "object.repair: only for a \"mesh\" object"},
      {R"({"object": {"mesh": "m.off", "repair": "sometimes"}})",
       "object.repair: expected \"auto\", true or false"},
      {R"({"object": {"mesh": "m.off", "repair": 1}})",
       "object.repair: expected \"auto\", true or false"},
      {R"({"object": {"mesh": "m.off", "repair_tolerance": 1}})",
       "object.repair_tolerance: expected a number in (0, 1)"},
      {R"({"object": {"mesh": "m.off", "repair_tolerance": 0}})",
       "object.repair_tolerance: expected a number in (0, 1)"},
      {R"({"object": {"mesh": "m.off", "wrap": {"alpha": 0.01}, "repair": true}})",
       "object.repair: not with \"wrap\" (the wrap makes the surface solid)"},
      {R"([1, 2])", "expected an object"},
      {R"({"object": )", "not valid JSON"},
  };
  TempDir dir;
  write_mesh((dir.path() / "m.off").string(), make_procedural("torus", {}, 16).mesh);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir.write("bad" + std::to_string(i) + ".json", cases[i].json);
    const std::string message = input_error([&] { load_scene(path); });
    EXPECT_EQ(message.rfind(path + ": " + cases[i].message, 0), 0u)
        << "got: " << message << "\nwanted: " << path << ": " << cases[i].message;
  }
}

TEST(SceneFiles, SuiteMistakesNameTheExactField) {
  TempDir dir;
  dir.write("ok.json", R"({"object": {"recipe": "torus"}})");
  const std::vector<BadScene> cases{
      {R"({"scenes": ["ok.json", {"name": "b", "object": {"recipe": "mug"}}, {"object": {"recipe": "torus", "scale": 0}}]})",
       "scenes[2].object.scale: expected a number in (0, 1e6]"},
      {R"({"scenes": ["missing.json"]})", "scenes[0]: file not found"},
      {R"({"scenes": [3]})", "scenes[0]: expected a scene file name or an inline scene object"},
      {R"({"scenes": []})", "scenes: expected a non-empty array"},
      {R"({"stages": ["features"]})", "scenes: missing"},
      {R"({"scenes": ["ok.json"], "stages": ["features", "dance"]})", "stages[1]: expected one of"},
      {R"({"scenes": ["ok.json"], "stages": ["loops", "loops"]})",
       "stages[1]: \"loops\" listed twice"},
      {R"({"scenes": ["ok.json"], "stage": ["loops"]})", "stage: unknown key"},
      {R"({"scenes": ["ok.json"], "synthesis": {"methods": ["region", "grid"]}})",
       "synthesis.methods[1]: expected one of \"region\", \"loop\""},
      {R"({"scenes": ["ok.json"], "synthesis": {"methods": ["loop", "loop"]}})",
       "synthesis.methods[1]: \"loop\" listed twice"},
      {R"({"scenes": ["ok.json"], "synthesis": {"time_limit": 0}})",
       "synthesis.time_limit: expected a number in (0, 3600], got 0"},
      {R"({"scenes": ["ok.json"], "synthesis": {"max_attempts": -1}})",
       "synthesis.max_attempts: expected an integer in [0, 10000000], got -1"},
      {R"({"scenes": ["ok.json", {"name": "ok", "object": {"recipe": "mug"}}]})",
       "scenes[1]: scene name \"ok\" already used by scenes[0]"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir.write("bad" + std::to_string(i) + ".suite.json", cases[i].json);
    const std::string message = input_error([&] { load_suite(path); });
    EXPECT_EQ(message.rfind(path + ": " + cases[i].message, 0), 0u)
        << "got: " << message << "\nwanted: " << path << ": " << cases[i].message;
  }
  // A mistake inside a listed scene file names that file.
  const std::string broken =
      dir.write("broken.json", R"({"object": {"recipe": "torus", "scale": -2}})");
  const std::string suite = dir.write("uses_broken.suite.json", R"({"scenes": ["broken.json"]})");
  EXPECT_EQ(input_error([&] { load_suite(suite); }),
            fs::path(broken).lexically_normal().string() +
                ": object.scale: expected a number in (0, 1e6], got -2");
}

// The examples in scenes/README.md are valid files.
TEST(SceneFiles, DocumentedExamplesLoad) {
  std::ifstream in(kScenes / "README.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  std::vector<std::string> blocks;
  for (std::size_t at = doc.find("```json\n"); at != std::string::npos;
       at = doc.find("```json\n", at)) {
    const std::size_t end = doc.find("```", at + 8);
    blocks.push_back(doc.substr(at + 8, end - at - 8));
    at = end + 3;
  }
  ASSERT_EQ(blocks.size(), 3u);
  TempDir dir;
  const std::string scene_path = dir.write("example.json", blocks[0]);
  const Scene scene = load_scene(scene_path);
  EXPECT_EQ(scene.object.recipe, "dumbbell");
  EXPECT_TRUE(is_solid_surface(analyze_mesh(scene_object_mesh(scene))));
  fs::copy_file(kScenes / "dumbbell.json", dir.path() / "dumbbell.json");
  const Suite suite = load_suite(dir.write("example.suite.json", blocks[1]));
  EXPECT_EQ(suite.scenes.size(), 2u);
  EXPECT_EQ(suite.stages, suite_stages());
  // The folder suite, over a folder of two models.
  const SurfaceMesh box = box_mesh(Vec3(10, 10, 20));
  for (const char* file : {"models/wood/c1.obj", "models/c2.obj"}) {
    fs::create_directories((dir.path() / file).parent_path());
    write_mesh((dir.path() / file).string(), box);
  }
  const Suite chairs = load_suite(dir.write("chairs.suite.json", blocks[2]));
  ASSERT_EQ(chairs.scenes.size(), 2u);
  EXPECT_EQ(chairs.scenes[0].name, "c2");
  EXPECT_EQ(chairs.scenes[1].name, "wood__c1");
  const Box c1 = bounding_box(scene_object_mesh(chairs.scenes[1]));
  expect_relative(c1.size().z(), 0.2);
  EXPECT_NEAR(c1.min.z(), 0, 1e-12);
}

TEST(SceneFiles, InvalidRecipeValuesNameTheSceneFile) {
  TempDir dir;
  const std::string path =
      dir.write("thick.json", R"({"object": {"recipe": "dumbbell", "params": {"r": 0.2}}})");
  const Scene scene = load_scene(path);
  const std::string message = input_error([&] { scene_object_mesh(scene); });
  EXPECT_EQ(message.rfind(path + ": object: dumbbell: r must be smaller than R", 0), 0u) << message;
}

}  // namespace
}  // namespace cagebench
