// `cagebench handles MESH|SCENE`: the genus of the object's surface, a short homology basis of
// loops around its handles and tunnels, each of its kind, and the interior loops h that a caging
// loop through a hole links (verify --handle).

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/handle_json.hpp"
#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/bench/timer.hpp"
#include "cagebench/features/handles.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace cagebench::cli::handles_command {
namespace {

const CommandRegistration registration{Command{
    "handles",
    "Genus, loops around the handles and tunnels (handle / tunnel loops), and interior loops "
    "for the linking certificate.",
    45, [](CLI::App& app) {
      struct Options {
        std::string object;
        double min_tunnel_size = 0;
        RepairRequest repair;
        bool json = false;
        std::string out;
      };
      auto o = std::make_shared<Options>();
      app.add_option("OBJECT", o->object, "Mesh file, or scene file (.json)")->required();
      app.add_option("--min-tunnel-size", o->min_tunnel_size,
                     "Loops shorter than this (metres) are spurious tunnels and left out; 0 = "
                     "default: 2% of the bounding-box diagonal")
          ->check(number_in(kLengthOrZero));
      add_repair_options(app, o->repair);
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      app.add_option("--out", o->out, "Also write the JSON report to this file");
      return [o]() {
        require_safe_output("--out", o->out, object_argument_files(o->object));
        const ObjectInput input = load_object_argument(o->object, o->repair);
        HandleOptions options;
        options.min_tunnel_size = o->min_tunnel_size;
        const Stopwatch watch;
        const HandleAnalysis analysis = find_handles(input.mesh, options);
        const double ms = watch.elapsed_ms();
        nlohmann::json j = to_json(analysis);
        j["object"] = input.name;
        j["intake"] = to_json(input.intake);
        j["faces"] = input.mesh.faces.size();
        j["timing_ms"] = ms;
        if (!o->out.empty()) write_file_atomic(o->out, j.dump(2) + "\n");
        if (o->json) {
          std::cout << j.dump(2) << '\n';
          return kExitOk;
        }
        std::cout << input.name << ": genus " << analysis.genus << " (" << analysis.components
                  << (analysis.components == 1 ? " component" : " components")
                  << "), minimum tunnel size " << analysis.min_tunnel_size << " m, "
                  << analysis.spurious_loops << " shorter loops left out as spurious\n";
        std::cout << "  " << analysis.count(SurfaceLoopKind::kHandle) << " handle loops, "
                  << analysis.count(SurfaceLoopKind::kTunnel) << " tunnel loops, "
                  << analysis.count(SurfaceLoopKind::kMixed) << " mixed loops\n";
        for (std::size_t i = 0; i < analysis.loops.size(); ++i) {
          const SurfaceHomologyLoop& l = analysis.loops[i];
          std::cout << "  loop " << i << ": " << to_string(l.kind) << ", length " << l.length
                    << " m, " << l.points.size() << " vertices\n";
        }
        for (std::size_t i = 0; i < analysis.interior.size(); ++i) {
          const InteriorLoop& h = analysis.interior[i];
          std::cout << "  handle " << i << ": interior loop from loop " << h.surface_loop << ", "
                    << h.points.size() << " points, "
                    << (h.inside ? "inside, clearance " + std::to_string(h.clearance) + " m"
                                 : std::string("NOT inside (not usable by verify --handle)"))
                    << ", lk with a handle loop " << h.lk_handle_loop << '\n';
        }
        std::cout << "time: " << ms << " ms\n";
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::handles_command
