// `cagebench verify`: certifies that a loop cages an object around a neck or a double fork.

#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/bench/command.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/handle_json.hpp"
#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/object_input.hpp"
#include "cagebench/certificate/certificate.hpp"
#include "cagebench/certificate/loop.hpp"

#include <nlohmann/json.hpp>

#include <iostream>
#include <sstream>

namespace cagebench::cli::verify_command {
namespace {

std::string point_text(const Vec3& p) {
  std::ostringstream s;
  s << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return s.str();
}

void print_certificate(const std::string& title, const Certificate& c) {
  std::cout << title << '\n'
            << "verdict: " << to_string(c.verdict) << " (" << (c.caged() ? "by " : "tried ")
            << to_string(c.theorem) << ")\n";
  if (c.is_handle()) {
    std::cout << "  lk(l, h) = ";
    if (c.handle.curves_intersect)
      std::cout << "none (curves intersect)";
    else
      std::cout << c.handle.lk;
    std::cout << "\n    h: " << c.handle.points << " points, "
              << (c.handle.inside_object ? "inside the object" : "not inside the object")
              << ", epsilon_h = " << c.epsilon << '\n';
  }
  for (const PathLinking& p : c.paths) {
    const std::string name = to_string(p.path);
    std::cout << "  lk(l, " << name << " o -p_aug) = ";
    if (p.curves_intersect)
      std::cout << "none (curves intersect)";
    else if (p.augmentation_method == AugmentationMethod::kNone)
      std::cout << "not computed";
    else
      std::cout << p.lk << " (augmentation: " << to_string(p.augmentation_method) << ", "
                << p.augmentation.size() << " points)";
    std::cout << "\n    " << name << ": " << (p.simple ? "simple" : "not simple") << ", "
              << (p.inside_object ? "inside the object" : "not inside the object")
              << ", epsilon >= " << p.epsilon << ", ends " << (p.u_outside_S ? "outside" : "inside")
              << " / " << (p.v_outside_S ? "outside" : "inside") << " S(l)\n";
  }
  if (!c.is_handle())
    std::cout << "  diam(S(l)) = " << c.diam_S << " (hull dimension " << c.hull_dimension << ")\n";
  if (c.reach_checked)
    std::cout << "  rho(l) <= " << c.rho << " (reached " << c.rho_lower << " at "
              << point_text(c.rho_farthest) << ")\n";
  if (c.disc_checked) {
    std::cout << "  disc condition: a disc must be wider than diam(S(l)) + gap / 2 = "
              << c.disc_needed << '\n';
    for (int e = 0; e < 2; ++e) {
      const Disc& disc = c.end_discs[e];
      std::cout << "    " << (e == 0 ? "u" : "v") << ": blocked by " << to_string(c.end_block[e])
                << " (d = " << c.end_d[e] << ", widest disc found R = " << disc.radius
                << ", normal " << point_text(disc.normal) << ", half height " << disc.half_thickness
                << ")\n";
    }
  }
  if (!c.is_handle())
    std::cout << "  d = " << c.d << " (claimed " << c.d_feature << ", shown " << c.d_measured
              << ")\n"
              << "  epsilon = " << c.epsilon << " (claimed " << c.epsilon_feature << ", shown "
              << c.epsilon_measured << ")\n";
  std::cout << "  gap epsilon' = " << c.gap << (c.augmented ? " (augmented loop)" : " (plain loop)")
            << '\n'
            << "  clearance = " << c.clearance << (c.penetrates ? " (tools meet the object)" : "")
            << '\n'
            << "  loop simple: " << (c.loop_simple ? "yes" : "no");
  if (!c.is_handle())
    std::cout << ", end points outside S(l): " << (c.ends_outside_S ? "yes" : "no");
  std::cout << '\n';
  if (c.feature == FeatureKind::kDoubleFork)
    std::cout << "  p and p_prime meet: " << (c.paths_meet ? "yes" : "no") << '\n';
  if (!c.reasons.empty()) {
    std::cout << "reasons:\n";
    for (const std::string& r : c.reasons) std::cout << "  - " << r << '\n';
  }
}

const CommandRegistration registration{Command{
    "verify",
    "Certify that a loop cages the object around a neck (Theorem 2, reach or disc condition), a "
    "double fork (Theorem 1, Proposition 2) or through a handle (Handle linking).",
    60, [](CLI::App& app) {
      struct Options {
        std::string mesh, loop, neck, fork, handle, augmentation = "scaled-hull";
        std::size_t index = 0, loop_index = 0;
        double reach_tolerance = 0;
        RepairRequest repair;
        bool json = false, paper_gap = false;
      };
      auto o = std::make_shared<Options>();
      app.add_option("--mesh", o->mesh, "The object: a mesh file (closed surface, metres)")
          ->required();
      app.add_option("--loop", o->loop, "Loop JSON (format in scenes/README.md, 'Loop files')")
          ->required();
      auto* neck = app.add_option("--neck", o->neck, "Neck JSON (as `cagebench necks` prints)");
      auto* fork =
          app.add_option("--fork", o->fork, "Double fork JSON (as `cagebench forks` prints)");
      auto* handle = app.add_option(
          "--handle", o->handle,
          "Handle JSON: an interior loop h (as `cagebench handles` prints; docs/conditions.md)");
      neck->excludes(fork);
      fork->excludes(neck);
      handle->excludes(neck);
      handle->excludes(fork);
      app.add_option("--index", o->index,
                     "Entry of the necks/forks/handles list to use (default 0 = the first)")
          ->transform(integer_in(kIndexRange));
      app.add_option("--loop-index", o->loop_index,
                     "Entry of a loops list to use (default 0 = the first)")
          ->transform(integer_in(kIndexRange));
      app.add_option("--augmentation", o->augmentation,
                     "p_aug construction tried first: scaled-hull (Algorithm 7) or radial")
          ->check(CLI::IsMember({"scaled-hull", "radial"}));
      app.add_option("--reach-tolerance", o->reach_tolerance,
                     "Bound rho(l) to within this (metres; 0 = default: 1e-3 diam(S(l)))")
          ->check(number_in(kLengthOrZero));
      app.add_flag("--paper-gap", o->paper_gap,
                   "Hold gaps to the paper's Corollary 1, epsilon' < epsilon, instead of its sharp "
                   "form (every gap point closer than epsilon to the tools; docs/conditions.md)");
      add_repair_options(app, o->repair);
      app.add_flag("--json", o->json, "Print JSON (keys documented in docs/cli.md)");
      return [o]() {
        if (int(!o->neck.empty()) + int(!o->fork.empty()) + int(!o->handle.empty()) != 1)
          throw InputError("verify: give exactly one of --neck, --fork or --handle");
        const ObjectInput object = load_object_argument(o->mesh, o->repair);
        const Loop loop = loop_from_json(read_json_file(o->loop), o->loop, o->loop_index);
        CertificateOptions options;
        options.augmentation = o->augmentation == "radial" ? AugmentationMethod::kRadial
                                                           : AugmentationMethod::kScaledHull;
        options.reach_tolerance = o->reach_tolerance;
        options.paper_gap = o->paper_gap;
        const SurfaceQueries queries(object.mesh);
        Certificate c;
        std::string title;
        if (!o->neck.empty()) {
          const Neck n = neck_from_json(read_json_file(o->neck), o->neck, o->index);
          c = verify_neck(queries, loop, n, options);
          title = "neck " + std::to_string(o->index) + " of " + o->neck;
        } else if (!o->fork.empty()) {
          const DoubleFork f = fork_from_json(read_json_file(o->fork), o->fork, o->index);
          c = verify_fork(queries, loop, f, options);
          title = "double fork " + std::to_string(o->index) + " of " + o->fork;
        } else {
          const Polyline h = handle_from_json(read_json_file(o->handle), o->handle, o->index);
          c = verify_handle(queries, loop, h);
          title = "handle " + std::to_string(o->index) + " of " + o->handle;
        }
        title += ", loop " + o->loop + ", object " + object.name;
        if (o->json) {
          nlohmann::json j = to_json(c);
          j["object"] = object.name;
          j["mesh"] = o->mesh;
          j["loop_file"] = o->loop;
          j["feature_file"] = !o->neck.empty() ? o->neck : !o->fork.empty() ? o->fork : o->handle;
          j["index"] = o->index;
          j["intake"] = to_json(object.intake);
          std::cout << j.dump(2) << '\n';
        } else {
          print_certificate(title, c);
        }
        return kExitOk;
      };
    }}};

}  // namespace
}  // namespace cagebench::cli::verify_command
