// Point clouds: every reader format gives back the points it was written with, malformed files
// are refused with one printable line naming the file, and a noisy cloud sampled from the
// dumbbell reconstructs into a solid whose neck matches the analytic bar radius and is caged.

#include "cagebench/base/error.hpp"
#include "cagebench/certificate/caging_loops.hpp"
#include "cagebench/features/necks.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/geometry/surface_sampling.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/point_cloud.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using cagebench::InputError;
using cagebench::PointCloud;
using cagebench::SurfaceMesh;
using cagebench::Vec3;

std::string temp_dir() {
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("cagebench_point_cloud_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = temp_dir() + "/" + name;
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// Points with values exact in float, so that every format holds them exactly.
const std::vector<Vec3>& known_points() {
  static const std::vector<Vec3> points{
      {0.5, -1.25, 2}, {3.75, 0, -0.125}, {-7, 8.5, 9.25}, {1024, -0.001953125, 0.0625}};
  return points;
}
const std::vector<Vec3>& known_normals() {
  static const std::vector<Vec3> normals{{0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {0.5, 0.5, 0}};
  return normals;
}

// Appends the bytes of a value, little- or big-endian.
template <class T>
void put(std::string& out, T value, bool big_endian) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big_endian) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

void expect_points(const PointCloud& cloud, bool normals, const std::string& what) {
  ASSERT_EQ(cloud.points.size(), known_points().size()) << what;
  for (std::size_t i = 0; i < cloud.points.size(); ++i)
    EXPECT_EQ(cloud.points[i], known_points()[i]) << what << " point " << i;
  if (!normals) {
    EXPECT_TRUE(cloud.normals.empty()) << what;
    return;
  }
  ASSERT_EQ(cloud.normals.size(), known_normals().size()) << what;
  for (std::size_t i = 0; i < cloud.normals.size(); ++i)
    EXPECT_EQ(cloud.normals[i], known_normals()[i]) << what << " normal " << i;
}

std::string xyz_text(bool normals) {
  std::ostringstream out;
  out.precision(17);
  for (std::size_t i = 0; i < known_points().size(); ++i) {
    const Vec3 &p = known_points()[i], &n = known_normals()[i];
    out << p.x() << ' ' << p.y() << '\t' << p.z();
    if (normals) out << ' ' << n.x() << ' ' << n.y() << ' ' << n.z();
    out << (i == 1 ? "   # a comment\r\n" : "\n");
  }
  return out.str();
}

TEST(PointCloudRead, XyzAndPtsRoundTrip) {
  expect_points(cagebench::read_point_cloud(write_file("plain.xyz", xyz_text(false))), false,
                "xyz");
  expect_points(cagebench::read_point_cloud(
                    write_file("normals.xyz", "# scanner output\n\n" + xyz_text(true))),
                true, "xyz with normals");
  // A leading count line, as some scanners write.
  expect_points(cagebench::read_point_cloud(write_file("counted.pts", "4\n" + xyz_text(false))),
                false, "pts with a count");
  // Leica-style .pts: x y z intensity r g b.
  std::ostringstream pts;
  pts.precision(17);
  pts << "4\n";
  for (const Vec3& p : known_points())
    pts << p.x() << ' ' << p.y() << ' ' << p.z() << " -3 255 0 17\n";
  expect_points(cagebench::read_point_cloud(write_file("colour.pts", pts.str())), false,
                "pts with intensity and colour");
}

// A vertex-only PLY with an extra colour property between the coordinates and the normals;
// `type` is float or double.
std::string ply_file(const std::string& format, const std::string& type, bool normals) {
  std::string out = "ply\nformat " + format + " 1.0\ncomment made by a test\nelement vertex 4\n";
  out += "property " + type + " x\nproperty " + type + " y\nproperty " + type + " z\n";
  out += "property uchar red\nproperty int16 intensity\n";
  if (normals)
    out += "property " + type + " nx\nproperty " + type + " ny\nproperty " + type + " nz\n";
  out += "element face 0\nproperty list uchar int vertex_indices\nend_header\n";
  const bool big = format == "binary_big_endian";
  for (std::size_t i = 0; i < known_points().size(); ++i) {
    const Vec3 &p = known_points()[i], &n = known_normals()[i];
    if (format == "ascii") {
      std::ostringstream line;
      line.precision(17);
      line << p.x() << ' ' << p.y() << ' ' << p.z() << " 200 -7";
      if (normals) line << ' ' << n.x() << ' ' << n.y() << ' ' << n.z();
      out += line.str() + "\n";
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      if (type == "float")
        put(out, static_cast<float>(p[k]), big);
      else
        put(out, p[k], big);
    }
    put(out, static_cast<std::uint8_t>(200), big);
    put(out, static_cast<std::int16_t>(-7), big);
    for (int k = 0; normals && k < 3; ++k) {
      if (type == "float")
        put(out, static_cast<float>(n[k]), big);
      else
        put(out, n[k], big);
    }
  }
  return out;
}

TEST(PointCloudRead, PlyRoundTripsInEveryEncoding) {
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"})
    for (const std::string type : {"float", "double"})
      for (const bool normals : {false, true}) {
        const std::string what = format + " " + type + (normals ? " with normals" : "");
        const std::string path = write_file("cloud.ply", ply_file(format, type, normals));
        EXPECT_TRUE(cagebench::is_point_cloud_file(path)) << what;
        expect_points(cagebench::read_point_cloud(path), normals, what);
      }
}

std::string pcd_file(bool binary, bool normals) {
  std::string out = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";
  out += normals ? "FIELDS x y z rgb normal_x normal_y normal_z curvature\nSIZE 4 4 4 4 4 4 4 4\n"
                   "TYPE F F F U F F F F\nCOUNT 1 1 1 1 1 1 1 1\n"
                 : "FIELDS x y z descriptor\nSIZE 4 4 4 2\nTYPE F F F I\nCOUNT 1 1 1 3\n";
  out += "WIDTH 4\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\n";
  out += binary ? "DATA binary\n" : "DATA ascii\n";
  for (std::size_t i = 0; i < known_points().size(); ++i) {
    const Vec3 &p = known_points()[i], &n = known_normals()[i];
    if (!binary) {
      std::ostringstream line;
      line.precision(17);
      line << p.x() << ' ' << p.y() << ' ' << p.z();
      if (normals)
        line << " 4278190080 " << n.x() << ' ' << n.y() << ' ' << n.z() << " 0.5";
      else
        line << " 1 -2 3";
      out += line.str() + "\n";
      continue;
    }
    for (int k = 0; k < 3; ++k) put(out, static_cast<float>(p[k]), false);
    if (normals) {
      put(out, std::uint32_t{4278190080u}, false);
      for (int k = 0; k < 3; ++k) put(out, static_cast<float>(n[k]), false);
      put(out, 0.5f, false);
    } else {
      for (const std::int16_t v : {1, -2, 3}) put(out, v, false);
    }
  }
  return out;
}

TEST(PointCloudRead, PcdRoundTripsAsciiAndBinary) {
  for (const bool binary : {false, true})
    for (const bool normals : {false, true}) {
      const std::string what =
          std::string(binary ? "binary" : "ascii") + (normals ? " normals" : "");
      expect_points(cagebench::read_point_cloud(write_file("cloud.pcd", pcd_file(binary, normals))),
                    normals, what);
    }
}

TEST(PointCloudRead, RecognisesPointCloudFiles) {
  EXPECT_TRUE(cagebench::is_point_cloud_file(write_file("a.xyz", xyz_text(false))));
  EXPECT_TRUE(cagebench::is_point_cloud_file(write_file("a.PCD", pcd_file(false, false))));
  EXPECT_TRUE(
      cagebench::is_point_cloud_file(write_file("v.ply", ply_file("ascii", "float", false))));
  const std::string mesh_ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_FALSE(cagebench::is_point_cloud_file(write_file("mesh.ply", mesh_ply)));
  EXPECT_FALSE(cagebench::is_point_cloud_file(write_file("mesh.off", "OFF\n0 0 0\n")));
  EXPECT_FALSE(cagebench::is_point_cloud_file(temp_dir() + "/missing.xyz"));
  EXPECT_THROW(cagebench::read_point_cloud(write_file("mesh2.ply", mesh_ply)), InputError);
}

// The error message of reading `path`, which must be refused.
std::string read_error(const std::string& path) {
  try {
    cagebench::read_point_cloud(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was read";
  return {};
}

TEST(PointCloudRead, MalformedFilesAreRefusedInOnePrintableLineNamingTheFile) {
  const std::string binary_junk =
      std::string("1 2 \x01\xff\x1b[31m", 11) + std::string(200, '\x80');
  const std::string ply_head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  const std::string pcd_head =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"empty.xyz", ""},
      {"junk.xyz", "0 0 0\n" + binary_junk + "\n"},
      {"binary_token.xyz", "0 0 0\n1 2 \xfe\xff\n"},
      {"nan.xyz", "0 0 0\n1 nan 2\n"},
      {"inf.xyz", "0 0 0\n1 2 -inf\n"},
      {"two_columns.xyz", "0 0\n1 2\n"},
      {"ragged.xyz", "0 0 0\n1 2 3 0 0 1\n"},
      {"only_comments.xyz", "# nothing\n"},
      {"long_line.xyz", std::string(100000, '1')},
      {"huge_count.ply", ply_head + std::string(12, '\0')},
      {"truncated.ply",
       "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\n"
       "property double y\nproperty double z\nend_header\n" +
           std::string(30, '\0')},
      {"no_end.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"},
      {"bad_format.ply", "ply\nformat \x03\x04weird 1.0\nend_header\n"},
      {"no_z.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
       "property float y\nend_header\n0 0\n"},
      {"nan.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n0 NaN 0\n"},
      {"not.ply", "\x89PNG\r\n\x1a\n"},
      {"compressed.pcd", pcd_head + "POINTS 3\nDATA binary_compressed\n" + binary_junk},
      {"huge.pcd", pcd_head + "POINTS 4000000000\nDATA binary\n" + std::string(36, '\0')},
      {"short.pcd", pcd_head + "POINTS 3\nDATA ascii\n0 0 0\n1 1 1\n"},
      {"nan.pcd", pcd_head + "POINTS 3\nDATA ascii\n0 0 0\nnan nan nan\n1 1 1\n"},
      {"bad_type.pcd",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nCOUNT 1 1 1\nPOINTS 1\nDATA ascii\n0 0 0\n"},
      {"junk.pcd", binary_junk},
      {"cloud.las", "LASF"},
  };
  for (const auto& [name, bytes] : cases) {
    const std::string path = write_file(name, bytes);
    const std::string message = read_error(path);
    EXPECT_NE(message.find(path), std::string::npos) << name << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << name << ": " << message;
    EXPECT_LT(message.size(), 400u) << name << ": " << message;
    for (const char c : message)
      EXPECT_TRUE(c >= 0x20 && c < 0x7f)
          << name << ": byte " << int(static_cast<unsigned char>(c)) << " in " << message;
  }
  EXPECT_NE(read_error(temp_dir() + "/missing.xyz").find("no such file"), std::string::npos);
  EXPECT_NE(read_error(write_file("nan2.xyz", "0 0 0\n1 nan 2\n")).find(":2:"), std::string::npos);
}

TEST(PointCloudRead, DeclaredCountsBeyondTheMemoryLimitAreRefusedBeforeReading) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 100000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  ply += std::string(100000 * 12, '\0');
  const std::string path = write_file("big.ply", ply);
  EXPECT_EQ(cagebench::read_point_cloud(path).points.size(), 100000u);
  ::setenv("CAGEBENCH_MAX_MEMORY", "1000000", 1);
  const std::string message = read_error(path);
  ::unsetenv("CAGEBENCH_MAX_MEMORY");
  EXPECT_NE(message.find("CAGEBENCH_MAX_MEMORY"), std::string::npos) << message;
}

// ---------------------------------------------------------------------------------------------

// A deterministic generator (the same numbers on every platform).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double normal() {  // Box-Muller
    const double u = 1 - uniform(), v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
  }

 private:
  std::mt19937_64 engine_;
};

