// `cagebench view RESULT.json --out FILE.html`: an interactive three.js page of a result (the
// viewer, bench/viewer.hpp).

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/viewer.hpp"
#include "cagebench/render/render.hpp"
#include "cagebench/robots/gripper.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>

namespace cagebench::cli::view_command {
namespace {

const CommandRegistration registration{Command{
    "view",
    "Write an interactive 3D page (three.js, opens from file://) of a result: a suite's "
    "results.json or scene result, or the JSON of necks, forks, loops, synth or plan.",
    85, [](CLI::App& app) {
      struct Options {
        std::string result;
        std::string out;
        std::string object;
        std::string png;
        std::string gripper;
        RepairRequest repair;
        bool json = false;
      };
      auto o = std::make_shared<Options>();
      app.add_option("RESULT", o->result,
                     "Result JSON: results.json or scenes/NAME.json of a suite folder, or the "
                     "--json output of necks, forks, loops, synth or plan")
          ->required();
      app.add_option("--out", o->out, "HTML file to write (three.js is written next to it)")
          ->required();
      app.add_option("--object", o->object,
                     "The object's mesh or scene file (default: the scene file a suite result "
                     "names; a command's JSON needs it)");
      app.add_option("--png", o->png,
                     "Also write the off-screen image (render) of the page's first scene with "
                     "the page's camera, without caption");
      app.add_option("--gripper", o->gripper,
                     "Gripper description a synthesis result's poses are of (default: the "
                     "scene's first gripper, else the PR2)");
      add_repair_options(app, o->repair);
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      return [o]() {
        if (std::filesystem::path(o->out).extension() != ".html")
          throw InputError("--out: the page must end in .html: " + o->out);
        if (!o->png.empty() && std::filesystem::path(o->png).extension() != ".png")
          throw InputError("--png: the image file must end in .png: " + o->png);
        std::vector<std::string> inputs{o->result};
        if (!o->gripper.empty()) load_gripper(o->gripper);  // refused before anything is written
        if (!o->object.empty()) {
          const auto files = object_argument_files(o->object);
          inputs.insert(inputs.end(), files.begin(), files.end());
        }
        require_safe_output("--out", o->out, inputs);
        if (!o->png.empty()) require_safe_output("--png", o->png, inputs);
        if (!three_js_source())
          throw InputError(
              "--out: three.js is not installed (bash scripts/setup.sh installs "
              "it with npm ci)");
        const nlohmann::json document = read_json_file(o->result);
        std::optional<ObjectInput> given;
        if (!o->object.empty()) given = load_object_argument(o->object, o->repair);
        const std::string result_dir = std::filesystem::absolute(o->result).parent_path().string();
        // The documents shown: every scene of a suite's results.json, or the one given.
        std::vector<nlohmann::json> documents;
        if (document.is_object() && document.contains("scenes") && document["scenes"].is_array() &&
            document.contains("suite")) {
          for (const auto& scene : document["scenes"]) documents.push_back(scene);
          if (documents.empty()) throw InputError(o->result + ": holds no scenes");
        } else {
          documents.push_back(document);
        }
        std::vector<ViewerScene> scenes;
        for (const nlohmann::json& d : documents) {
          std::string name = given ? given->name : std::string("result");
          SurfaceMesh object = given ? given->mesh : SurfaceMesh{};
          if (d.is_object() && d.contains("scene") && d["scene"].is_string())
            name = d["scene"].get<std::string>();
          else if (d.is_object() && d.contains("object") && d["object"].is_string())
            name = d["object"].get<std::string>();
          std::string note, gripper_path = !o->gripper.empty() ? o->gripper
                                           : given             ? viewer_gripper_path(o->object)
                                                               : default_gripper_path();
          if (!given) {
            const std::string file = d.is_object() && d.contains("file") && d["file"].is_string()
                                         ? d["file"].get<std::string>()
                                         : std::string();
            if (file.empty())
              throw InputError(o->result + ": names no scene file; give the object with --object");
            const auto scene_file = find_viewer_scene_file(file, result_dir);
            if (scene_file) {
              object = load_object_argument(*scene_file, RepairRequest{}).mesh;
              if (o->gripper.empty()) gripper_path = viewer_gripper_path(*scene_file);
            } else
              note = "the object is not shown: scene file " + file + " not found";
          }
          ViewerScene scene = viewer_scene(d, o->result, name, object, gripper_path);
          scene.note = note;
          scenes.push_back(std::move(scene));
        }
        write_viewer(o->out, scenes.size() == 1 ? scenes.front().name : "results", {}, scenes);
        if (!o->png.empty()) {
          render::RenderScene drawing = scenes.front().drawing;
          drawing.caption.clear();
          render::write_png(o->png, render::render_scene(drawing, render::RenderOptions{}));
        }
        const std::string three =
            (std::filesystem::absolute(o->out).parent_path() / kThreeJsName).string();
        if (o->json) {
          nlohmann::json j = {
              {"written", o->out}, {"three_js", three}, {"scenes", nlohmann::json::array()}};
          for (const ViewerScene& s : scenes)
            j["scenes"].push_back({{"name", s.name},
                                   {"figures", s.figures},
                                   {"object_faces", s.drawing.object.faces.size()},
                                   {"paths", s.drawing.paths.size()},
                                   {"loops", s.drawing.loops.size()},
                                   {"boxes", s.drawing.boxes.size()},
                                   {"meshes", s.drawing.meshes.size()},
                                   {"escape_copies", s.drawing.copies.size()}});
          if (!o->png.empty()) j["png"] = o->png;
          std::cout << j.dump(2) << '\n';
        } else {
          std::cout << "written to " << o->out << " (" << scenes.size() << " scene"
                    << (scenes.size() == 1 ? "" : "s") << "; three.js beside it)\n";
        }
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::view_command
