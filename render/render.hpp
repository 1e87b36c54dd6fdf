#pragma once
// Off-screen images of scenes: the object shaded and semi-transparent, paths inside it, loops
// (with their virtual gap segments drawn dashed), gripper links as boxes, and a caption. Renders
// with a software rasteriser, needs no display, and gives the same bytes for the same scene.

#include "cagebench/geometry/oriented_box.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/robots/gripper.hpp"
#include "cagebench/robots/urdf_gripper.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cagebench::render {

// A colour with channels in [0, 1]; alpha is used for the object's surface and for boxes (a box
// with alpha < 1 is drawn translucent over the lines inside it).
struct Colour {
  float r = 0, g = 0, b = 0, a = 1;
};

// A path drawn as a thick line (neck paths, fork paths p and p').
struct PathDrawing {
  Polyline points;
  Colour colour;
  float width = 3;         // in pixels of the final image
  bool mark_ends = false;  // draw a dot at each end point
};

// A loop: its tool curves in `tool_colour`, its virtual gap segments (tools[i].back() to
// tools[(i + 1) % n].front()) dashed in `gap_colour`. A plain loop has no gaps to draw.
struct LoopDrawing {
  Loop loop;
  Colour tool_colour;
  Colour gap_colour;
  float width = 3;
};

// A solid box in any orientation (a gripper link) and the colour it is drawn in.
struct ColouredBox {
  OrientedBox box;
  Colour colour;
};

// A triangle mesh in world coordinates (a gripper link's visual geometry) and its colour; drawn
// lit with flat shading, translucent (over the lines inside it) when alpha < 1.
struct ColouredMesh {
  SurfaceMesh mesh;
  Colour colour;
};

// The object once more at another pose (e.g. a ghost of it along an escape path), its surface
// drawn in `colour` like the object's: world point = motion * point of the object as given.
struct ObjectCopy {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  Colour colour;
};

// Everything one image shows.
struct RenderScene {
  SurfaceMesh object;                                // may be empty
  Colour object_colour{0.86f, 0.58f, 0.30f, 0.38f};  // alpha < 1: paths inside show through
  std::vector<ObjectCopy> copies;  // the object again at other poses (needs `object`)
  std::vector<PathDrawing> paths;
  std::vector<LoopDrawing> loops;
  std::vector<ColouredBox> boxes;
  std::vector<ColouredMesh> meshes;
  std::vector<std::string> caption;  // one entry per line (ASCII), drawn below the views
};

// The colours every result image uses, so that images read alike.
namespace palette {
inline constexpr Colour neck{0.85f, 0.10f, 0.10f, 1};                     // red
inline constexpr Colour fork_p{0.75f, 0.05f, 0.55f, 1};                   // magenta
inline constexpr Colour fork_p_prime{0.00f, 0.55f, 0.55f, 1};             // teal
inline constexpr Colour surface_loop{0.10f, 0.30f, 0.90f, 1};             // blue
inline constexpr Colour caging_loop{0.45f, 0.20f, 0.75f, 1};              // violet
inline constexpr Colour gap{0.10f, 0.70f, 0.15f, 1};                      // green, dashed
inline constexpr Colour gripper{0.55f, 0.60f, 0.66f, 1};                  // steel grey
inline constexpr Colour gripper_translucent{0.55f, 0.60f, 0.66f, 0.45f};  // links in results
inline constexpr Colour ghost{0.96f, 0.78f, 0.58f, 0.24f};                // the object moved on
inline constexpr Colour escape_path{0.12f, 0.12f, 0.12f, 1};              // near black
}  // namespace palette

// Adds a neck's path (red, end points marked).
void add_neck(RenderScene& scene, const Neck& neck);

// Adds a double fork's paths p (magenta) and p' (teal), end points u, v, u', v' marked.
void add_fork(RenderScene& scene, const DoubleFork& fork);

// Adds a hole of the object: the interior loop h (closed, as a red path with no end marks) around
// which the material closes, and the surface loop around the hole it came from (closed, blue).
// Either may be empty.
void add_handle(RenderScene& scene, const Polyline& interior_loop, const Polyline& surface_loop);
// Adds a gripper at `pose`: every link box (link_boxes) in translucent steel grey, so that the
// caging loop inside the fingers shows.
void add_gripper(RenderScene& scene, const GripperModel& model, const GripperPose& pose);

