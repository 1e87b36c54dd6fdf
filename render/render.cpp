#include "cagebench/render/render.hpp"

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"

#include <GL/osmesa.h>

#include <Eigen/Eigenvalues>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_easy_font.h>
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace cagebench::render {
namespace {

constexpr double kFovY = 30.0 * M_PI / 180.0;  // vertical field of view of every view
constexpr double kFill = 0.88;                 // fraction of a view the scene may fill
constexpr int kFontLine = 12;                  // stb_easy_font's line height at scale 1
constexpr float kLineOverlay = 0.55f;          // opacity of lines redrawn over the surface

// OSMesa contexts must not be used from two threads at once.
std::mutex& render_mutex() {
  static std::mutex m;
  return m;
}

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

const char* view_name(int i) {
  static const char* names[4] = {"oblique", "front", "top", "side"};
  return names[i];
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

// Per-corner normals: the area-weighted vertex normal, or the face normal where the surface
// bends by more than 45 degrees (sharp edges stay sharp).
std::vector<Vec3> corner_normals(const SurfaceMesh& mesh) {
  std::vector<Vec3> vertex_normal(mesh.vertices.size(), Vec3::Zero());
  std::vector<Vec3> face_normal(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                       .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    face_normal[f] = n.normalized();
    for (int k = 0; k < 3; ++k) vertex_normal[t[k]] += n;
  }
  for (Vec3& n : vertex_normal) n.normalize();
  std::vector<Vec3> normals(3 * mesh.faces.size());
  const double cos_crease = std::cos(M_PI / 4);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3& vn = vertex_normal[mesh.faces[f][k]];
      normals[3 * f + k] = vn.dot(face_normal[f]) > cos_crease ? vn : face_normal[f];
    }
  return normals;
}

void load_matrix(GLenum mode, const Eigen::Matrix4d& m) {
  glMatrixMode(mode);
  glLoadMatrixd(m.data());  // Eigen is column-major, as OpenGL expects
}

void set_colour(const Colour& c, float alpha) {
  glColor4f(c.r, c.g, c.b, alpha);
}

void draw_polyline(const Polyline& points, float width) {
  glLineWidth(width);
  glBegin(GL_LINE_STRIP);
  for (const Vec3& p : points) glVertex3d(p.x(), p.y(), p.z());
  glEnd();
  glPointSize(width);  // fills the joints of wide lines
  glBegin(GL_POINTS);
  for (const Vec3& p : points) glVertex3d(p.x(), p.y(), p.z());
  glEnd();
}

void draw_dashed(const Vec3& a, const Vec3& b, double dash, float width) {
  const int dashes = std::max(3, int(std::lround((b - a).norm() / (2 * dash))));
  const int pieces = 2 * dashes - 1;
  glLineWidth(width);
  glBegin(GL_LINES);
  for (int j = 0; j < dashes; ++j) {
    const Vec3 p = a + (b - a) * (2.0 * j / pieces), q = a + (b - a) * ((2.0 * j + 1) / pieces);
    glVertex3d(p.x(), p.y(), p.z());
    glVertex3d(q.x(), q.y(), q.z());
  }
  glEnd();
}

void draw_box(const ColouredBox& drawn) {
  const OrientedBox& box = drawn.box;
  static const int quads[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3},
                                  {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  static const double normals[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                       {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  Vec3 corner[8];
  for (int c = 0; c < 8; ++c) {
    const Vec3 l((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
    corner[c] = box.center + box.rotation * l.cwiseProduct(box.half_extents);
  }
  set_colour(drawn.colour, drawn.colour.a);
  glBegin(GL_QUADS);
  for (int q = 0; q < 6; ++q) {
    const Vec3 n = box.rotation * Vec3(normals[q][0], normals[q][1], normals[q][2]);
    glNormal3d(n.x(), n.y(), n.z());
    for (int k = 0; k < 4; ++k)
      glVertex3d(corner[quads[q][k]].x(), corner[quads[q][k]].y(), corner[quads[q][k]].z());
  }
  glEnd();
}

void draw_mesh(const ColouredMesh& drawn) {
  const SurfaceMesh& m = drawn.mesh;
  set_colour(drawn.colour, drawn.colour.a);
  glBegin(GL_TRIANGLES);
  for (const auto& f : m.faces) {
    const Vec3 &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    glNormal3d(n.x(), n.y(), n.z());
    for (const Vec3* v : {&a, &b, &c}) glVertex3d(v->x(), v->y(), v->z());
  }
  glEnd();
}

// Text drawn with stb_easy_font, top left corner at (x, y) in pixels of the rendered buffer
// (y down), glyphs scaled by `scale`.
void draw_text(const std::string& text, float x, float y, float scale) {
  std::string ascii = text;
  for (char& c : ascii)
    if (c < 32 || c > 126) c = '?';
  std::vector<char> buffer(ascii.size() * 300 + 1024);
  const int quads = stb_easy_font_print(0, 0, ascii.data(), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size()));
  glMatrixMode(GL_MODELVIEW);
  glPushMatrix();
  glTranslatef(x, y, 0);
  glScalef(scale, scale, 1);
  glEnableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(2, GL_FLOAT, 16, buffer.data());
  glDrawArrays(GL_QUADS, 0, quads * 4);
  glDisableClientState(GL_VERTEX_ARRAY);
  glPopMatrix();
}

// The triangles of the object and of its copies as corner arrays (positions, normals, colours),
// drawn back to front all together.
struct SurfaceArrays {
  std::vector<float> positions, normals, colours;
  std::vector<Eigen::Vector3d> centroids;
};

SurfaceArrays surface_arrays(const RenderScene& scene) {
  const SurfaceMesh& mesh = scene.object;
  SurfaceArrays a;
  const std::vector<Vec3> normals = corner_normals(mesh);
  const std::size_t placements = 1 + scene.copies.size();
  a.positions.reserve(placements * 9 * mesh.faces.size());
  a.normals.reserve(placements * 9 * mesh.faces.size());
  a.colours.reserve(placements * 12 * mesh.faces.size());
  a.centroids.reserve(placements * mesh.faces.size());
  for (std::size_t placement = 0; placement < placements; ++placement) {
    const ObjectCopy* copy = placement == 0 ? nullptr : &scene.copies[placement - 1];
    const Colour& colour = copy ? copy->colour : scene.object_colour;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      Vec3 c = Vec3::Zero();
      for (int k = 0; k < 3; ++k) {
        const Vec3& v = mesh.vertices[mesh.faces[f][k]];
        const Vec3 p = copy ? Vec3(copy->motion * v) : v;
        const Vec3 n = copy ? Vec3(copy->motion.linear() * normals[3 * f + k]) : normals[3 * f + k];
        c += p / 3;
        for (int i = 0; i < 3; ++i) {
          a.positions.push_back(float(p[i]));
          a.normals.push_back(float(n[i]));
        }
        a.colours.insert(a.colours.end(), {colour.r, colour.g, colour.b, colour.a});
      }
      a.centroids.push_back(c);
    }
  }
  return a;
}

void draw_surface(const SurfaceArrays& a, const Eigen::Matrix4d& view) {
  const std::size_t n = a.centroids.size();
  std::vector<double> depth(n);
  const Eigen::RowVector3d row = view.block<1, 3>(2, 0);
  for (std::size_t f = 0; f < n; ++f) depth[f] = row.dot(a.centroids[f]);
  std::vector<unsigned> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](unsigned i, unsigned j) {
    return depth[i] != depth[j] ? depth[i] < depth[j] : i < j;  // farthest (most negative) first
  });
  std::vector<unsigned> elements(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (unsigned k = 0; k < 3; ++k) elements[3 * i + k] = 3 * order[i] + k;
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, a.positions.data());
  glNormalPointer(GL_FLOAT, 0, a.normals.data());
  glColorPointer(4, GL_FLOAT, 0, a.colours.data());
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(elements.size()), GL_UNSIGNED_INT,
                 elements.data());
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
}

void set_up_lights() {
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();  // lights fixed to the camera
  const GLfloat key_pos[4] = {-0.35f, 0.55f, 1.0f, 0.0f};
  const GLfloat key_diffuse[4] = {0.75f, 0.75f, 0.75f, 1};
  const GLfloat key_specular[4] = {0.35f, 0.35f, 0.35f, 1};
  const GLfloat fill_pos[4] = {0.6f, -0.4f, 0.5f, 0.0f};
  const GLfloat fill_diffuse[4] = {0.3f, 0.3f, 0.32f, 1};
  const GLfloat none[4] = {0, 0, 0, 1};
  const GLfloat ambient[4] = {0.28f, 0.28f, 0.28f, 1};
  glLightfv(GL_LIGHT0, GL_POSITION, key_pos);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, key_specular);
  glLightfv(GL_LIGHT1, GL_POSITION, fill_pos);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
  glLightfv(GL_LIGHT1, GL_SPECULAR, none);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  const GLfloat specular[4] = {0.4f, 0.4f, 0.4f, 1};
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 40);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_COLOR_MATERIAL);
  glEnable(GL_NORMALIZE);
}

