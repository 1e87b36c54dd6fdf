#include "cagebench/render/render.hpp"

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/render/draw_views.hpp"

#include <dlfcn.h>

#include <Eigen/Eigenvalues>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace cagebench::render {
namespace {

constexpr double kFovY = 30.0 * M_PI / 180.0;  // vertical field of view of every view
constexpr double kFill = 0.88;                 // fraction of a view the scene may fill

// Every point the scene draws, for framing.
std::vector<Vec3> scene_points(const RenderScene& scene) {
  std::vector<Vec3> points = scene.object.vertices;
  for (const ObjectCopy& copy : scene.copies)
    for (const Vec3& v : scene.object.vertices) points.push_back(copy.motion * v);
  for (const PathDrawing& p : scene.paths)
    points.insert(points.end(), p.points.begin(), p.points.end());
  for (const LoopDrawing& l : scene.loops)
    for (const Polyline& t : l.loop.tools) points.insert(points.end(), t.begin(), t.end());
  for (const ColouredMesh& drawn : scene.meshes)
    points.insert(points.end(), drawn.mesh.vertices.begin(), drawn.mesh.vertices.end());
  for (const ColouredBox& drawn : scene.boxes)
    for (int c = 0; c < 8; ++c) {
      const OrientedBox& b = drawn.box;
      const Vec3 corner((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
      points.push_back(b.center + b.rotation * corner.cwiseProduct(b.half_extents));
    }
  return points;
}

// Glyph scale of the caption font: grows with the image, in steps of one half.
double text_scale(const RenderOptions& o) {
  return std::max(1.0, std::round(std::min(o.width, o.height) / 192.0) / 2);
}

// The view rectangles of the tiled layout, above the caption band.
struct Rect {
  int x, y, width, height;
};
std::vector<Rect> view_rects(const RenderOptions& o, int band) {
  const int h = o.height - band;
  std::vector<Rect> rects;
  if (o.views == 1) {
    rects.push_back({0, 0, o.width, h});
  } else if (o.views == 2) {
    if (o.width >= h)
      rects = {{0, 0, o.width / 2, h}, {o.width / 2, 0, o.width - o.width / 2, h}};
    else
      rects = {{0, 0, o.width, h / 2}, {0, h / 2, o.width, h - h / 2}};
  } else {
    const int w0 = o.width / 2, h0 = h / 2;
    const Rect all[4] = {{0, 0, w0, h0},
                         {w0, 0, o.width - w0, h0},
                         {0, h0, w0, h - h0},
                         {w0, h0, o.width - w0, h - h0}};
    rects.assign(all, all + o.views);
  }
  return rects;
}

// World -> eye matrix of a camera at `eye` looking at `target`.
Eigen::Matrix4d look_at(const Vec3& eye, const Vec3& target, const Vec3& up) {
  const Vec3 f = (target - eye).normalized();
  const Vec3 s = f.cross(up).normalized();
  const Vec3 u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d perspective(double fovy, double aspect, double near, double far) {
  const double t = 1.0 / std::tan(fovy / 2);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (far + near) / (near - far);
  m(2, 3) = 2 * far * near / (near - far);
  m(3, 2) = -1;
  return m;
}

// A camera looking from direction `eye_dir` (unit, from the scene towards the eye) with
// `screen_up` pointing up, placed so that every point fits into the rectangle.
ViewCamera fit_camera(const std::vector<Vec3>& points, const Vec3& eye_dir, const Vec3& screen_up,
                      const Rect& r) {
  const Vec3 f = -eye_dir;
  const Vec3 s = f.cross(screen_up).normalized();
  const Vec3 u = s.cross(f);
  Vec3 lo = points.front(), hi = points.front();
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 c0 = 0.5 * (lo + hi);
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY, z0 = INFINITY,
         z1 = -INFINITY;
  for (const Vec3& p : points) {
    const Vec3 q = p - c0;
    x0 = std::min(x0, s.dot(q)), x1 = std::max(x1, s.dot(q));
    y0 = std::min(y0, u.dot(q)), y1 = std::max(y1, u.dot(q));
    z0 = std::min(z0, eye_dir.dot(q)), z1 = std::max(z1, eye_dir.dot(q));
  }
  const Vec3 target = c0 + 0.5 * (x0 + x1) * s + 0.5 * (y0 + y1) * u;
  const double aspect = double(r.width) / r.height;
  const double tan_y = std::tan(kFovY / 2) * kFill, tan_x = tan_y * aspect;
  const double size = std::max((hi - lo).norm(), 1e-9);
  double distance = z1 + 1e-3 * size;
  for (const Vec3& p : points) {
    const Vec3 q = p - target;
    distance = std::max(distance, eye_dir.dot(q) + std::abs(s.dot(q)) / tan_x);
    distance = std::max(distance, eye_dir.dot(q) + std::abs(u.dot(q)) / tan_y);
  }
  const Vec3 eye = target + distance * eye_dir;
  const double depth_near = distance - (z1 - eye_dir.dot(target - c0));
  const double depth_far = distance - (z0 - eye_dir.dot(target - c0));
  const double near = std::max(0.9 * depth_near, 1e-4 * distance);
  const double far = 1.1 * depth_far + 1e-3 * size;
  ViewCamera cam;
  cam.view = look_at(eye, target, u);
  cam.projection = perspective(kFovY, aspect, near, far);
  cam.x = r.x, cam.y = r.y, cam.width = r.width, cam.height = r.height;
  return cam;
}

void append_to_string(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), size);
}

// The OpenGL back end (draw_views.hpp), loaded once per process from the file kOpenGlModule in
// the folder this library was loaded from. Throws std::runtime_error saying why it cannot be
// loaded; a later call tries again.
DrawViewsFunction opengl_back_end() {
  static std::mutex mutex;
  static DrawViewsFunction draw_views = nullptr;
  std::lock_guard<std::mutex> lock(mutex);
  if (draw_views) return draw_views;
  Dl_info self{};
  if (!dladdr(reinterpret_cast<void*>(&opengl_back_end), &self) || !self.dli_fname)
    throw std::runtime_error("render: cannot tell which file the renderer was loaded from");
  std::string path = self.dli_fname;
  const std::size_t slash = path.rfind('/');
  path = (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) + kOpenGlModule;
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!module)
    throw std::runtime_error(std::string("render: cannot load the OpenGL back end: ") + dlerror());
  void* symbol = dlsym(module, kDrawViewsSymbol);
  if (!symbol) throw std::runtime_error("render: " + path + " has no " + kDrawViewsSymbol);
  draw_views = reinterpret_cast<DrawViewsFunction>(symbol);
  return draw_views;
}

// The centre of the mesh's bounding box and the box's diagonal (the mesh has vertices).
std::pair<Vec3, double> bounding_box_centre(const SurfaceMesh& mesh) {
  Vec3 lo = mesh.vertices.front(), hi = lo;
  for (const Vec3& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  return {0.5 * (lo + hi), (hi - lo).norm()};
}

// The pose a fraction t of the way from a to b: translation linear, rotation along the shortest
// arc (as the planner's state space interpolates).
Eigen::Isometry3d between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = qa.normalized().slerp(t, qb.normalized()).toRotationMatrix();
  m.translation() = (1 - t) * a.translation() + t * b.translation();
  return m;
}

}  // namespace

