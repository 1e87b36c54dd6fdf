// Work done once and reused, or side by side, gives what the work done afresh gives: a caging
// loop's certificate with the paths' epsilons proven for an earlier candidate equals one
// computed from scratch; a mesh report kept by content is the report of that content; the neck
// and double-fork searches run together find what each finds alone; the loops command's loops,
// grown in parallel, are those grown one after the other, in the features' order.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_features.hpp"
#include "cagebench/certificate/caging_loops.hpp"
#include "cagebench/features/analysis.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cli_runner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>

namespace {

using namespace cagebench;

// The figures of two certificates of the same loop that depend on the paths' epsilons.
void expect_same_certificate(const Certificate& reused, const Certificate& fresh) {
  EXPECT_EQ(reused.verdict, fresh.verdict);
  EXPECT_EQ(reused.theorem, fresh.theorem);
  EXPECT_EQ(reused.reasons, fresh.reasons);
  ASSERT_EQ(reused.paths.size(), fresh.paths.size());
  for (std::size_t i = 0; i < fresh.paths.size(); ++i)
    EXPECT_EQ(reused.paths[i].epsilon, fresh.paths[i].epsilon) << "path " << i;
  EXPECT_EQ(reused.epsilon, fresh.epsilon);
  EXPECT_EQ(reused.epsilon_measured, fresh.epsilon_measured);
  EXPECT_EQ(reused.d, fresh.d);
}

TEST(RepeatedWork, ForkLoopCertificateEqualsOneComputedAfresh) {
  // The table's fork loop search refuses many candidates: all but the first are certified with
  // the epsilons proven for the first.
  const ProceduralObject table = make_procedural("table");
  const DoubleForkAnalysis forks = analyze_double_forks(table.mesh);
  ASSERT_FALSE(forks.forks.empty());
  const SurfaceGraph graph(table.mesh);
  const SurfaceQueries surface(table.mesh);
  const FeatureLoop loop = fork_caging_loop(graph, surface, forks.forks[0]);
  ASSERT_GT(loop.candidates, 1u);
  ASSERT_FALSE(loop.loop.tools.empty());
  expect_same_certificate(loop.certificate, verify_fork(surface, loop.loop, forks.forks[0]));
  EXPECT_GT(loop.certificate.epsilon, 0);
}

TEST(RepeatedWork, NeckLoopCertificateEqualsOneComputedAfresh) {
  const ProceduralObject dumbbell = make_procedural("dumbbell");
  const NeckReport necks = find_necks(dumbbell.mesh);
  ASSERT_EQ(necks.necks.size(), 1u);
  const SurfaceGraph graph(dumbbell.mesh);
  const SurfaceQueries surface(dumbbell.mesh);
  CagingLoopOptions options;
  options.shorten = false;  // the certificate of the grown loop itself, not of a shortened one
  const FeatureLoop loop = neck_caging_loop(graph, surface, necks.necks[0], options);
  ASSERT_TRUE(loop.found) << loop.reason;
  expect_same_certificate(loop.certificate, verify_neck(surface, loop.loop, necks.necks[0]));
}

void expect_same_report(const MeshReport& a, const MeshReport& b) {
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.boundary_edges, b.boundary_edges);
  EXPECT_EQ(a.closed, b.closed);
  EXPECT_EQ(a.self_intersecting, b.self_intersecting);
  EXPECT_EQ(a.volume, b.volume);
  EXPECT_EQ(a.bbox.min, b.bbox.min);
  EXPECT_EQ(a.bbox.max, b.bbox.max);
}

TEST(RepeatedWork, MeshReportIsTheReportOfTheMeshGiven) {
  const SurfaceMesh dumbbell = make_procedural("dumbbell").mesh;
  const MeshReport closed = analyze_mesh(dumbbell);
  ASSERT_TRUE(is_solid_surface(closed));

  SurfaceMesh open = dumbbell;
  open.faces.pop_back();
  const MeshReport opened = analyze_mesh(open);
  EXPECT_FALSE(opened.closed);
  EXPECT_EQ(opened.boundary_edges, 3u);
  EXPECT_EQ(opened.faces, closed.faces - 1);

  // One coordinate moved: another volume and box, never the report kept for the original.
  SurfaceMesh moved = dumbbell;
  const std::size_t top = static_cast<std::size_t>(
      std::max_element(moved.vertices.begin(), moved.vertices.end(),
                       [](const Vec3& a, const Vec3& b) { return a.z() < b.z(); }) -
      moved.vertices.begin());
  moved.vertices[top].z() += 0.01;
  const MeshReport raised = analyze_mesh(moved);
  EXPECT_GT(raised.volume, closed.volume);
  EXPECT_DOUBLE_EQ(raised.bbox.max.z(), closed.bbox.max.z() + 0.01);

  expect_same_report(analyze_mesh(dumbbell), closed);
  expect_same_report(analyze_mesh(open), opened);
}

