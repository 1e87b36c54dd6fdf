// The OpenGL back end of the renderer (render/draw_views.hpp): a module of its own, linked with
// OSMesa and loaded by render_scene on its first image.

#include "cagebench/render/draw_views.hpp"
#include "cagebench/base/error.hpp"

#include <GL/osmesa.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace cagebench::render {
namespace {

constexpr float kLineOverlay = 0.55f;  // opacity of lines redrawn over the surface

// OSMesa contexts must not be used from two threads at once.
std::mutex& render_mutex() {
  static std::mutex m;
  return m;
}

const char* view_name(int i) {
  static const char* names[4] = {"oblique", "front", "top", "side"};
  return names[i];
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

}  // namespace

extern "C" void cagebench_render_draw_views(const ViewDrawing& drawing,
                                            std::vector<std::uint8_t>& rgba) {
  const RenderScene& scene = *drawing.scene;
  const RenderOptions& o = *drawing.options;
  const std::vector<ViewCamera>& cameras = *drawing.cameras;
  const int ss = o.supersample, W = o.width * ss, H = o.height * ss;
  const int band = drawing.caption_band;
  const double tscale = drawing.text_scale;
  const double dash = 0.02 * drawing.scene_size;  // length of a gap's dashes
  if (rgba.size() != std::size_t(W) * H * 4)
    throw std::invalid_argument("draw_views: the buffer does not hold the image's pixels");
  const SurfaceArrays surface = surface_arrays(scene);
  std::lock_guard<std::mutex> lock(render_mutex());
  BoundContext context(rgba, W, H);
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
        if (next.empty() || (next.front() - tool.back()).norm() <= 1e-12 * drawing.scene_size)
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

// The entry point has the type the loader expects.
static_assert(std::is_same_v<decltype(&cagebench_render_draw_views), DrawViewsFunction>);

}  // namespace cagebench::render
