// Reads a mesh with the installed library and prints its face count and whether it is solid.
#include <cagebench/mesh/check.hpp>
#include <cagebench/mesh/io.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const cagebench::SurfaceMesh mesh = cagebench::read_mesh(argv[1]);
  const cagebench::MeshReport report = cagebench::analyze_mesh(mesh);
  std::cout << report.faces << (cagebench::is_solid_surface(report) ? " solid" : " not-solid") << '\n';
  return 0;
}