// The process's OSMesa context (made once: creating one and compiling its shaders costs more
// than drawing a scene), bound to a buffer for the duration of one render and released after,
// so that the next render may run on another thread. Every render starts from the same GL state
// (glPushAttrib / glPopAttrib around it). Use only under render_mutex().
class BoundContext {
 public:
  BoundContext(std::vector<std::uint8_t>& buffer, int width, int height) {
    static const OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!context) throw std::runtime_error("OSMesa: cannot create an off-screen context");
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OSMesa: cannot bind a " + std::to_string(width) + "x" +
                               std::to_string(height) + " buffer");
    glPushAttrib(GL_ALL_ATTRIB_BITS);
    glPushClientAttrib(GL_CLIENT_ALL_ATTRIB_BITS);
  }
  ~BoundContext() {
    glPopClientAttrib();
    glPopAttrib();
    glFinish();
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  }
  BoundContext(const BoundContext&) = delete;
  BoundContext& operator=(const BoundContext&) = delete;
};

void append_to_string(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), size);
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
  const double dash = 0.02 * (hi - lo).norm();
  const SurfaceArrays surface = surface_arrays(scene);
  const int band = caption_band_height(scene, o);
  const double tscale = text_scale(o);

  std::vector<std::uint8_t> buffer(std::size_t(W) * H * 4);
  {
    std::lock_guard<std::mutex> lock(render_mutex());
    BoundContext context(buffer, W, H);
    GLint max_dims[2] = {0, 0};
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_dims);
    if (W > max_dims[0] || H > max_dims[1])
      throw InputError("render: " + std::to_string(W) + "x" + std::to_string(H) +
                       " rendered pixels exceed the rasteriser's limit " +
                       std::to_string(max_dims[0]) + "x" + std::to_string(max_dims[1]) +
                       " (lower the size or the supersampling)");
    glDisable(GL_DITHER);
    glClearColor(o.background.r, o.background.g, o.background.b, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glShadeModel(GL_SMOOTH);
    glEnable(GL_SCISSOR_TEST);
    // Paths (with end marks) and loops (with dashed gaps), unlit, at opacity `alpha`.
    auto draw_lines = [&](float alpha) {
      for (const PathDrawing& p : scene.paths) {
        set_colour(p.colour, alpha);
        draw_polyline(p.points, p.width * ss);
        if (p.mark_ends && !p.points.empty()) {
          glEnable(GL_POINT_SMOOTH);
          glEnable(GL_BLEND);
          glPointSize(p.width * ss * 3);
          glBegin(GL_POINTS);
          glVertex3d(p.points.front().x(), p.points.front().y(), p.points.front().z());
          glVertex3d(p.points.back().x(), p.points.back().y(), p.points.back().z());
          glEnd();
          if (alpha >= 1) glDisable(GL_BLEND);
          glDisable(GL_POINT_SMOOTH);
        }
      }
      for (const LoopDrawing& l : scene.loops) {
        const std::size_t n = l.loop.tools.size();
        for (std::size_t i = 0; i < n; ++i) {
          const Polyline& tool = l.loop.tools[i];
          const Polyline& next = l.loop.tools[(i + 1) % n];
          if (tool.empty()) continue;
          set_colour(l.tool_colour, alpha);
          draw_polyline(tool, l.width * ss);
          if (next.empty() || (next.front() - tool.back()).norm() <= 1e-12 * (hi - lo).norm())
            continue;
          set_colour(l.gap_colour, alpha);
          draw_dashed(tool.back(), next.front(), dash, l.width * ss);
        }
      }
    };
    for (const ViewCamera& cam : cameras) {
      const int vx = cam.x * ss, vy = (o.height - cam.y - cam.height) * ss;
      glViewport(vx, vy, cam.width * ss, cam.height * ss);
      glScissor(vx, vy, cam.width * ss, cam.height * ss);
      glClear(GL_DEPTH_BUFFER_BIT);
      load_matrix(GL_PROJECTION, cam.projection);
      set_up_lights();
      load_matrix(GL_MODELVIEW, cam.view);
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LEQUAL);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);

      // Opaque things first: gripper links (lit), then paths and loops (unlit).
      glEnable(GL_LIGHTING);
      for (const ColouredBox& b : scene.boxes)
        if (b.colour.a >= 1) draw_box(b);
      for (const ColouredMesh& m : scene.meshes)
        if (m.colour.a >= 1) draw_mesh(m);
      glDisable(GL_LIGHTING);
      draw_lines(1);
      // Translucent boxes blended over the lines inside and behind them, not writing depth.
      glEnable(GL_LIGHTING);
      glEnable(GL_BLEND);
      glDepthMask(GL_FALSE);
      for (const ColouredBox& b : scene.boxes)
        if (b.colour.a < 1) draw_box(b);
      for (const ColouredMesh& m : scene.meshes)
        if (m.colour.a < 1) draw_mesh(m);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
      glDisable(GL_LIGHTING);

      // The object's surface: blended over what is behind and inside it, back to front, not
      // writing depth, pushed slightly back so that lines lying on it stay in front.
      if (!scene.object.faces.empty()) {
        glEnable(GL_LIGHTING);
        glEnable(GL_BLEND);
        glDepthMask(GL_FALSE);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(1.0f, 2.0f);
        draw_surface(surface, cam.view);
        glDisable(GL_POLYGON_OFFSET_FILL);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
        glDisable(GL_LIGHTING);
        // Lines again, half transparent, where they were drawn (depth equal): the parts inside
        // or behind the object keep their colour, tinted by the surface.
        glEnable(GL_BLEND);
        draw_lines(kLineOverlay);
        glDisable(GL_BLEND);
      }
    }

    // Labels and caption in image pixels (y down).
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_LIGHTING);
    glViewport(0, 0, W, H);
    Eigen::Matrix4d ortho = Eigen::Matrix4d::Identity();
    ortho(0, 0) = 2.0 / W, ortho(0, 3) = -1;
    ortho(1, 1) = -2.0 / H, ortho(1, 3) = 1;
    ortho(2, 2) = -1;
    load_matrix(GL_PROJECTION, ortho);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    const float text = float(tscale * ss);
    glColor3f(0.45f, 0.45f, 0.45f);
    if (cameras.size() > 1)
      for (std::size_t v = 0; v < cameras.size(); ++v)
        draw_text(view_name(int(v)), float(std::round(cameras[v].x + 4 * tscale) * ss),
                  float(std::round(cameras[v].y + 4 * tscale) * ss), text);
    if (band > 0) {
      const float top = float((o.height - band) * ss);
      glColor3f(0.8f, 0.8f, 0.8f);
      glBegin(GL_QUADS);
      const float inset = float(std::round(4 * tscale) * ss);
      glVertex2f(inset, top);
      glVertex2f(float(W) - inset, top);
      glVertex2f(float(W) - inset, top + ss);
      glVertex2f(inset, top + ss);
      glEnd();
      glColor3f(0.1f, 0.1f, 0.1f);
      for (std::size_t i = 0; i < scene.caption.size(); ++i)
        draw_text(scene.caption[i], float(std::round(8 * tscale) * ss),
                  top + float(std::round((4 + double(i) * kFontLine) * tscale) * ss), text);
    }
    glFinish();
  }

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
