// Uses an installed cagebench through find_package: reads a mesh with cagebench::core, then
// builds the dumbbell recipe and synthesises a certified PR2 cage around its neck with
// cagebench::sim. Prints "FACES solid|not-solid caged|not-caged".
#include <cagebench/mesh/check.hpp>
#include <cagebench/mesh/io.hpp>
#include <cagebench/mesh/procedural.hpp>
#include <cagebench/robots/gripper.hpp>
#include <cagebench/sim/certified_synthesis.hpp>
#include <cagebench/sim/world.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const cagebench::SurfaceMesh mesh = cagebench::read_mesh(argv[1]);
  const cagebench::MeshReport report = cagebench::analyze_mesh(mesh);

  const cagebench::SurfaceMesh dumbbell =
      cagebench::make_procedural("dumbbell", {{"r", 0.008}}).mesh;
  const cagebench::GripperModel gripper =
      cagebench::load_gripper(cagebench::default_gripper_path());
  cagebench::FeatureSearch search;
  search.forks = false;
  const auto features = cagebench::detect_caging_features(dumbbell, search);
  cagebench::GripperWorld world(dumbbell, gripper);
  const cagebench::SurfaceQueries queries(dumbbell);
  const cagebench::CertifiedSynthesis synthesis = cagebench::region_certified_synthesis(
      world, queries, features, cagebench::SynthesisOptions{});

  std::cout << report.faces << (cagebench::is_solid_surface(report) ? " solid" : " not-solid")
            << (synthesis.certificate.caged() ? " caged" : " not-caged") << '\n';
  return 0;
}