std::optional<Eigen::Vector2d> ViewCamera::project(const Vec3& p) const {
  const Eigen::Vector4d clip = projection * view * Eigen::Vector4d(p.x(), p.y(), p.z(), 1);
  if (clip.w() <= 0) return std::nullopt;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  if (std::abs(ndc.z()) > 1 || std::abs(ndc.x()) > 1 || std::abs(ndc.y()) > 1) return std::nullopt;
  return Eigen::Vector2d(x + 0.5 * (ndc.x() + 1) * width, y + 0.5 * (1 - ndc.y()) * height);
}

void add_neck(RenderScene& scene, const Neck& neck) {
  scene.paths.push_back({neck.path, palette::neck, 3, true});
}

void add_fork(RenderScene& scene, const DoubleFork& fork) {
  scene.paths.push_back({fork.p, palette::fork_p, 3, true});
  scene.paths.push_back({fork.p_prime, palette::fork_p_prime, 3, true});
}

void add_handle(RenderScene& scene, const Polyline& interior_loop, const Polyline& surface_loop) {
  auto closed = [](Polyline points) {
    if (!points.empty()) points.push_back(points.front());
    return points;
  };
  if (!interior_loop.empty())
    scene.paths.push_back({closed(interior_loop), palette::neck, 3, false});
  if (!surface_loop.empty())
    scene.paths.push_back({closed(surface_loop), palette::surface_loop, 2, false});
}

void add_gripper(RenderScene& scene, const GripperModel& model, const GripperPose& pose,
                 const std::vector<LinkMesh>& visuals) {
  if (visuals.empty()) return add_gripper(scene, model, pose);
  const auto frames = link_frames(model, pose.phi);
  for (const LinkMesh& piece : visuals) {
    ColouredMesh drawn{piece.mesh, palette::gripper_translucent};
    const Eigen::Isometry3d t = pose.palm * frames.at(piece.link);
    for (Vec3& v : drawn.mesh.vertices) v = t * v;
    scene.meshes.push_back(std::move(drawn));
  }
}

