// `cagebench render MESH|SCENE --out FILE.png`: an off-screen image of an object with the
// necks, double forks and loops read from files, or (--grippers) with a synthesised cage, and
// (--escape-path) the object ghosted along a planned escape path.

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/handle_json.hpp"
#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/pipeline.hpp"
#include "cagebench/bench/plan_json.hpp"
#include "cagebench/certificate/loop.hpp"
#include "cagebench/geometry/json_points.hpp"
#include "cagebench/render/render.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>

namespace cagebench::cli::render_command {
namespace {

// How many entries a file holds: 1 when it is the value itself, else the length of its list.
std::size_t entry_count(const nlohmann::json& j, const char* list_key,
                        std::initializer_list<const char*> own_keys) {
  if (j.is_object()) {
    for (const char* k : own_keys)
      if (j.contains(k)) return 1;
    if (j.contains(list_key) && j[list_key].is_array() && !j[list_key].empty())
      return j[list_key].size();
  }
  return 1;  // the reader reports what is wrong
}

Vec3 parse_up(const std::string& up) {
  static const std::pair<const char*, Vec3> axes[] = {
      {"x", Vec3::UnitX()},   {"y", Vec3::UnitY()},   {"z", Vec3::UnitZ()},
      {"-x", -Vec3::UnitX()}, {"-y", -Vec3::UnitY()}, {"-z", -Vec3::UnitZ()}};
  for (const auto& [name, axis] : axes)
    if (up == name) return axis;
  throw InputError("--up: expected x, y, z, -x, -y or -z, not '" + up + "'");
}

const CommandRegistration registration{Command{
    "render", "Render an object with necks, double forks and loops off-screen into a PNG image.",
    80, [](CLI::App& app) {
      struct Options {
        std::string object;
        std::string out;
        render::RenderOptions render;
        std::string up = "z";
        std::vector<std::string> necks, forks, loops, handles, caption;
        RepairRequest repair;
        bool json = false;
        bool grippers = false;
        std::string method = "region", gripper;
        std::int64_t seed = -1;
        std::string escape_path;
        int escape_run = -1;
      };
      auto o = std::make_shared<Options>();
      app.add_option("MESH_OR_SCENE", o->object, "Mesh file or scene file (*.json)")->required();
      app.add_option("--out", o->out, "PNG file to write")->required();
      app.add_option("--width", o->render.width, "Image width in pixels (default 1024)")
          ->transform(integer_in({16, 8192, std::nullopt}))
          ->default_val(1024);
      app.add_option("--height", o->render.height, "Image height in pixels (default 768)")
          ->transform(integer_in({16, 8192, std::nullopt}))
          ->default_val(768);
      app.add_option("--views", o->render.views,
                     "Views tiled in the image: 1 oblique, 2 + front, 3 + top, 4 + side")
          ->transform(integer_in({1, 4, std::nullopt}))
          ->default_val(1);
      app.add_option("--supersample", o->render.supersample,
                     "Samples per pixel along each axis, for smooth edges (default 2)")
          ->transform(integer_in({1, 4, std::nullopt}))
          ->default_val(2);
      app.add_option("--up", o->up, "The object's up axis: x, y, z, -x, -y or -z")
          ->default_val("z");
      app.add_option(
          "--neck", o->necks,
          "Neck JSON (a neck, or a report with a list 'necks': all are drawn); repeatable");
      app.add_option("--fork", o->forks,
                     "Double fork JSON (a fork, or a report with a list 'forks'); repeatable");
      app.add_option("--loop", o->loops,
                     "Loop JSON (a loop, or a report with a list 'loops'); repeatable");
      app.add_option("--handle", o->handles,
                     "Handle JSON (an interior loop, or a report of `handles --json`: every "
                     "interior loop, red, and the surface loop around its hole, blue); repeatable");
      app.add_option("--caption", o->caption,
                     "Caption line (repeatable; default: the object and the features drawn)");
      app.add_flag("--grippers", o->grippers,
                   "SCENE only: synthesise a certified cage (as `synth`) and draw the gripper(s) "
                   "in their final configuration, the caging loop (gaps dashed) and the feature");
      app.add_option("--gripper", o->gripper,
                     "With --grippers: gripper description (JSON) or URDF annotation (default: "
                     "the scene's gripper)");
      app.add_option("--method", o->method, "With --grippers: region or loop")
          ->check(CLI::IsMember(synthesis_method_names()))
          ->default_val("region");
      app.add_option("--seed", o->seed, "With --grippers: synthesis seed (default: the scene's)")
          ->transform(integer_in(kSeedRange));
      auto* escape_path = app.add_option(
          "--escape-path", o->escape_path,
          "Plan JSON (`plan --json` or a plan report): draw the object ghosted along an escape "
          "path and its centre's path");
      app.add_option("--escape-run", o->escape_run,
                     "With --escape-path: the run whose path is drawn (0 = the first; default: "
                     "the first run that escaped)")
          ->transform(integer_in(kIndexRange))
          ->needs(escape_path);
      add_repair_options(app, o->repair);
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      return [o]() {
        o->render.up = parse_up(o->up);
        render::validate(o->render);
        if (std::filesystem::path(o->out).extension() != ".png")
          throw InputError("--out: the image file must end in .png: " + o->out);
        std::vector<std::string> inputs = object_argument_files(o->object);
        for (const auto* files : {&o->necks, &o->forks, &o->loops, &o->handles})
          inputs.insert(inputs.end(), files->begin(), files->end());
        if (!o->escape_path.empty()) inputs.push_back(o->escape_path);
        require_safe_output("--out", o->out, inputs);
        const ObjectInput object = load_object_argument(o->object, o->repair);
        // Read before any synthesis, so that a bad plan file is refused at once.
        std::vector<Motion> escape;
        std::string escape_report;
        if (!o->escape_path.empty()) {
          const nlohmann::json plan = read_json_file(o->escape_path);
          escape = escape_path_from_json(plan, o->escape_path, o->escape_run);
          escape_report = escape_report_key(plan, o->escape_path);
        }
        render::RenderScene scene;
        scene.object = object.mesh;
        std::vector<std::string> lines = {
            "object " + object.name + " (" + std::to_string(object.mesh.vertices.size()) +
            " vertices, " + std::to_string(object.mesh.faces.size()) + " faces)"};
        nlohmann::json drawn = {{"necks", nlohmann::json::array()},
                                {"forks", nlohmann::json::array()},
                                {"loops", nlohmann::json::array()}};
        if (!o->handles.empty()) drawn["handles"] = nlohmann::json::array();
        for (const std::string& file : o->necks) {
          const nlohmann::json j = read_json_file(file);
          for (std::size_t i = 0, n = entry_count(j, "necks", {"path"}); i < n; ++i) {
            const Neck neck = neck_from_json(j, file, i);
            render::add_neck(scene, neck);
            lines.push_back("neck " + std::to_string(drawn["necks"].size() + 1) + ": d " +
                            number_text(neck.d, 4) + ", epsilon " + number_text(neck.epsilon, 4) +
                            ", persistence " + number_text(neck.persistence, 4));
            drawn["necks"].push_back(
                {{"file", file}, {"index", i}, {"d", neck.d}, {"epsilon", neck.epsilon}});
          }
        }
        for (const std::string& file : o->forks) {
          const nlohmann::json j = read_json_file(file);
          for (std::size_t i = 0, n = entry_count(j, "forks", {"p"}); i < n; ++i) {
            const DoubleFork fork = fork_from_json(j, file, i);
            render::add_fork(scene, fork);
            lines.push_back("double fork " + std::to_string(drawn["forks"].size() + 1) + ": d " +
                            number_text(fork.d, 4) + ", epsilon " + number_text(fork.epsilon, 4) +
                            " (p magenta, p' teal)");
            drawn["forks"].push_back(
                {{"file", file}, {"index", i}, {"d", fork.d}, {"epsilon", fork.epsilon}});
          }
        }
        for (const std::string& file : o->loops) {
          const nlohmann::json j = read_json_file(file);
          for (std::size_t i = 0, n = entry_count(j, "loops", {"tools", "points"}); i < n; ++i) {
            const Loop loop = loop_from_json(j, file, i);
            const double gap = longest_gap(loop);
            const bool augmented = is_augmented(loop);
            render::add_loop(scene, loop,
                             augmented ? render::LoopKind::kCaging : render::LoopKind::kSurface);
            lines.push_back("loop " + std::to_string(scene.loops.size()) + ": " +
                            std::to_string(loop.tools.size()) + " tool curve(s), gap " +
                            number_text(gap, 4) +
                            (augmented ? " (violet, gaps dashed green)" : " (blue)"));
            drawn["loops"].push_back({{"file", file}, {"index", i}, {"gap", gap}});
          }
        }
        for (const std::string& file : o->handles) {
          const nlohmann::json j = read_json_file(file);
          for (std::size_t i = 0, n = entry_count(j, "handles", {"interior_loop"}); i < n; ++i) {
            const Polyline h = handle_from_json(j, file, i);
            // A report names the surface loop each interior loop came from.
            Polyline surface;
            if (!j.contains("interior_loop") && j.contains("surface_loops")) {
              const JsonField top(j, file);
              const JsonField entry = top.member("handles").element(i);
              if (entry.has("surface_loop")) {
                const auto k = static_cast<std::size_t>(entry.member("surface_loop").integer());
                surface = read_polyline(top.member("surface_loops").element(k).member("points"));
              }
            }
            render::add_handle(scene, h, surface);
            lines.push_back("handle " + std::to_string(drawn["handles"].size() + 1) +
                            ": interior loop h, " + std::to_string(h.size()) + " points (red)" +
                            (surface.empty() ? "" : ", surface loop around the hole (blue)"));
            drawn["handles"].push_back({{"file", file}, {"index", i}, {"points", h.size()}});
          }
        }
        nlohmann::json synthesis;
        if (o->grippers) {
          if (!object.scene)
            throw InputError("--grippers: needs a scene file (the grippers are the scene's)");
          const std::string gripper_path =
              o->gripper.empty() ? scene_gripper_path(*object.scene) : o->gripper;
          const GripperModel model = load_gripper(gripper_path);
          const std::vector<LinkMesh> visuals = load_gripper_visuals(gripper_path);
          SceneSynthesisOptions options;
          options.method = synthesis_method_from_string(o->method);
          options.seed = o->seed;
          const SceneSynthesis s = synthesize_scene(*object.scene, object.mesh, model, options);
          render::ResultCaption caption;
          caption.object = object.name;
          const bool drawn = draw_synthesis(scene, caption, model, s, visuals);
          if (!drawn) caption.verdict = "no configuration reached the verifier";
          lines = render::caption_lines(caption);
          synthesis = {{"method", to_string(s.method)},
                       {"seed", s.seed},
                       {"hands", s.hands},
                       {"caged", s.synthesis.result.caged},
                       {"attempts", s.synthesis.result.attempts.size()},
                       {"drawn", drawn},
                       {"verdict", caption.verdict},
                       {"theorem", caption.theorem}};
        }
        if (!o->escape_path.empty()) {
          const int copies = render::add_escape_path(scene, escape);
          double length = 0;
          const Polyline& centre = scene.paths.back().points;
          for (std::size_t i = 1; i < centre.size(); ++i)
            length += (centre[i] - centre[i - 1]).norm();
          lines.push_back(
              "escape path (" + (escape_report == "opened" ? "opened control, " : std::string()) +
              (o->escape_run < 0 ? std::string("first escape")
                                 : "run " + std::to_string(o->escape_run)) +
              "): " + std::to_string(escape.size()) + " poses, " + number_text(length, 4) + " m, " +
              std::to_string(copies) + (copies == 1 ? " copy" : " copies"));
          drawn["escape_path"] = {
              {"file", o->escape_path},
              {"report", escape_report},
              {"run", o->escape_run < 0 ? nlohmann::json() : nlohmann::json(o->escape_run)},
              {"poses", escape.size()},
              {"copies", copies},
              {"length", length}};
        }
        scene.caption = o->caption.empty() ? lines : o->caption;
        const render::Image image = render::render_scene(scene, o->render);
        const std::string png = render::encode_png(image);
        write_file_atomic(o->out, png);
        if (o->json) {
          nlohmann::json j = {{"object", object.name},
                              {"out", o->out},
                              {"width", image.width},
                              {"height", image.height},
                              {"views", o->render.views},
                              {"bytes", png.size()},
                              {"caption", scene.caption},
                              {"drawn", drawn},
                              {"intake", to_json(object.intake)}};
          if (o->grippers) j["synthesis"] = synthesis;
          std::cout << j.dump(2) << '\n';
        } else {
          std::cout << "written " << o->out << " (" << image.width << "x" << image.height << ", "
                    << o->render.views << (o->render.views == 1 ? " view" : " views") << ", "
                    << drawn["necks"].size() << " necks, " << drawn["forks"].size()
                    << " double forks, " << drawn["loops"].size() << " loops"
                    << (drawn.contains("handles")
                            ? ", " + std::to_string(drawn["handles"].size()) + " handles"
                            : std::string())
                    << (drawn.contains("escape_path")
                            ? ", escape path with " + drawn["escape_path"]["copies"].dump() +
                                  " copies"
                            : std::string())
                    << ")\n";
          if (o->grippers)
            std::cout << "synthesis: " << synthesis["method"].get<std::string>() << ", "
                      << synthesis["attempts"] << " attempts, "
                      << synthesis["verdict"].get<std::string>() << "\n";
        }
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::render_command