std::vector<Vec3> sphere_points(std::size_t count, double radius, std::uint64_t seed) {
  Random random(seed);
  std::vector<Vec3> points;
  while (points.size() < count) {
    const Vec3 v(random.normal(), random.normal(), random.normal());
    if (v.norm() > 0) points.push_back(radius * v.normalized() + Vec3(0.2, -0.1, 0.3));
  }
  return points;
}

std::string reconstruct_error(const PointCloud& cloud) {
  try {
    cagebench::reconstruct_surface(cloud, "the cloud");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "reconstructed";
  return {};
}

TEST(Reconstruction, TooFewPointsAreRefused) {
  PointCloud cloud;
  cloud.points = sphere_points(99, 0.05, 1);
  const std::string message = reconstruct_error(cloud);
  EXPECT_EQ(message.rfind("the cloud: 99 points", 0), 0u) << message;
}

TEST(Reconstruction, PointsOnAPlaneOrALineAreRefused) {
  Random random(2);
  PointCloud plane, line;
  const Vec3 u = Vec3(1, 2, 0.5).normalized(), v = u.cross(Vec3(0, 0, 1)).normalized();
  for (int i = 0; i < 1000; ++i) {
    plane.points.push_back(Vec3(1, 2, 3) + 0.1 * random.uniform() * u + 0.1 * random.uniform() * v);
    line.points.push_back(Vec3(1, 2, 3) + 0.1 * random.uniform() * u);
  }
  std::string message = reconstruct_error(plane);
  EXPECT_NE(message.find("plane"), std::string::npos) << message;
  EXPECT_EQ(message.rfind("the cloud: ", 0), 0u) << message;
  message = reconstruct_error(line);
  EXPECT_NE(message.find("line"), std::string::npos) << message;
}

TEST(Reconstruction, NonFiniteCoordinatesAreRefused) {
  PointCloud cloud;
  cloud.points = sphere_points(500, 0.05, 3);
  cloud.points[123].y() = std::nan("");
  EXPECT_NE(reconstruct_error(cloud).find("point 123 has a NaN"), std::string::npos);
  // And in a file, on its line.
  std::string text;
  for (int i = 0; i < 200; ++i) text += std::to_string(i) + " " + std::to_string(i % 7) + " 1\n";
  text += "1 NaN 2\n";
  const std::string message = read_error(write_file("nan_cloud.xyz", text));
  EXPECT_NE(message.find("nan_cloud.xyz:201:"), std::string::npos) << message;
}

TEST(Reconstruction, SphereIsSolidDeterministicAndClose) {
  PointCloud cloud;
  cloud.points = sphere_points(5000, 0.05, 4);
  const auto first = cagebench::reconstruct_surface(cloud, "sphere");
  const cagebench::MeshReport report = cagebench::analyze_mesh(first.mesh);
  EXPECT_TRUE(cagebench::is_solid_surface(report));
  EXPECT_EQ(report.components, 1u);
  EXPECT_TRUE(first.normals_estimated);
  EXPECT_NEAR(report.volume, 4.0 / 3 * M_PI * std::pow(0.05, 3),
              0.05 * 4.0 / 3 * M_PI * std::pow(0.05, 3));
  EXPECT_LT(first.max_distance, 0.02 * 0.05);
  EXPECT_LT(first.mean_distance, first.max_distance);
  EXPECT_GT(first.spacing, 0);
  const auto second = cagebench::reconstruct_surface(cloud, "sphere");
  EXPECT_EQ(second.max_distance, first.max_distance);
  EXPECT_EQ(second.mesh.vertices, first.mesh.vertices);
  EXPECT_EQ(second.mesh.faces, first.mesh.faces);
}

TEST(Reconstruction, ASingleSideOfASphereIsRefused) {
  PointCloud cloud;
  for (const Vec3& p : sphere_points(5000, 0.05, 4))
    if (p.z() > 0.3) cloud.points.push_back(p);  // the half facing a camera above
  const std::string message = reconstruct_error(cloud);
  RecordProperty("reason", message);
  EXPECT_NE(message.find("do not enclose a volume"), std::string::npos) << message;
  EXPECT_EQ(message.rfind("the cloud: ", 0), 0u) << message;
}

TEST(Reconstruction, NoisyDumbbellKeepsItsNeckAndIsCaged) {
  const cagebench::ProceduralObject dumbbell = cagebench::make_procedural("dumbbell");
  const double r = dumbbell.sizes.at("neck_radius");
  const double diagonal = cagebench::bounding_box(dumbbell.mesh).diagonal();
  const double sigma = 0.005 * diagonal;
  PointCloud cloud;
  cloud.points = sample_surface(dumbbell.mesh, 20000, 7, sigma);
  const cagebench::SurfaceReconstruction result = cagebench::reconstruct_surface(cloud, "dumbbell");
  const cagebench::MeshReport report = cagebench::analyze_mesh(result.mesh);
  ASSERT_TRUE(cagebench::is_solid_surface(report));
  EXPECT_EQ(report.components, 1u);
  // A point's distance to the true surface is about the normal part of its noise, |N(0, sigma)|:
  // 0.8 sigma on average, about 4.4 sigma at most among 20000. The surface runs through the
  // cloud when the reconstruction's distances stay close to these.
  EXPECT_LT(result.max_distance, 5 * sigma) << "sigma " << sigma;
  EXPECT_LT(result.mean_distance, 1.5 * sigma) << "sigma " << sigma;

  const cagebench::NeckReport necks = cagebench::find_necks(result.mesh);
  ASSERT_GE(necks.necks.size(), 1u);
  const cagebench::Neck& neck = necks.necks[0];
  // The analytic epsilon is the bar radius (as for the exact mesh in test_necks).
  RecordProperty("neck_epsilon_mm", std::to_string(1000 * neck.epsilon));
  RecordProperty("max_distance_mm", std::to_string(1000 * result.max_distance));
  RecordProperty("mean_distance_mm", std::to_string(1000 * result.mean_distance));
  EXPECT_NEAR(neck.epsilon, r, 0.1 * r);
  const cagebench::SurfaceGraph graph(result.mesh);
  const cagebench::SurfaceQueries surface(result.mesh);
  const cagebench::FeatureLoop loop = cagebench::neck_caging_loop(graph, surface, neck);
  ASSERT_TRUE(loop.found) << loop.reason;
  EXPECT_TRUE(loop.certificate.caged());
}

}  // namespace