void add_gripper(RenderScene& scene, const GripperModel& model, const GripperPose& pose) {
  for (const LinkBox& b : link_boxes(model, pose))
    scene.boxes.push_back({b.box, palette::gripper_translucent});
}

void add_loop(RenderScene& scene, const Loop& loop, LoopKind kind) {
  scene.loops.push_back({loop,
                         kind == LoopKind::kSurface ? palette::surface_loop : palette::caging_loop,
                         palette::gap, 3});
}

std::vector<Eigen::Isometry3d> ghost_poses(const SurfaceMesh& object,
                                           const std::vector<Eigen::Isometry3d>& path,
                                           int max_copies) {
  if (path.empty()) throw InputError("render: the escape path has no poses");
  if (object.vertices.empty()) throw InputError("render: an escape path needs the object drawn");
  if (max_copies < 1)
    throw InputError("render: max_copies " + std::to_string(max_copies) + " is below 1");
  for (const Eigen::Isometry3d& m : path)
    if (!m.matrix().allFinite())
      throw InputError("render: the escape path has a pose that is not finite");
  const auto [centre, size] = bounding_box_centre(object);
  std::vector<double> at(path.size(), 0);  // the centre's arc length at each pose
  for (std::size_t i = 1; i < path.size(); ++i)
    at[i] = at[i - 1] + (path[i] * centre - path[i - 1] * centre).norm();
  const double length = at.back();
  if (!(length > 0) || !(size > 0)) return {path.back()};
  const int count = int(std::clamp(std::floor(10 * length / size), 1.0, double(max_copies)));
  std::vector<Eigen::Isometry3d> poses;
  std::size_t segment = 0;
  for (int j = 1; j < count; ++j) {
    const double s = length * j / count;
    while (segment + 2 < path.size() && at[segment + 1] < s) ++segment;
    const double span = at[segment + 1] - at[segment];
    poses.push_back(between(path[segment], path[segment + 1],
                            span > 0 ? std::clamp((s - at[segment]) / span, 0.0, 1.0) : 1.0));
  }
  poses.push_back(path.back());
  return poses;
}

int add_escape_path(RenderScene& scene, const std::vector<Eigen::Isometry3d>& path,
                    int max_copies) {
  const std::vector<Eigen::Isometry3d> poses = ghost_poses(scene.object, path, max_copies);
  for (std::size_t j = 1; j <= poses.size(); ++j) {
    Colour colour = palette::ghost;
    colour.a *= float(0.5 * (1 + double(j) / double(poses.size())));
    scene.copies.push_back({poses[j - 1], colour});
  }
  const Vec3 centre = bounding_box_centre(scene.object).first;
  Polyline line;
  for (const Eigen::Isometry3d& m : path) line.push_back(m * centre);
  scene.paths.push_back({line, palette::escape_path, 3, true});
  return int(poses.size());
}

std::vector<std::string> caption_lines(const ResultCaption& c) {
  std::vector<std::string> lines;
  if (!c.object.empty()) lines.push_back("object " + c.object);
  if (!c.verdict.empty())
    lines.push_back("verdict " + c.verdict + (c.theorem.empty() ? "" : " (" + c.theorem + ")"));
  std::string numbers;
  auto add = [&](const char* name, const std::optional<double>& v) {
    if (!v) return;
    char text[64];
    std::snprintf(text, sizeof text, "%s%s %.4g", numbers.empty() ? "" : "   ", name, *v);
    numbers += text;
  };
  add("d", c.d);
  add("epsilon", c.epsilon);
  add("diam_S", c.diam_s);
  add("gap", c.gap);
  add("gap reach", c.gap_reach);
  if (!numbers.empty()) lines.push_back(numbers);
  return lines;
}

void validate(const RenderOptions& o) {
  if (o.width < 16 || o.width > 8192)
    throw InputError("render: width " + std::to_string(o.width) + " is outside [16, 8192]");
  if (o.height < 16 || o.height > 8192)
    throw InputError("render: height " + std::to_string(o.height) + " is outside [16, 8192]");
  if (o.views < 1 || o.views > 4)
    throw InputError("render: views " + std::to_string(o.views) + " is outside [1, 4]");
  if (o.supersample < 1 || o.supersample > 4)
    throw InputError("render: supersample " + std::to_string(o.supersample) + " is outside [1, 4]");
  if (double(o.width) * o.height * o.supersample * o.supersample > double(1 << 26))
    throw InputError("render: " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     " with supersample " + std::to_string(o.supersample) +
                     " needs more than 67 million rendered pixels (lower the size or the "
                     "supersampling)");
  if (!(o.up.norm() > 0) || !o.up.allFinite())
    throw InputError("render: the up direction must be a non-zero vector");
}

