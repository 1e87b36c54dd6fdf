// `cagebench object RECIPE|SCENE`: builds a procedural object (or a scene's object), writes its
// mesh and reports its analytic sizes and volume.

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/scene.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/procedural.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>

namespace cagebench::cli::object_command {
namespace {

// Parses "key=value" into the map; throws InputError for anything else.
void add_parameter(const std::string& text, std::map<std::string, double>& params) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--param " + text + ": expected KEY=VALUE");
  const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  std::size_t used = 0;
  double number = 0;
  try {
    number = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(number))
    throw InputError("--param " + text + ": expected a number after '='");
  params[key] = number;
}

void print_recipes() {
  for (const auto& recipe : procedural_recipes()) {
    std::cout << recipe << ':';
    for (const auto& [key, value] : procedural_defaults(recipe))
      std::cout << ' ' << key << '=' << value;
    std::cout << '\n';
  }
}

const CommandRegistration registration{Command{
    "object", "Build a procedural object (or a scene's object), write its mesh, report its sizes.",
    20, [](CLI::App& app) {
      struct Options {
        std::string object;
        std::vector<std::string> params;
        int resolution = 0;
        std::string out;
        bool json = false;
        bool list = false;
      };
      auto o = std::make_shared<Options>();
      app.add_option(
          "RECIPE_OR_SCENE", o->object,
          "A recipe (dumbbell, torus, bottle, queen, goblet, table, monitor, mug, spool, "
          "plate_dumbbell) or a "
          "scene file (*.json)");
      app.add_option("--param", o->params, "Recipe parameter KEY=VALUE in metres (repeatable)")
          ->allow_extra_args(false);
      app.add_option("--resolution", o->resolution,
                     "Segments around a full turn (default 0 = the recipe's own, 64)")
          ->transform(integer_in({8, 1024, 0}));
      app.add_option("--out", o->out, "Write the mesh here (.off, .obj, .stl)");
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      app.add_flag("--list", o->list, "List the recipes and their default parameters");
      return [o]() {
        if (o->list) {
          print_recipes();
          return kExitOk;
        }
        if (o->object.empty()) throw InputError("object: give a RECIPE or a SCENE (or --list)");
        std::map<std::string, double> params;
        for (const auto& p : o->params) add_parameter(p, params);
        const bool is_scene = std::filesystem::path(o->object).extension() == ".json";
        ProceduralObject object;
        SurfaceMesh mesh;
        double scale = 1;
        if (is_scene) {
          Scene scene = load_scene(o->object);
          require_safe_output("--out", o->out, {o->object, scene.object.mesh_path});
          if (scene.object.recipe.empty() && (!params.empty() || o->resolution != 0))
            throw InputError(o->object + ": --param and --resolution need a scene with a recipe");
          for (const auto& [key, value] : params) scene.object.params[key] = value;
          if (o->resolution != 0) scene.object.resolution = o->resolution;
          mesh = scene_object_mesh(scene);
          scale = scene.object.scale;
          if (!scene.object.recipe.empty())
            object =
                make_procedural(scene.object.recipe, scene.object.params, scene.object.resolution);
        } else {
          object = make_procedural(o->object, params, o->resolution);
          mesh = object.mesh;
        }
        const MeshReport report = analyze_mesh(mesh);
        if (!o->out.empty()) write_mesh(o->out, mesh);
        const double volume_scale = scale * scale * scale;
        nlohmann::json j = {{"object", o->object},
                            {"recipe", object.recipe},
                            {"vertices", report.vertices},
                            {"faces", report.faces},
                            {"solid", is_solid_surface(report)},
                            {"volume", report.volume}};
        if (!object.recipe.empty()) {
          nlohmann::json sizes = nlohmann::json::object();
          for (const auto& [key, value] : object.sizes) sizes[key] = value * scale;
          j["params"] = object.params;
          j["sizes"] = sizes;
          j["analytic_volume"] = object.analytic_volume * volume_scale;
          j["volume_error"] = report.volume / (object.analytic_volume * volume_scale) - 1;
        }
        if (!o->out.empty()) j["written"] = o->out;
        if (o->json) {
          std::cout << j.dump(2) << '\n';
          return kExitOk;
        }
        std::cout << o->object << (object.recipe.empty() ? "" : " (" + object.recipe + ")") << '\n'
                  << "  vertices " << report.vertices << ", faces " << report.faces << ", solid "
                  << (is_solid_surface(report) ? "yes" : "no") << '\n'
                  << "  volume " << report.volume << " m^3";
        if (!object.recipe.empty())
          std::cout << " (analytic " << j["analytic_volume"].get<double>() << ", error "
                    << 100 * j["volume_error"].get<double>() << " %)";
        std::cout << '\n';
        if (!object.recipe.empty()) {
          std::cout << "  parameters:";
          for (const auto& [key, value] : object.params) std::cout << ' ' << key << '=' << value;
          std::cout << "\n  sizes (m):";
          for (const auto& [key, value] : object.sizes)
            std::cout << ' ' << key << '=' << value * scale;
          std::cout << '\n';
        }
        if (!o->out.empty()) std::cout << "  written to " << o->out << '\n';
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::object_command