// Adds a gripper at `pose` drawn with its visual meshes (load_gripper_visuals, in their links'
// frames) in translucent steel grey; with no visual meshes, its link boxes as add_gripper does.
void add_gripper(RenderScene& scene, const GripperModel& model, const GripperPose& pose,
                 const std::vector<LinkMesh>& visuals);

enum class LoopKind { kSurface, kCaging };

// Adds a loop: a surface loop in blue, a caging loop in violet; gap segments dashed green.
void add_loop(RenderScene& scene, const Loop& loop, LoopKind kind);

// The poses at which add_escape_path shows the object along `path` (motions of the object from
// its start placement, start first): evenly spaced by the arc length of the object's centre (the
// centre of its bounding box) along the polyline of its positions, the end pose included, the
// start left out (the object itself is drawn there). Between two poses of the path the pose is
// interpolated as the planner moves: translation linearly, rotation along the shortest arc.
// Gives min(max_copies, floor(10 * length / size)) poses, at least one (the end pose), where
// size is the diagonal of the object's bounding box. Throws InputError when the path is empty,
// the object has no vertices or max_copies < 1.
std::vector<Eigen::Isometry3d> ghost_poses(const SurfaceMesh& object,
                                           const std::vector<Eigen::Isometry3d>& path,
                                           int max_copies = 8);

// Adds an escape path of scene.object (set it first): copies of the object at ghost_poses in the
// pale ghost colour, fainter towards the start (copy j of n at alpha ghost.a * (1 + j / n) / 2,
// the end pose at ghost.a), and the path of its centre through every pose of `path` as a
// near-black line with its ends marked. Returns the number of copies added. Throws as
// ghost_poses.
int add_escape_path(RenderScene& scene, const std::vector<Eigen::Isometry3d>& path,
                    int max_copies = 8);

// The facts a result image states; unset numbers are left out.
struct ResultCaption {
  std::string object;
  std::string verdict;  // e.g. "caged", "not caged", "escaped"
  std::string theorem;  // e.g. "Theorem 15"
  std::optional<double> d, epsilon, diam_s, gap, gap_reach;
};

// The caption lines of a result: "object NAME", "verdict V (THEOREM)", and one line of the
// numbers "d .. epsilon .. diam_S .. gap .. gap reach .." (4 significant digits).
std::vector<std::string> caption_lines(const ResultCaption& caption);

struct RenderOptions {
  int width = 1024;
  int height = 768;
  int views = 1;  // 1 to 4 views tiled: 1 = oblique; 2 adds front; 3 adds top; 4 adds side
  Colour background{1, 1, 1, 1};
  Vec3 up = Vec3::UnitZ();  // the world's up direction: it points up on screen in the side views
  int supersample = 2;      // each output pixel averages supersample^2 rendered samples (1 = none)
};

// An RGB image, rows top to bottom, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  // The pixel at column x, row y (row 0 at the top).
  std::array<std::uint8_t, 3> pixel(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

// The camera of one view: a perspective projection looking at the scene, and the rectangle of
// the image the view fills (pixels of the final image, origin top left).
struct ViewCamera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();        // world -> eye
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();  // eye -> clip (OpenGL conventions)
  int x = 0, y = 0, width = 0, height = 0;                   // the view's rectangle
  // Where world point `p` lands in the final image (x to the right, y down, pixel centres at
  // half-integers), or nothing when it lies outside the view's depth range or rectangle.
  std::optional<Eigen::Vector2d> project(const Vec3& p) const;
};

// Checks the options: width and height in [16, 8192], views in [1, 4], supersample in [1, 4],
// at most 2^26 rendered pixels (width * height * supersample^2), up not zero. Throws InputError
// naming the bad value.
void validate(const RenderOptions& options);

// The height in pixels of the caption band at the bottom of the image (0 without caption).
int caption_band_height(const RenderScene& scene, const RenderOptions& options);

// The cameras of the options.views views, framed on the bounds of everything in the scene.
// Throws InputError when the scene is empty.
std::vector<ViewCamera> scene_cameras(const RenderScene& scene, const RenderOptions& options);

// Renders the scene off-screen. Deterministic: the same scene and options give the same bytes.
// Safe to call from several threads (rendering is serialised). Throws InputError for bad options
// or an empty scene, std::runtime_error when no off-screen context can be made.
Image render_scene(const RenderScene& scene, const RenderOptions& options = {});

// The PNG encoding of `image`.
std::string encode_png(const Image& image);

// Writes `image` as a PNG file atomically (complete or not at all).
void write_png(const std::string& path, const Image& image);

}  // namespace cagebench::render