TEST(RepeatedWork, NecksAndForksTogetherFindWhatEachFindsAlone) {
  const SurfaceMesh mesh = make_procedural("dumbbell").mesh;
  FeatureOptions both;
  both.forks_always = true;
  FeatureOptions necks_only;
  necks_only.forks = false;
  FeatureOptions forks_only;
  forks_only.necks = false;
  const FeatureAnalysis together = detect_features(mesh, both);
  const FeatureAnalysis necks = detect_features(mesh, necks_only);
  const FeatureAnalysis forks = detect_features(mesh, forks_only);
  ASSERT_TRUE(together.necks && together.forks && necks.necks && forks.forks);
  ASSERT_EQ(together.necks->necks.size(), 1u);
  ASSERT_EQ(together.necks->necks.size(), necks.necks->necks.size());
  EXPECT_EQ(together.necks->necks[0].path, necks.necks->necks[0].path);
  EXPECT_EQ(together.necks->necks[0].d, necks.necks->necks[0].d);
  EXPECT_EQ(together.necks->necks[0].epsilon, necks.necks->necks[0].epsilon);
  EXPECT_EQ(together.forks->skeleton.vertices, forks.forks->skeleton.vertices);
  EXPECT_EQ(together.forks->skeleton.edges, forks.forks->skeleton.edges);
  ASSERT_EQ(together.forks->forks.size(), forks.forks->forks.size());
  for (std::size_t i = 0; i < forks.forks->forks.size(); ++i) {
    EXPECT_EQ(together.forks->forks[i].d, forks.forks->forks[i].d);
    EXPECT_EQ(together.forks->forks[i].p, forks.forks->forks[i].p);
  }
}

TEST(RepeatedWork, TogetherTheNeckSearchsErrorIsTheOneReported) {
  // An open surface fails both searches; the neck search's error is reported, as when the
  // searches ran one after the other.
  SurfaceMesh open = make_procedural("dumbbell").mesh;
  open.faces.pop_back();
  FeatureOptions both;
  both.forks_always = true;
  try {
    detect_features(open, both);
    FAIL() << "an open surface was analysed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("neck detection input"));
  }
}

TEST(RepeatedWork, LoopsCommandReportsTheLoopsGrownOneAfterTheOther) {
  // The monitor's seven forks: the command grows their loops in parallel.
  const std::string scene_file = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/monitor.json";
  const auto r = cagebench::testing::run_cagebench("loops --json " + scene_file, 600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);

  const Scene scene = load_scene(scene_file);
  const SurfaceMesh mesh = scene_object_mesh(scene);
  const FeatureAnalysis a = detect_features(mesh, scene_feature_options(scene));
  ASSERT_TRUE(a.forks);
  ASSERT_GT(a.forks->forks.size(), 1u);
  ASSERT_EQ(j["loops"].size(), a.forks->forks.size());
  const SurfaceGraph graph(mesh);
  const SurfaceQueries surface(mesh);
  for (std::size_t k = 0; k < a.forks->forks.size(); ++k) {
    const FeatureLoop loop = fork_caging_loop(graph, surface, a.forks->forks[k]);
    const auto& entry = j["loops"][k];
    EXPECT_EQ(entry["kind"], "fork") << k;
    EXPECT_EQ(entry["feature_index"], k);
    EXPECT_EQ(entry["found"], loop.found) << k;
    EXPECT_EQ(entry["candidates"], loop.candidates) << k;
    EXPECT_EQ(entry["length"].get<double>(), loop.length) << k;
    EXPECT_EQ(entry["certificate"]["verdict"], loop.found ? "caged" : "undecided") << k;
  }
}

}  // namespace
