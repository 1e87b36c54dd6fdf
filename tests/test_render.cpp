// Off-screen rendering: the pixels show the scene where the exposed cameras say they should, the
// image is deterministic, and the PNG decodes to the same pixels.

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/plan_json.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/bench/scene_synthesis.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/procedural.hpp"
#include "cagebench/render/render.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/tests/cli_runner.hpp"

#include <gtest/gtest.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

#include <sys/wait.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

namespace {

using cagebench::Polyline;
using cagebench::SurfaceMesh;
using cagebench::Vec3;
namespace render = cagebench::render;

// The procedural dumbbell stands on z = 0 with its axis along z: balls of radius kBall centred
// at z = kBall and z = kBall + 2 kBall + kLength, joined by a bar of radius kBar.
constexpr double kBall = 0.05, kBar = 0.015, kLength = 0.1;
constexpr double kLowCentre = kBall, kBarMiddle = 2 * kBall + kLength / 2;

SurfaceMesh dumbbell() {
  const cagebench::ProceduralObject o =
      cagebench::make_procedural("dumbbell", {{"R", kBall}, {"r", kBar}, {"L", kLength}});
  EXPECT_NEAR(o.sizes.at("neck_radius"), kBar, 1e-12);
  return o.mesh;
}

// A horizontal circle around the bar's axis at height z.
Polyline circle_around_bar(double z, double radius, int n) {
  Polyline c;
  for (int i = 0; i <= n; ++i) {
    const double p = 2 * M_PI * i / n;
    c.emplace_back(radius * std::cos(p), radius * std::sin(p), z);
  }
  return c;
}

const render::Colour kLoopColour{0.10f, 0.35f, 0.95f, 1};
const render::Colour kPathColour{0.85f, 0.08f, 0.08f, 1};

render::RenderScene dumbbell_scene() {
  render::RenderScene scene;
  scene.object = dumbbell();
  render::LoopDrawing loop;
  loop.loop.tools = {circle_around_bar(kBarMiddle, 1.15 * kBar, 64)};
  loop.tool_colour = kLoopColour;
  loop.gap_colour = kLoopColour;
  scene.loops.push_back(loop);
  render::PathDrawing neck;
  neck.points = {Vec3(0, 0, kLowCentre), Vec3(0, 0, kBarMiddle - 0.02)};
  neck.colour = kPathColour;
  scene.paths.push_back(neck);
  scene.caption = {"object dumbbell (test)", "d 0.05  epsilon 0.015"};
  return scene;
}

using Pixel = std::array<std::uint8_t, 3>;
int r(const Pixel& p) {
  return p[0];
}
int g(const Pixel& p) {
  return p[1];
}
int b(const Pixel& p) {
  return p[2];
}
bool is_loop(const Pixel& p) {
  return b(p) - r(p) > 80;
}
bool is_path(const Pixel& p) {
  return r(p) - g(p) > 90;
}
bool is_object(const Pixel& p) {
  return r(p) - b(p) > 25 && !is_path(p);
}
bool is_background(const Pixel& p) {
  return r(p) == 255 && g(p) == 255 && b(p) == 255;
}

// Whether a pixel satisfying `pred` lies within `radius` pixels of image point q.
template <class Pred>
bool found_near(const render::Image& im, const Eigen::Vector2d& q, int radius, Pred pred) {
  const int cx = int(std::floor(q.x())), cy = int(std::floor(q.y()));
  for (int y = cy - radius; y <= cy + radius; ++y)
    for (int x = cx - radius; x <= cx + radius; ++x)
      if (x >= 0 && y >= 0 && x < im.width && y < im.height && pred(im.pixel(x, y))) return true;
  return false;
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// Pixels whose centres lie inside a projected triangle of the mesh.
std::vector<bool> silhouette(const SurfaceMesh& m, const render::ViewCamera& cam, int width,
                             int height) {
  std::vector<bool> mask(std::size_t(width) * height, false);
  for (const auto& f : m.faces) {
    Eigen::Vector2d p[3];
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      auto q = cam.project(m.vertices[f[k]]);
      if (!q)
        ok = false;
      else
        p[k] = *q;
    }
    if (!ok) continue;
    const double area =
        (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, int(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
    const int x1 = std::min(width - 1, int(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
    const int y0 = std::max(0, int(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int y1 = std::min(height - 1, int(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d c(x + 0.5, y + 0.5);
        double w[3];
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector2d a = p[(k + 1) % 3] - c, bb = p[(k + 2) % 3] - c;
          w[k] = (a.x() * bb.y() - a.y() * bb.x()) / area;
        }
        if (w[0] >= 0 && w[1] >= 0 && w[2] >= 0) mask[std::size_t(y) * width + x] = true;
      }
  }
  return mask;
}

render::RenderOptions small_options(int views) {
  render::RenderOptions o;
  o.width = 360;
  o.height = 270;
  o.views = views;
  return o;
}

TEST(Render, BorderIsBackgroundAndObjectCoversItsProjectedSilhouette) {
  const render::RenderScene scene = dumbbell_scene();
  const render::RenderOptions o = small_options(1);
  const render::Image im = render::render_scene(scene, o);
  ASSERT_EQ(im.width, o.width);
  ASSERT_EQ(im.height, o.height);
  ASSERT_EQ(im.rgb.size(), std::size_t(o.width) * o.height * 3);
  for (int x = 0; x < im.width; ++x)
    for (int y : {0, 1, im.height - 2, im.height - 1})
      EXPECT_TRUE(is_background(im.pixel(x, y))) << x << "," << y;
  for (int y = 0; y < im.height; ++y)
    for (int x : {0, 1, im.width - 2, im.width - 1})
      EXPECT_TRUE(is_background(im.pixel(x, y))) << x << "," << y;

  const auto cams = render::scene_cameras(scene, o);
  ASSERT_EQ(cams.size(), 1u);
  EXPECT_EQ(cams[0].height, o.height - render::caption_band_height(scene, o));
  const std::vector<bool> mask = silhouette(scene.object, cams[0], im.width, im.height);
  std::size_t inside = 0, covered_inside = 0, covered_outside = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const Pixel p = im.pixel(x, y);
      const bool covered = is_object(p) || is_loop(p) || is_path(p);
      if (mask[std::size_t(y) * im.width + x]) {
        ++inside;
        covered_inside += covered;
      } else {
        covered_outside += covered;
      }
    }
  const double fraction = double(inside) / (im.width * im.height);
  EXPECT_GT(fraction, 0.08);  // a framed dumbbell fills a good part of the view
  EXPECT_LT(fraction, 0.7);
  EXPECT_GT(double(covered_inside) / inside, 0.97);
  EXPECT_LT(double(covered_outside) / inside, 0.05);  // loop outside the bar, edge pixels
}

// Every projected loop point has loop colour next to it, and loop colour appears nowhere else.
void expect_loop_where_it_projects(const render::RenderScene& scene, const render::Image& im,
                                   const render::ViewCamera& cam) {
  const Polyline& loop = scene.loops[0].loop.tools[0];
  std::vector<Eigen::Vector2d> projected;
  for (const Vec3& p : loop) {
    auto q = cam.project(p);
    ASSERT_TRUE(q.has_value());
    projected.push_back(*q);
  }
  int hits = 0, samples = 0;
  for (std::size_t i = 0; i + 1 < projected.size(); ++i)
    for (int s = 0; s < 4; ++s) {
      ++samples;
      hits +=
          found_near(im, projected[i] + (projected[i + 1] - projected[i]) * (s / 4.0), 1, is_loop);
    }
  EXPECT_EQ(hits, samples);
  int loop_pixels = 0, stray = 0;
  for (int y = cam.y; y < cam.y + cam.height; ++y)
    for (int x = cam.x; x < cam.x + cam.width; ++x) {
      if (!is_loop(im.pixel(x, y))) continue;
      ++loop_pixels;
      double best = INFINITY;
      for (std::size_t i = 0; i + 1 < projected.size(); ++i)
        best =
            std::min(best, distance_to_segment({x + 0.5, y + 0.5}, projected[i], projected[i + 1]));
      stray += best > 3.5;
    }
  EXPECT_GT(loop_pixels, 20);
  EXPECT_EQ(stray, 0);
}

TEST(Render, LoopColourAppearsWhereTheLoopProjectsInEveryView) {
  const render::RenderScene scene = dumbbell_scene();
  for (int views : {1, 4}) {
    const render::RenderOptions o = small_options(views);
    const render::Image im = render::render_scene(scene, o);
    const auto cams = render::scene_cameras(scene, o);
    ASSERT_EQ(int(cams.size()), views);
    for (const auto& cam : cams) {
      SCOPED_TRACE("views " + std::to_string(views) + ", view at " + std::to_string(cam.x) + "," +
                   std::to_string(cam.y));
      expect_loop_where_it_projects(scene, im, cam);
    }
  }
}

TEST(Render, PathInsideTheObjectShowsThroughTheSurface) {
  const render::RenderScene scene = dumbbell_scene();
  const render::RenderOptions o = small_options(1);
  const render::Image im = render::render_scene(scene, o);
  const auto cam = render::scene_cameras(scene, o)[0];
  const Polyline& path = scene.paths[0].points;
  // Points of the path inside the lower ball and the bar, seen through the surface.
  int hits = 0;
  for (int s = 1; s <= 10; ++s) {
    const Vec3 p = path[0] + (path[1] - path[0]) * (0.05 * s);
    hits += found_near(im, *cam.project(p), 1, is_path);
  }
  EXPECT_EQ(hits, 10);
}

TEST(Render, GapSegmentsAreDashedInTheirOwnColour) {
  render::RenderScene scene;
  scene.object = dumbbell();
  render::LoopDrawing loop;
  const Polyline circle = circle_around_bar(kBarMiddle, 1.15 * kBar, 64);
  // Two tools: the circle's halves with a straight gap across each end.
  loop.loop.tools = {Polyline(circle.begin() + 4, circle.begin() + 26),
                     Polyline(circle.begin() + 36, circle.begin() + 58)};
  loop.tool_colour = kLoopColour;
  loop.gap_colour = {0.05f, 0.75f, 0.15f, 1};
  scene.loops.push_back(loop);
  // A long gap far from the object to see the dashes clearly.
  render::LoopDrawing far;
  far.loop.tools = {{Vec3(0.09, 0, -0.02), Vec3(0.091, 0, -0.02)},
                    {Vec3(0.091, 0, 0.32), Vec3(0.09, 0, 0.32)}};
  far.tool_colour = kLoopColour;
  far.gap_colour = loop.gap_colour;
  scene.loops.push_back(far);
  const render::RenderOptions o = small_options(1);
  const render::Image im = render::render_scene(scene, o);
  const auto cam = render::scene_cameras(scene, o)[0];
  auto is_gap = [](const Pixel& p) { return g(p) - r(p) > 80 && g(p) - b(p) > 60; };
  const Eigen::Vector2d a = *cam.project(Vec3(0.091, 0, -0.01)),
                        e = *cam.project(Vec3(0.091, 0, 0.31));
  int on = 0;
  const int samples = 200;
  for (int s = 0; s <= samples; ++s)
    on += found_near(im, a + (e - a) * (double(s) / samples), 0, is_gap);
  EXPECT_GT(on, samples * 3 / 10);  // dashes ...
  EXPECT_LT(on, samples * 8 / 10);  // ... with spaces between them
  // The gaps across the circle's ends are drawn too: the one in front of the bar (+x side),
  // and the one behind it, seen through the bar.
  EXPECT_TRUE(found_near(im, *cam.project(0.5 * (circle[57] + circle[4])), 1, is_gap));
  EXPECT_TRUE(found_near(im, *cam.project(0.5 * (circle[25] + circle[36])), 1, is_gap));
}

TEST(Render, OpaqueBoxHidesWhatIsBehindIt) {
  render::RenderScene scene = dumbbell_scene();
  render::ColouredBox box;
  box.box.center = Vec3(0, -0.06, kBarMiddle);
  box.box.rotation = Eigen::AngleAxisd(0.4, Vec3::UnitZ()).toRotationMatrix();
  box.box.half_extents = Vec3(0.02, 0.01, 0.04);
  box.colour = {0.2f, 0.8f, 0.3f, 1};
  scene.boxes.push_back(box);
  const render::RenderOptions o = small_options(1);
  const render::Image im = render::render_scene(scene, o);
  const auto cam = render::scene_cameras(scene, o)[0];
  // The box is in front of the bar (the front view looks along +y): its centre is box colour.
  const Pixel p =
      im.pixel(int(cam.project(box.box.center)->x()), int(cam.project(box.box.center)->y()));
  EXPECT_GT(g(p) - r(p), 60);
  EXPECT_GT(g(p) - b(p), 40);
}

TEST(Render, SameSceneGivesTheSameBytesAlsoFromSeveralThreads) {
  const render::RenderScene scene = dumbbell_scene();
  const render::RenderOptions o = small_options(4);
  const render::Image first = render::render_scene(scene, o);
  render::RenderScene other = scene;  // different state in between: another scene, 1 view
  other.boxes.push_back({Vec3(0, 0.05, 0.1), Eigen::Matrix3d::Identity(), Vec3(0.01, 0.01, 0.01),
                         render::palette::gripper});
  other.object_colour.a = 0.7f;
  const render::Image between = render::render_scene(other, small_options(1));
  EXPECT_NE(between.rgb, first.rgb);
  const render::Image second = render::render_scene(scene, o);
  EXPECT_EQ(first.rgb, second.rgb);
  render::Image a, b;
  std::thread ta([&] { a = render::render_scene(scene, o); });
  std::thread tb([&] { b = render::render_scene(scene, o); });
  ta.join();
  tb.join();
  EXPECT_EQ(a.rgb, first.rgb);
  EXPECT_EQ(b.rgb, first.rgb);
  EXPECT_EQ(render::encode_png(first), render::encode_png(second));
}

TEST(Render, PngFileDecodesToTheSamePixels) {
  const render::RenderScene scene = dumbbell_scene();
  const render::Image im = render::render_scene(scene, small_options(2));
  const auto dir = std::filesystem::temp_directory_path() / "cagebench_test_render";
  const std::string path = (dir / "dumbbell.png").string();
  std::filesystem::remove(path);
  render::write_png(path, im);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  auto be32 = [&](std::size_t at) {
    return (unsigned(std::uint8_t(bytes[at])) << 24) |
           (unsigned(std::uint8_t(bytes[at + 1])) << 16) |
           (unsigned(std::uint8_t(bytes[at + 2])) << 8) | unsigned(std::uint8_t(bytes[at + 3]));
  };
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(16), unsigned(im.width));
  EXPECT_EQ(be32(20), unsigned(im.height));
  int w = 0, h = 0, channels = 0;
  unsigned char* decoded = stbi_load(path.c_str(), &w, &h, &channels, 3);
  ASSERT_NE(decoded, nullptr);
  EXPECT_EQ(w, im.width);
  EXPECT_EQ(h, im.height);
  EXPECT_TRUE(std::equal(im.rgb.begin(), im.rgb.end(), decoded));
  stbi_image_free(decoded);
}

TEST(Render, CaptionLinesStateTheResult) {
  render::ResultCaption c;
  c.object = "dumbbell";
  c.verdict = "caged";
  c.theorem = "Theorem 15";
  c.d = 0.05;
  c.epsilon = 0.0150004;
  c.gap = 0.002;
  EXPECT_EQ(render::caption_lines(c),
            (std::vector<std::string>{"object dumbbell", "verdict caged (Theorem 15)",
                                      "d 0.05   epsilon 0.015   gap 0.002"}));
  EXPECT_TRUE(render::caption_lines({}).empty());
}

TEST(Render, BadOptionsAndEmptyScenesAreInputErrors) {
  const render::RenderScene scene = dumbbell_scene();
  render::RenderOptions o = small_options(1);
  o.views = 5;
  EXPECT_THROW(render::render_scene(scene, o), cagebench::InputError);
  o = small_options(1);
  o.width = 4;
  EXPECT_THROW(render::render_scene(scene, o), cagebench::InputError);
  o = small_options(1);
  o.up = Vec3::Zero();
  EXPECT_THROW(render::render_scene(scene, o), cagebench::InputError);
  EXPECT_THROW(render::render_scene(render::RenderScene{}, small_options(1)),
               cagebench::InputError);
  // A scene of a single point still renders, the point in the middle of the view.
  render::RenderScene point;
  point.paths.push_back({{Vec3(1, 2, 3)}, kPathColour, 3, true});
  const render::Image im = render::render_scene(point, small_options(1));
  const auto cam = render::scene_cameras(point, small_options(1))[0];
  const Eigen::Vector2d q = *cam.project(Vec3(1, 2, 3));
  EXPECT_NEAR(q.x(), cam.x + cam.width / 2.0, 1e-6);
  EXPECT_NEAR(q.y(), cam.y + cam.height / 2.0, 1e-6);
  EXPECT_TRUE(found_near(im, q, 1, is_path));
}

// The steel grey of a translucent gripper link over white or the object: blue a little above red,
// green between them, not white. The object (orange), loops (blue, violet), gaps (green) and
// paths (red) are all outside this band.
bool steel(const Pixel& p) {
  const int r = p[0], g = p[1], b = p[2];
  return b - r >= 8 && b - r <= 45 && g >= r - 2 && g <= b + 2 && r < 235;
}

bool green(const Pixel& p) {
  return p[1] > p[0] + 40 && p[1] > p[2] + 30;
}

TEST(Render, SynthesisedGripperAndItsCagingLoopShowWhereTheyProject) {
  const cagebench::Scene scene_file =
      cagebench::load_scene(std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json");
  const SurfaceMesh mesh = cagebench::scene_object_mesh(scene_file);
  const cagebench::GripperModel model = cagebench::load_gripper(cagebench::default_gripper_path());
  const cagebench::SceneSynthesis s = cagebench::synthesize_scene(scene_file, mesh, model, {});
  ASSERT_TRUE(s.synthesis.result.caged);
  ASSERT_EQ(s.synthesis.result.poses.size(), 1u);
  const cagebench::GripperPose pose = s.synthesis.result.poses[0];

  render::RenderScene scene;
  scene.object = mesh;
  render::add_gripper(scene, model, pose);
  render::add_loop(scene, s.synthesis.result.loop, render::LoopKind::kCaging);
  // The same gripper opened: its loop has a gap segment between the pads, drawn dashed green.
  cagebench::GripperPose open = pose;
  open.phi = model.phi_max;
  const cagebench::Loop open_loop = cagebench::caging_loop(model, open);
  ASSERT_EQ(open_loop.tools.size(), 1u);
  const Vec3 gap_a = open_loop.tools[0].back(), gap_b = open_loop.tools[0].front();
  ASSERT_GT((gap_a - gap_b).norm(), 0.02);
  render::add_loop(scene, open_loop, render::LoopKind::kCaging);
  ASSERT_EQ(scene.boxes.size(), cagebench::link_boxes(model, pose).size());

  render::RenderOptions options;
  options.width = 400;
  options.height = 300;
  const render::Image image = render::render_scene(scene, options);
  const render::ViewCamera cam = render::scene_cameras(scene, options)[0];

  // Gripper colour: inside the projected rectangle of the boxes' corners, and nowhere else.
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const render::ColouredBox& drawn : scene.boxes)
    for (int c = 0; c < 8; ++c) {
      const cagebench::OrientedBox& b = drawn.box;
      const Vec3 l((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
      const auto q = cam.project(b.center + b.rotation * l.cwiseProduct(b.half_extents));
      ASSERT_TRUE(q);
      x0 = std::min(x0, q->x()), x1 = std::max(x1, q->x());
      y0 = std::min(y0, q->y()), y1 = std::max(y1, q->y());
    }
  int inside = 0, outside = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (steel(image.pixel(x, y)))
        (x >= x0 - 2 && x <= x1 + 2 && y >= y0 - 2 && y <= y1 + 2 ? inside : outside)++;
  const double box_area = (x1 - x0) * (y1 - y0);
  EXPECT_GT(inside, 0.2 * box_area)
      << "box rectangle " << x0 << ".." << x1 << " x " << y0 << ".." << y1;
  EXPECT_EQ(outside, 0);

  // The palm's centre (the first box) is gripper coloured.
  const auto palm = cam.project(scene.boxes[0].box.center);
  ASSERT_TRUE(palm);
  EXPECT_TRUE(steel(image.pixel(int(palm->x()), int(palm->y()))));

  // Gap colour along the open gripper's gap segment (dashed: on part of it), none elsewhere
  // in the image far from it.
  int on_gap = 0, samples = 0;
  for (int i = 1; i < 40; ++i) {
    const auto q = cam.project(gap_a + (gap_b - gap_a) * (i / 40.0));
    ASSERT_TRUE(q);
    ++samples;
    bool hit = false;
    for (int dy = -1; dy <= 1 && !hit; ++dy)
      for (int dx = -1; dx <= 1 && !hit; ++dx)
        hit = green(image.pixel(int(q->x()) + dx, int(q->y()) + dy));
    on_gap += hit;
  }
  EXPECT_GT(on_gap, samples / 4);
  EXPECT_LT(on_gap, samples);  // dashed, not solid

  // Deterministic bytes.
  EXPECT_EQ(render::encode_png(render::render_scene(scene, options)), render::encode_png(image));
}

// Runs the program with `args` (and the rasteriser's thread count when given); returns its exit
// code.
int run_cagebench(const std::string& args, const std::string& rasteriser_threads = "") {
  const std::string env =
      rasteriser_threads.empty() ? "" : "LP_NUM_THREADS=" + rasteriser_threads + " ";
  const int status =
      std::system((env + CAGEBENCH_BINARY + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// The unit cube [0, 1]^3 as an OFF file, outward oriented.
void write_unit_cube(const std::filesystem::path& path) {
  write_text(path,
             "OFF\n8 12 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n"
             "3 0 2 1\n3 1 2 3\n3 4 5 6\n3 5 7 6\n3 0 1 4\n3 1 5 4\n"
             "3 2 6 3\n3 3 6 7\n3 0 4 2\n3 2 4 6\n3 1 3 5\n3 3 7 5\n");
}

TEST(RenderCommand, WritesTheImageWithFeaturesAndRefusesBadInputWithoutWriting) {
  const auto dir = std::filesystem::temp_directory_path() / "cagebench_test_render_cli";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_unit_cube(dir / "cube.off");
  write_text(dir / "neck.json",
             R"({"necks": [{"path": [[0.2,0.5,0.5],[0.8,0.5,0.5]], "d": 0.2, "epsilon": 0.1},
                           {"path": [[0.5,0.2,0.5],[0.5,0.8,0.5]], "d": 0.2, "epsilon": 0.1}]})");
  write_text(dir / "loop.json",
             R"({"tools": [[[0.5,-0.2,-0.2],[0.5,1.2,-0.2],[0.5,1.2,1.2]], [[0.5,-0.2,1.2]]]})");
  const std::string cube = (dir / "cube.off").string(), png = (dir / "cube.png").string();
  const std::string features =
      " --neck " + (dir / "neck.json").string() + " --loop " + (dir / "loop.json").string();
  EXPECT_EQ(run_cagebench("render " + cube + " --out " + png + features +
                          " --width 200 --height 150 --views 2"),
            0);
  int w = 0, h = 0, channels = 0;
  ASSERT_TRUE(stbi_info(png.c_str(), &w, &h, &channels));
  EXPECT_EQ(w, 200);
  EXPECT_EQ(h, 150);

  // The rasteriser's thread count does not change a byte.
  const std::string one = (dir / "one.png").string(), four = (dir / "four.png").string();
  EXPECT_EQ(run_cagebench("render " + cube + " --out " + one + features +
                              " --width 240 --height 180 --views 4",
                          "1"),
            0);
  EXPECT_EQ(run_cagebench("render " + cube + " --out " + four + features +
                              " --width 240 --height 180 --views 4",
                          "4"),
            0);
  std::ifstream a(one, std::ios::binary), b(four, std::ios::binary);
  const std::string bytes_one((std::istreambuf_iterator<char>(a)),
                              std::istreambuf_iterator<char>());
  const std::string bytes_four((std::istreambuf_iterator<char>(b)),
                               std::istreambuf_iterator<char>());
  EXPECT_GT(bytes_one.size(), 1000u);
  EXPECT_EQ(bytes_one, bytes_four);

  const std::string bad = (dir / "bad.png").string();
  EXPECT_EQ(run_cagebench("render " + cube + " --out " + bad + " --views 5"), 2);
  EXPECT_EQ(run_cagebench("render " + cube + " --out " + bad + " --neck " +
                          (dir / "missing.json").string()),
            2);
  write_text(dir / "broken.json", R"({"necks": [{"path": [[0,0,0]], "d": 1, "epsilon": 1}]})");
  EXPECT_EQ(run_cagebench("render " + cube + " --out " + bad + " --neck " +
                          (dir / "broken.json").string()),
            2);
  EXPECT_EQ(run_cagebench("render " + cube + " --out " + (dir / "cube.jpg").string()), 2);
  EXPECT_FALSE(std::filesystem::exists(bad));
  EXPECT_FALSE(std::filesystem::exists(dir / "cube.jpg"));
  // --grippers needs a scene (the grippers are the scene's).
  EXPECT_EQ(run_cagebench("render " + cube + " --out " + bad + " --grippers"), 2);
  EXPECT_FALSE(std::filesystem::exists(bad));
}

// The names of the shared objects the dynamic loader loads while `cagebench ARGS` runs (glibc's
// LD_DEBUG=libs trace), one per line.
std::string loaded_libraries(const std::string& args) {
  const auto trace = std::filesystem::temp_directory_path() / "cagebench_test_render_loaded";
  std::filesystem::remove(trace);
  const std::string command = "LD_DEBUG=libs " + std::string(CAGEBENCH_BINARY) + " " + args +
                              " >/dev/null 2>" + trace.string();
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(trace);
  std::string line, names;
  while (std::getline(in, line))
    if (const std::size_t at = line.find("calling init: "); at != std::string::npos)
      names += line.substr(at + 14) + "\n";
  return names;
}

TEST(RenderCommand, OnlyACommandThatDrawsLoadsTheOpenGlDriver) {
  const auto dir = std::filesystem::temp_directory_path() / "cagebench_test_render_loading";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_unit_cube(dir / "cube.off");
  const std::string cube = (dir / "cube.off").string();
  const std::string info = loaded_libraries("info " + cube);
  ASSERT_NE(info.find("libcagebench_render.so"), std::string::npos) << info;
  EXPECT_EQ(info.find("libOSMesa"), std::string::npos) << info;
  EXPECT_EQ(info.find("libLLVM"), std::string::npos) << info;
  EXPECT_EQ(info.find("libcagebench_render_gl"), std::string::npos) << info;
  const std::string render = loaded_libraries(
      "render " + cube + " --out " + (dir / "cube.png").string() + " --width 64 --height 48");
  EXPECT_NE(render.find("libcagebench_render_gl.so"), std::string::npos) << render;
  EXPECT_NE(render.find("libOSMesa"), std::string::npos) << render;
  EXPECT_TRUE(std::filesystem::exists(dir / "cube.png"));
}

TEST(RenderCommand, GrippersFlagDrawsTheSynthesisedCage) {
  const auto dir = std::filesystem::temp_directory_path() / "cagebench_test_render_grippers";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json";
  const std::string a = (dir / "a.png").string(), b = (dir / "b.png").string();
  const std::string size = " --width 320 --height 240";
  ASSERT_EQ(run_cagebench("render " + scene + " --grippers --out " + a + size), 0);
  ASSERT_EQ(run_cagebench("render " + scene + " --grippers --out " + b + size), 0);
  int w = 0, h = 0, channels = 0;
  unsigned char* pixels = stbi_load(a.c_str(), &w, &h, &channels, 3);
  ASSERT_NE(pixels, nullptr);
  int gripper = 0;
  for (int i = 0; i < w * h; ++i)
    gripper += steel({pixels[3 * i], pixels[3 * i + 1], pixels[3 * i + 2]});
  stbi_image_free(pixels);
  EXPECT_GT(gripper, w * h / 100);
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(fa), {}),
            std::string(std::istreambuf_iterator<char>(fb), {}));
  std::filesystem::remove_all(dir);
}

// An escape path of three poses: 0.25 m along x, then 0.15 m along y while turning a quarter
// about the z axis (the dumbbell's axis, so that its centre moves straight): 0.4 m in all.
std::vector<Eigen::Isometry3d> l_shaped_path() {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = a, c = a;
  b.translation() = Vec3(0.25, 0, 0);
  c.translation() = Vec3(0.25, 0.15, 0);
  c.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  return {a, b, c};
}

// The dumbbell's bounding-box centre.
const Vec3 kDumbbellCentre(0, 0, kBall + kBall + kLength / 2);

TEST(EscapePath, GhostPosesAreEvenAlongTheCentresPathAndEndAtTheLastPose) {
  const SurfaceMesh mesh = dumbbell();
  const std::vector<Eigen::Isometry3d> path = l_shaped_path();
  // The centre moves 0.4 m, the box diagonal is 0.33 m: 12 spacings of a tenth fit, 8 are drawn,
  // 0.05 m apart.
  const std::vector<Eigen::Isometry3d> poses = render::ghost_poses(mesh, path);
  ASSERT_EQ(poses.size(), 8u);
  for (int j = 1; j <= 8; ++j) {
    const double s = 0.05 * j;
    const Vec3 expected = kDumbbellCentre + (s <= 0.25 ? Vec3(s, 0, 0) : Vec3(0.25, s - 0.25, 0));
    EXPECT_LT((poses[j - 1] * kDumbbellCentre - expected).norm(), 1e-12) << "copy " << j;
  }
  EXPECT_EQ(poses.back().matrix(), path.back().matrix());
  EXPECT_TRUE(poses[4].isApprox(path[1], 1e-12));
  // A third of the way along the turning segment: turned by 30 degrees.
  EXPECT_TRUE(poses[5].linear().isApprox(
      Eigen::AngleAxisd(M_PI / 6, Vec3::UnitZ()).toRotationMatrix(), 1e-12));

  const std::vector<Eigen::Isometry3d> three = render::ghost_poses(mesh, path, 3);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_LT((three[0] * kDumbbellCentre - (kDumbbellCentre + Vec3(0.4 / 3, 0, 0))).norm(), 1e-12);
  EXPECT_LT((three[1] * kDumbbellCentre - (kDumbbellCentre + Vec3(0.25, 0.8 / 3 - 0.25, 0))).norm(),
            1e-12);
  // A short move gives only the end pose, and so does a path of one pose.
  Eigen::Isometry3d nudge = Eigen::Isometry3d::Identity();
  nudge.translation() = Vec3(0.03, 0, 0);
  EXPECT_EQ(render::ghost_poses(mesh, {Eigen::Isometry3d::Identity(), nudge}).size(), 1u);
  EXPECT_EQ(render::ghost_poses(mesh, {nudge}).size(), 1u);

  EXPECT_THROW(render::ghost_poses(mesh, {}), cagebench::InputError);
  EXPECT_THROW(render::ghost_poses(SurfaceMesh{}, path), cagebench::InputError);
  EXPECT_THROW(render::ghost_poses(mesh, path, 0), cagebench::InputError);
  Eigen::Isometry3d bad = nudge;
  bad.translation().x() = NAN;
  EXPECT_THROW(render::ghost_poses(mesh, {nudge, bad}), cagebench::InputError);

  // add_escape_path: the copies at those poses, fainter towards the start, and the centre's path
  // through every pose.
  render::RenderScene scene;
  scene.object = mesh;
  EXPECT_EQ(render::add_escape_path(scene, path), 8);
  ASSERT_EQ(scene.copies.size(), 8u);
  for (std::size_t j = 0; j < 8; ++j) {
    EXPECT_EQ(scene.copies[j].motion.matrix(), poses[j].matrix());
    if (j > 0) {
      EXPECT_GT(scene.copies[j].colour.a, scene.copies[j - 1].colour.a);
    }
  }
  EXPECT_FLOAT_EQ(scene.copies.back().colour.a, render::palette::ghost.a);
  ASSERT_EQ(scene.paths.size(), 1u);
  ASSERT_EQ(scene.paths[0].points.size(), 3u);
  EXPECT_LT((scene.paths[0].points[2] - (kDumbbellCentre + Vec3(0.25, 0.15, 0))).norm(), 1e-12);
  EXPECT_TRUE(scene.paths[0].mark_ends);
}

// The centre's path, near black, seen through the surfaces.
bool is_dark(const Pixel& p) {
  return std::max({r(p), g(p), b(p)}) < 120;
}

// The mesh moved rigidly.
SurfaceMesh moved(SurfaceMesh mesh, const Eigen::Isometry3d& motion) {
  for (Vec3& v : mesh.vertices) v = motion * v;
  return mesh;
}

// Checks the image of a scene with an escape path (added last): inside the silhouette of the end
// pose, where no other copy, the object and no line cover it, the pixels are ghost coloured;
// inside the object's own silhouette, away from the copies, they are not; the centre's path is
// dark where it projects.
void expect_escape_path_drawn(const render::RenderScene& scene, const render::Image& im,
                              const render::ViewCamera& cam) {
  ASSERT_FALSE(scene.copies.empty());
  const std::size_t n = std::size_t(im.width) * im.height;
  const std::vector<bool> start = silhouette(scene.object, cam, im.width, im.height);
  const std::vector<bool> end =
      silhouette(moved(scene.object, scene.copies.back().motion), cam, im.width, im.height);
  std::vector<bool> others(n, false);
  for (std::size_t c = 0; c + 1 < scene.copies.size(); ++c) {
    const std::vector<bool> m =
        silhouette(moved(scene.object, scene.copies[c].motion), cam, im.width, im.height);
    for (std::size_t i = 0; i < n; ++i) others[i] = others[i] || m[i];
  }
  std::vector<std::vector<Eigen::Vector2d>> lines;
  for (const render::PathDrawing& p : scene.paths) {
    lines.emplace_back();
    for (const Vec3& q : p.points) lines.back().push_back(*cam.project(q));
  }
  for (const render::LoopDrawing& l : scene.loops)
    for (const Polyline& t : l.loop.tools) {
      lines.emplace_back();
      for (const Vec3& q : t) lines.back().push_back(*cam.project(q));
    }
  auto near_line = [&](int x, int y) {
    for (const auto& line : lines)
      for (std::size_t i = 0; i + 1 < line.size(); ++i)
        if (distance_to_segment({x + 0.5, y + 0.5}, line[i], line[i + 1]) < 6) return true;
    for (const auto& line : lines)
      for (const Eigen::Vector2d& q : line)
        if ((q - Eigen::Vector2d(x + 0.5, y + 0.5)).norm() < 10) return true;  // end dots
    return false;
  };
  int end_only = 0, end_covered = 0, start_only = 0;
  double end_blue = 0, start_blue = 0;
  for (int y = cam.y + 1; y + 1 < cam.y + cam.height; ++y)
    for (int x = cam.x + 1; x + 1 < cam.x + cam.width; ++x) {
      // Away from silhouette edges: the pixel and its four neighbours agree.
      auto inside = [&](const std::vector<bool>& m) {
        const std::size_t i = std::size_t(y) * im.width + x;
        return m[i] && m[i - 1] && m[i + 1] && m[i - im.width] && m[i + im.width];
      };
      auto touches = [&](const std::vector<bool>& m) {
        const std::size_t i = std::size_t(y) * im.width + x;
        return m[i] || m[i - 1] || m[i + 1] || m[i - im.width] || m[i + im.width];
      };
      if (near_line(x, y)) continue;
      const Pixel p = im.pixel(x, y);
      if (inside(end) && !touches(start) && !touches(others)) {
        ++end_only;
        end_covered += !is_background(p) && r(p) - b(p) >= 12;  // warm, drawn
        end_blue += b(p);
      }
      if (inside(start) && !touches(end) && !touches(others)) {
        ++start_only;
        start_blue += b(p);
      }
    }
  EXPECT_GT(end_only, 100);
  EXPECT_GT(double(end_covered) / end_only, 0.98) << end_covered << " of " << end_only;
  // Paler than the object: the white behind shows through more.
  if (start_only > 50) {
    EXPECT_GT(end_blue / end_only, start_blue / start_only + 25);
  }
  // The centre's path (the escape path drawn last of the paths) is dark along its length.
  const std::vector<Eigen::Vector2d>& centre = lines[scene.paths.size() - 1];
  int hits = 0, samples = 0;
  for (std::size_t i = 0; i + 1 < centre.size(); ++i)
    for (int k = 1; k < 8; ++k, ++samples)
      hits += found_near(im, centre[i] + (centre[i + 1] - centre[i]) * (k / 8.0), 1, is_dark);
  EXPECT_EQ(hits, samples);
}

TEST(EscapePath, GhostShowsAtTheEndPoseAndTheCentresPathIsDrawn) {
  render::RenderScene scene;
  scene.object = dumbbell();
  render::add_escape_path(scene, l_shaped_path());
  for (int views : {1, 4}) {
    render::RenderOptions o;
    o.width = 480;
    o.height = 360;
    o.views = views;
    const render::Image im = render::render_scene(scene, o);
    const auto cams = render::scene_cameras(scene, o);
    for (const auto& cam : cams) {
      SCOPED_TRACE("views " + std::to_string(views) + ", view at " + std::to_string(cam.x) + "," +
                   std::to_string(cam.y));
      expect_escape_path_drawn(scene, im, cam);
    }
  }
  // The same bytes again.
  EXPECT_EQ(render::render_scene(scene, small_options(1)).rgb,
            render::render_scene(scene, small_options(1)).rgb);
}

// An escape pose as a plan report writes it.
nlohmann::json pose_json(const Eigen::Isometry3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    rows.push_back({m.linear()(r, 0), m.linear()(r, 1), m.linear()(r, 2)});
  return {{"translation", {m.translation().x(), m.translation().y(), m.translation().z()}},
          {"rotation", rows}};
}

// A `plan --json` output by hand: the cage held (no escape), the opened control's second run
// escaped along `path`.
nlohmann::json plan_document(const std::vector<Eigen::Isometry3d>& path) {
  nlohmann::json poses = nlohmann::json::array();
  for (const Eigen::Isometry3d& m : path) poses.push_back(pose_json(m));
  const nlohmann::json held = {{"seed", 1}, {"outcome", "no escape"}};
  return {{"object", "dumbbell"},
          {"caged", {{"escapes", 0}, {"results", {held}}}},
          {"opened",
           {{"escapes", 1},
            {"results", {held, {{"seed", 2}, {"outcome", "escaped"}, {"path", poses}}}}}}};
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(RenderCommand, EscapePathDrawsTheGhostsWhereTheyProjectAndRefusesBadPlans) {
  const std::string dir = cagebench::testing::fresh_temp_dir("render_escape_path");
  using cagebench::testing::shell_quote;
  const std::string mesh = dir + "/dumbbell.off", plan = dir + "/plan.json";
  cagebench::write_mesh(mesh, dumbbell());
  write_text(plan, plan_document(l_shaped_path()).dump());
  const std::string png = dir + "/path.png";
  const std::string size = " --width 480 --height 360 --caption 'escape path'";
  const auto r = cagebench::testing::run_cagebench("render " + shell_quote(mesh) + " --out " +
                                                   shell_quote(png) + " --escape-path " +
                                                   shell_quote(plan) + size + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["drawn"]["escape_path"]["poses"], 3);
  EXPECT_EQ(out["drawn"]["escape_path"]["copies"], 8);
  EXPECT_EQ(out["drawn"]["escape_path"]["report"], "opened");
  EXPECT_TRUE(out["drawn"]["escape_path"]["run"].is_null());
  EXPECT_NEAR(out["drawn"]["escape_path"]["length"].get<double>(), 0.4, 1e-9);

  // The scene the command drew, rebuilt here, gives the cameras to check the pixels with.
  render::RenderScene scene;
  scene.object = cagebench::read_mesh(mesh);
  render::add_escape_path(scene,
                          cagebench::escape_path_from_json(cagebench::read_json_file(plan), plan));
  scene.caption = {"escape path"};
  render::RenderOptions o;
  o.width = 480;
  o.height = 360;
  int w = 0, h = 0, channels = 0;
  unsigned char* pixels = stbi_load(png.c_str(), &w, &h, &channels, 3);
  ASSERT_NE(pixels, nullptr);
  render::Image im;
  im.width = w;
  im.height = h;
  im.rgb.assign(pixels, pixels + std::size_t(w) * h * 3);
  stbi_image_free(pixels);
  ASSERT_EQ(w, o.width);
  ASSERT_EQ(h, o.height);
  expect_escape_path_drawn(scene, im, render::scene_cameras(scene, o)[0]);

  // Run 1 is the first that escaped: the same image. Without the path the image differs.
  const std::string run1 = dir + "/run1.png", plain = dir + "/plain.png";
  EXPECT_EQ(run_cagebench("render " + shell_quote(mesh) + " --out " + shell_quote(run1) +
                          " --escape-path " + shell_quote(plan) + " --escape-run 1" + size),
            0);
  EXPECT_EQ(file_text(run1), file_text(png));
  EXPECT_EQ(run_cagebench("render " + shell_quote(mesh) + " --out " + shell_quote(plain) + size),
            0);
  EXPECT_NE(file_text(plain), file_text(png));

  // Bad plans: exit 2, one line on stderr, nothing written.
  write_text(dir + "/held.json",
             R"({"caged": {"escapes": 0, "results": [{"seed": 1, "outcome": "no escape"}]}})");
  write_text(dir + "/broken.json", R"({"results": [{"outcome": "escaped", "path": [)");
  nlohmann::json short_pose = plan_document(l_shaped_path());
  short_pose["opened"]["results"][1]["path"][1]["translation"] = {0.25, 0};
  write_text(dir + "/short_pose.json", short_pose.dump());
  const std::string bad = dir + "/bad.png";
  for (const std::string& args :
       {" --escape-path " + shell_quote(dir + "/held.json"),        // no run escaped
        " --escape-path " + shell_quote(plan) + " --escape-run 0",  // that run did not escape
        " --escape-path " + shell_quote(plan) + " --escape-run 2",  // no such run
        " --escape-path " + shell_quote(plan) + " --escape-run -1",
        " --escape-path " + shell_quote(dir + "/broken.json"),  // not JSON
        " --escape-path " + shell_quote(dir + "/short_pose.json"),
        " --escape-path " + shell_quote(dir + "/missing.json"),
        std::string(" --escape-run 1")}) {  // without --escape-path
    SCOPED_TRACE(args);
    const auto refused = cagebench::testing::run_cagebench("render " + shell_quote(mesh) +
                                                           " --out " + shell_quote(bad) + args);
    EXPECT_EQ(refused.exit_code, 2);
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    EXPECT_FALSE(std::filesystem::exists(bad));
  }
  std::filesystem::remove_all(dir);
}

// The pale ghost: lighter than the object (most of its pixels: where several layers stack, it
// darkens), still warm, not white.
bool is_ghost(const Pixel& p) {
  return !is_background(p) && b(p) >= 170 && r(p) - b(p) >= 12 && r(p) >= g(p) && g(p) >= b(p);
}

TEST(RenderCommand, EscapePathFromThePlanCommandAndWithTheSynthesisedGrippers) {
  const std::string dir = cagebench::testing::fresh_temp_dir("render_plan_path");
  using cagebench::testing::shell_quote;
  // A thin dumbbell in an open loop about its bar (a 30 mm arc left out): the planner finds the
  // way out through the gap.
  const std::string mesh = dir + "/dumbbell.off", loop = dir + "/loop.json",
                    plan = dir + "/plan.json";
  ASSERT_EQ(run_cagebench("object dumbbell --param r=0.008 --out " + shell_quote(mesh)), 0);
  nlohmann::json arc = nlohmann::json::array();
  const double left_out = 0.03 / 0.02;  // radians of the arc left out
  for (int i = 0; i <= 48; ++i) {
    const double a = left_out / 2 + (2 * M_PI - left_out) * i / 48;
    arc.push_back({0.02 * std::cos(a), 0.02 * std::sin(a), 0.15});
  }
  write_text(loop, nlohmann::json{{"tools", {arc}}}.dump());
  const auto planned =
      cagebench::testing::run_cagebench("plan " + shell_quote(mesh) + " --loop " +
                                        shell_quote(loop) + " --runs 1 --time 5 --quiet --json");
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  write_text(plan, planned.out);
  const nlohmann::json report = nlohmann::json::parse(planned.out);
  ASSERT_EQ(report["caged"]["escapes"], 1);
  const std::size_t poses = report["caged"]["results"][0]["path"].size();

  const std::string with = dir + "/with.png", without = dir + "/without.png";
  const std::string common =
      " --loop " + shell_quote(loop) + " --width 320 --height 240 --caption 'plan'";
  const auto r = cagebench::testing::run_cagebench("render " + shell_quote(mesh) + " --out " +
                                                   shell_quote(with) + common + " --escape-path " +
                                                   shell_quote(plan) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["drawn"]["escape_path"]["poses"], poses);
  EXPECT_EQ(out["drawn"]["escape_path"]["report"], "caged");
  EXPECT_GE(out["drawn"]["escape_path"]["copies"].get<int>(), 1);
  ASSERT_EQ(
      run_cagebench("render " + shell_quote(mesh) + " --out " + shell_quote(without) + common), 0);
  EXPECT_NE(file_text(with), file_text(without));

  // With a scene and --grippers: the gripper is drawn along with the ghosts.
  const std::string scene = std::string(CAGEBENCH_SOURCE_DIR) + "/scenes/dumbbell.json";
  const std::string grippers = dir + "/grippers.png";
  const auto g = cagebench::testing::run_cagebench(
      "render " + shell_quote(scene) + " --grippers --out " + shell_quote(grippers) +
      " --width 320 --height 240 --escape-path " + shell_quote(plan) + " --json");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_EQ(nlohmann::json::parse(g.out)["drawn"]["escape_path"]["poses"], poses);
  int w = 0, h = 0, channels = 0;
  unsigned char* pixels = stbi_load(grippers.c_str(), &w, &h, &channels, 3);
  ASSERT_NE(pixels, nullptr);
  int gripper = 0, ghost = 0;
  for (int i = 0; i < w * h; ++i) {
    const Pixel p{pixels[3 * i], pixels[3 * i + 1], pixels[3 * i + 2]};
    gripper += steel(p);
    ghost += is_ghost(p);
  }
  stbi_image_free(pixels);
  EXPECT_GT(gripper, w * h / 200);
  EXPECT_GT(ghost, w * h / 50);
  std::filesystem::remove_all(dir);
}

}  // namespace
