#pragma once
// The interactive result viewer: an HTML page with the result tables and, per scene, a three.js
// 3D view of what the result images show (the object semi-transparent, neck and fork paths, loops
// with their gaps dashed, gripper link boxes, escape paths), the certificate's verdict and figures,
// and a toggle per layer. The page opens from file:// with no network: three.js (npm package
// `three`, installed by scripts/setup.sh) is copied next to it as a classic script.

#include "cagebench/bench/table.hpp"
#include "cagebench/geometry/types.hpp"
#include "cagebench/render/render.hpp"

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>
#include <vector>

namespace cagebench::cli {

// One scene of the page: what the result image of it draws (the same RenderScene, so that the
// page's first camera is the image's: render::scene_cameras with one view at 1024 x 768), and
// the lines stating its verdict and figures.
struct ViewerScene {
  std::string name;
  render::RenderScene drawing;
  std::vector<std::string> figures;
  std::string headline;  // the verdict the scene list shows: the cage's, else the first loop's
  std::string note;      // what could not be shown (e.g. the object's file was not found)
};

// The scene a result document shows, drawn on `object` (may be empty): a scene result of a
// suite (its "features", "loops" and "synthesis": necks, forks, the surface loops, the gripper(s)
// at their poses and the caging loop read off them), or the JSON of `necks`, `forks`, `loops`,
// `synth` or `plan` (its escape path) --json. The grippers are those of `gripper_path` (a
// description file, drawn with its visual meshes when it has them). Throws InputError naming
// `file` for a document that is none of these or is malformed.
ViewerScene viewer_scene(const nlohmann::json& document, const std::string& file,
                         const std::string& name, const SurfaceMesh& object,
                         const std::string& gripper_path);

// The gripper description a scene file's synthesis used (its first gripper's), the packaged
// PR2's for a mesh file.
std::string viewer_gripper_path(const std::string& scene_file);

// The page: `title`, the tables, and one 3D view per scene (a list to pick one; the URL's
// ?scene=NAME shows that one first, ?camera=render sizes the view to the image's and keeps its
// camera). three_js is the file name of three.js next to the page. Deterministic.
std::string viewer_page(const std::string& title, const std::vector<Table>& tables,
                        const std::vector<ViewerScene>& scenes, const std::string& three_js);

// Where three.js is: $CAGEBENCH_THREE_JS when set, else node_modules/three/build/three.cjs of
// the source tree; nothing when that file does not exist.
std::optional<std::string> three_js_source();

// The scene file a suite result names (its "file"): looked for as written, then relative to
// `result_dir` and its two parent folders, then by its name in the source tree's scenes/.
std::optional<std::string> find_viewer_scene_file(const std::string& file,
                                                  const std::string& result_dir);

// The name of three.js next to a page.
inline constexpr const char* kThreeJsName = "three.cjs.js";

// Writes the page to `html_path` and three.js next to it (both atomically). Throws InputError
// when three.js is not installed (naming the path looked at and scripts/setup.sh).
void write_viewer(const std::string& html_path, const std::string& title,
                  const std::vector<Table>& tables, const std::vector<ViewerScene>& scenes);

// The index.html of a suite's result folder `out_dir`: its tables and every scene of the result
// documents (each one's object loaded from its scene file, looked for as written, next to
// out_dir and in the source tree's scenes/). Writes nothing but says why on stderr when three.js
// is not installed. Returns whether the page was written.
bool write_suite_viewer(const std::string& out_dir, const std::string& suite_name,
                        const std::vector<Table>& tables,
                        const std::vector<nlohmann::json>& documents);

}  // namespace cagebench::cli