int caption_band_height(const RenderScene& scene, const RenderOptions& o) {
  if (scene.caption.empty()) return 0;
  const double scale = text_scale(o);
  const int band = int(std::lround((double(scene.caption.size()) * kFontLine + 8) * scale));
  return std::min(band, o.height / 2);
}

std::vector<ViewCamera> scene_cameras(const RenderScene& scene, const RenderOptions& o) {
  validate(o);
  std::vector<Vec3> points = scene_points(scene);
  if (points.empty()) throw InputError("render: the scene is empty");
  for (const Vec3& p : points)
    if (!p.allFinite()) throw InputError("render: the scene has a point that is not finite");
  Vec3 lo = points.front(), hi = points.front();
  for (const Vec3& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if ((hi - lo).norm() < 1e-9)  // a single point: frame a millimetre around it
    for (const Vec3& d : {Vec3(1, 1, 1), Vec3(-1, -1, -1)}) points.push_back(lo + 5e-4 * d);
  const Vec3 up = o.up.normalized();
  // Horizontal axes: `along` is the direction of the scene's largest horizontal spread, `across`
  // (the front view's eye direction) is perpendicular to it.
  const Vec3 helper = std::abs(up.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = (helper - helper.dot(up) * up).normalized(), e2 = up.cross(e1);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Vec3& p : points) mean += Eigen::Vector2d(p.dot(e1), p.dot(e2));
  mean /= double(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Vec3& p : points) {
    const Eigen::Vector2d q = Eigen::Vector2d(p.dot(e1), p.dot(e2)) - mean;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  Eigen::Vector2d axis(1, 0);
  if (eig.eigenvalues()(1) > 1.1 * eig.eigenvalues()(0)) axis = eig.eigenvectors().col(1);
  if (axis.x() < 0 || (axis.x() == 0 && axis.y() < 0)) axis = -axis;
  const Vec3 along = (axis.x() * e1 + axis.y() * e2).normalized();
  const Vec3 across = up.cross(along);  // the eye looks back along -across onto the front

  const double azimuth = 35 * M_PI / 180, elevation = 25 * M_PI / 180;
  const Vec3 oblique =
      (std::cos(elevation) * (std::cos(azimuth) * -across + std::sin(azimuth) * along) +
       std::sin(elevation) * up)
          .normalized();
  const std::vector<Rect> rects = view_rects(o, caption_band_height(scene, o));
  std::vector<ViewCamera> cameras;
  for (int v = 0; v < o.views; ++v) {
    if (v == 0) cameras.push_back(fit_camera(points, oblique, up, rects[v]));
    if (v == 1) cameras.push_back(fit_camera(points, -across, up, rects[v]));
    if (v == 2) cameras.push_back(fit_camera(points, up, across, rects[v]));
    if (v == 3) cameras.push_back(fit_camera(points, along, up, rects[v]));
  }
  return cameras;
}

Image render_scene(const RenderScene& scene, const RenderOptions& o) {
  const std::vector<ViewCamera> cameras = scene_cameras(scene, o);
  const int ss = o.supersample, W = o.width * ss, H = o.height * ss;
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& p : scene_points(scene)) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  std::vector<std::uint8_t> buffer(std::size_t(W) * H * 4);
  ViewDrawing drawing;
  drawing.scene = &scene;
  drawing.options = &o;
  drawing.cameras = &cameras;
  drawing.caption_band = caption_band_height(scene, o);
  drawing.text_scale = text_scale(o);
  drawing.scene_size = (hi - lo).norm();
  opengl_back_end()(drawing, buffer);

  // Flip (OSMesa's rows are bottom-up) and average each supersample block.
  Image image;
  image.width = o.width;
  image.height = o.height;
  image.rgb.resize(std::size_t(o.width) * o.height * 3);
  const unsigned samples = unsigned(ss * ss);
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x)
      for (int c = 0; c < 3; ++c) {
        unsigned sum = 0;
        for (int j = 0; j < ss; ++j) {
          const std::size_t row = std::size_t(H - 1 - (y * ss + j));
          for (int i = 0; i < ss; ++i) sum += buffer[4 * (row * W + x * ss + i) + c];
        }
        image.rgb[3 * (std::size_t(y) * o.width + x) + c] =
            std::uint8_t((sum + samples / 2) / samples);
      }
  return image;
}

std::string encode_png(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != std::size_t(image.width) * image.height * 3)
    throw std::invalid_argument("encode_png: the image's size and pixels disagree");
  std::string png;
  if (!stbi_write_png_to_func(append_to_string, &png, image.width, image.height, 3,
                              image.rgb.data(), image.width * 3))
    throw std::runtime_error("encode_png: the PNG encoder failed");
  return png;
}

void write_png(const std::string& path, const Image& image) {
  write_file_atomic(path, encode_png(image));
}

}  // namespace cagebench::render
