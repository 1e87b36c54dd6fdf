#include "cagebench/bench/suite.hpp"

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/pipeline.hpp"
#include "cagebench/bench/progress.hpp"
#include "cagebench/bench/table.hpp"
#include "cagebench/bench/versions.hpp"

#include <nlohmann/json.hpp>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace cagebench::cli {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::ostringstream out;
  out << std::hex << h;
  return out.str();
}

// What makes an earlier result file reusable by --resume: the same suite and scene files, stages
// and repeat count.
json run_key(const Suite& suite, const Scene& scene, int repeat) {
  std::string text = suite.file.empty() ? std::string() : read_file(suite.file);
  if (!scene.file.empty()) text += read_file(scene.file);
  return {{"hash", fnv1a_hex(text)}, {"stages", suite.stages}, {"repeat", repeat}};
}

std::string result_path(const std::string& out_dir, const Scene& scene) {
  return out_dir + "/scenes/" + scene.name + ".json";
}

bool reusable(const std::string& path, const json& key) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  try {
    const json old = read_json_file(path);
    return old.value("complete", false) && old.contains("run_key") && old["run_key"] == key;
  } catch (const std::exception&) {
    return false;
  }
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown";
}

const json& at(const json& j, std::initializer_list<const char*> keys) {
  static const json null_value;
  const json* p = &j;
  for (const char* k : keys) {
    if (!p->is_object() || !p->contains(k)) return null_value;
    p = &(*p)[k];
  }
  return *p;
}

std::size_t list_size(const json& j) {
  return j.is_array() ? j.size() : 0;
}

// The loop of the given feature kind that the tables show: the first verified one, else the
// first one tried.
const json& first_loop(const json& scene, FeatureKind kind) {
  static const json null_value;
  const json& loops = at(scene, {"loops", "loops"});
  if (!loops.is_array()) return null_value;
  const json* first = &null_value;
  for (const json& l : loops) {
    if (l.value("kind", "") != short_name(kind)) continue;
    if (l.value("found", false)) return l;
    if (first->is_null()) first = &l;
  }
  return *first;
}

std::vector<Table> build_tables(const std::vector<json>& scenes) {
  Table necks{
      "Necks",
      {"model", "tet vertices", "surface vertices", "necks", "d", "epsilon", "necks detection ms",
       "tetrahedralisation ms", "loop construction ms", "loop length", "loop verdict"},
      {}};
  Table forks{"Double forks",
              {"model", "skeleton vertices", "mesh vertices", "forks", "d", "double forks ms",
               "skeleton ms", "loop construction ms", "loop verdict"},
              {}};
  Table synthesis{
      "Cage synthesis (PR2)",
      {"model", "method", "hands", "feature", "seeds", "success rate", "attempts",
       "time per cage ms", "verdict", "theorem", "gap", "gap reach", "epsilon", "penetration mm"},
      {}};
  Table escape{"Escape trials",
               {"model", "configuration", "rigid escapes", "deformable escapes", "deformed trials",
                "max strain", "control rigid escapes", "control deformable escapes",
                "rigid trial ms", "deformable trial ms"},
               {}};
  auto ratio = [](const json& part) {
    if (!part.is_object()) return std::string("-");
    return cell(part.value("escapes", json())) + "/" + cell(part.value("trials", json()));
  };
  for (const json& s : scenes) {
    const std::string model = s.value("scene", "?");
    const json& f = at(s, {"features"});
    if (f.contains("necks")) {
      const json& first = list_size(f["necks"]) ? f["necks"][0] : json();
      const json& loop = first_loop(s, FeatureKind::kNeck);
      necks.rows.push_back({model, cell(at(f, {"tet_vertices"})), cell(at(f, {"surface_vertices"})),
                            cell(json(list_size(f["necks"]))), cell(at(first, {"d"})),
                            cell(at(first, {"epsilon"})), cell(at(f, {"timing_ms", "necks"})),
                            cell(at(f, {"timing_ms", "tetrahedralisation"})),
                            cell(at(loop, {"timing_ms"})), cell(at(loop, {"length"})),
                            cell(at(loop, {"certificate", "verdict"}))});
    }
    if (f.contains("forks")) {
      const json& first = list_size(f["forks"]) ? f["forks"][0] : json();
      const json& loop = first_loop(s, FeatureKind::kDoubleFork);
      forks.rows.push_back({model, cell(at(f, {"skeleton_vertices"})),
                            cell(at(f, {"surface_vertices"})), cell(json(list_size(f["forks"]))),
                            cell(at(first, {"d"})), cell(at(f, {"timing_ms", "forks"})),
                            cell(at(f, {"timing_ms", "skeleton"})), cell(at(loop, {"timing_ms"})),
                            cell(at(loop, {"certificate", "verdict"}))});
    }
    const json& methods = at(s, {"synthesis", "methods"});
    if (methods.is_array())
      for (const json& y : methods)
        synthesis.rows.push_back(
            {model, cell(at(y, {"method"})), cell(at(y, {"hands"})), cell(at(y, {"feature"})),
             cell(json(list_size(at(y, {"seeds"})))), cell(at(y, {"success_rate"})),
             cell(at(y, {"attempts"})), cell(at(y, {"time_per_cage_ms"})),
             cell(y.value("caged", false) ? at(y, {"certificate", "verdict"}) : json("not caged")),
             cell(at(y, {"certificate", "theorem"})), cell(at(y, {"certificate", "gap"})),
             cell(at(y, {"certificate", "gap_reach"})), cell(at(y, {"certificate", "epsilon"})),
             cell(at(y, {"penetration_mm"}))});
    const json& e = at(s, {"escape"});
    if (e.is_object())
      escape.rows.push_back(
          {model, cell(at(e, {"configuration"})), ratio(at(e, {"rigid"})),
           ratio(at(e, {"deformable"})), cell(at(e, {"deformable", "deformed_trials"})),
           cell(at(e, {"deformable", "max_strain"})), ratio(at(e, {"control_rigid"})),
           ratio(at(e, {"control_deformable"})), cell(at(e, {"rigid", "trial_ms"})),
           cell(at(e, {"deformable", "trial_ms"}))});
  }
  std::vector<Table> tables;
  for (Table* t : {&necks, &forks, &synthesis, &escape})
    if (!t->rows.empty()) tables.push_back(*t);
  return tables;
}

std::string table_file_name(const std::string& title) {
  std::string name;
  for (char c : title) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!name.empty() && name.back() != '_')
      name += '_';
  }
  while (!name.empty() && name.back() == '_') name.pop_back();
  return name;
}

}  // namespace

int run_suite(const Suite& suite, const std::map<std::string, StageFunction>& stages,
              const SuiteRunOptions& options) {
  for (const auto& stage : suite.stages)
    if (!stages.count(stage)) throw InputError(suite.name + ": unknown stage '" + stage + "'");
  if (options.shard_count < 1 || options.shard_index < 0 ||
      options.shard_index >= options.shard_count)
    throw InputError("--shard K/N needs 0 <= K < N");
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < suite.scenes.size(); ++i)
    if (static_cast<int>(i % options.shard_count) == options.shard_index) todo.push_back(i);
  fs::create_directories(options.out_dir + "/scenes");

  Progress progress(todo.size(), suite.name, options.quiet);
  std::vector<int> failed(todo.size(), 0);
  const int jobs = options.jobs > 0
                       ? options.jobs
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(std::size_t(0), todo.size(), [&](std::size_t i) {
      const Scene& scene = suite.scenes[todo[i]];
      const json key = run_key(suite, scene, options.repeat);
      const std::string path = result_path(options.out_dir, scene);
      if (options.resume && reusable(path, key)) {
        progress.step(scene.name + " (kept)");
        return;
      }
      json result = {{"scene", scene.name}, {"index", todo[i]},   {"file", scene.file},
                     {"suite", suite.name}, {"seed", scene.seed}, {"run_key", key},
                     {"complete", false}};
      try {
        PipelineState state = make_pipeline_state(scene, options.out_dir, &suite);
        for (const auto& stage : suite.stages) stages.at(stage)(state, options.repeat, result);
      } catch (const std::exception& e) {
        result["error"] = e.what();
        failed[i] = 1;
      }
      result["complete"] = true;
      write_file_atomic(path, result.dump(2) + "\n");
      progress.step(scene.name + (failed[i] ? " (error)" : ""));
    });
  });
  write_suite_tables({options.out_dir}, options.out_dir);
  return static_cast<int>(std::count(failed.begin(), failed.end(), 1));
}

std::size_t write_suite_tables(const std::vector<std::string>& dirs, const std::string& out_dir) {
  std::map<std::pair<std::size_t, std::string>, json> by_scene;
  std::string suite_name;
  for (const auto& dir : dirs) {
    const fs::path scenes_dir = fs::path(dir) / "scenes";
    std::error_code ec;
    if (!fs::is_directory(scenes_dir, ec)) throw InputError(dir + ": no scenes/ folder of results");
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(scenes_dir))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      json scene = read_json_file(file.string());
      const JsonField f(scene, file.string());
      if (!f.member("complete").boolean()) continue;
      if (suite_name.empty()) suite_name = f.member("suite").string();
      std::pair<std::size_t, std::string> key{
          static_cast<std::size_t>(f.member("index").integer_in(0, 1 << 30)),
          f.member("scene").string()};
      if (const auto error = f.optional_member("error")) error->string();
      by_scene[key] = std::move(scene);
    }
  }
  std::vector<json> scenes;
  for (auto& [key, scene] : by_scene) scenes.push_back(scene);

  fs::create_directories(out_dir);
  const std::vector<Table> tables = build_tables(scenes);
  std::string all = "# " + (suite_name.empty() ? std::string("results") : suite_name) + "\n\n";
  for (const Table& t : tables) {
    const std::string base = out_dir + "/" + table_file_name(t.title);
    write_file_atomic(base + ".csv", to_csv(t));
    write_file_atomic(base + ".md", to_markdown(t));
    all += to_markdown(t) + "\n";
  }
  std::vector<std::string> errors;
  for (const json& s : scenes)
    if (s.contains("error"))
      errors.push_back(s.value("scene", "?") + ": " + s["error"].get<std::string>());
  if (!errors.empty()) {
    all += "### Errors\n\n";
    for (const auto& e : errors) all += "- " + e + "\n";
  }
  write_file_atomic(out_dir + "/tables.md", all);

  json versions = json::object();
  for (const auto& [lib, version] : core_library_versions()) versions[lib] = version;
  json results = {
      {"suite", suite_name},
      {"machine", {{"cpu", cpu_model()}, {"cores", std::thread::hardware_concurrency()}}},
      {"versions", versions},
      {"scenes", scenes}};
  write_file_atomic(out_dir + "/results.json", results.dump(2) + "\n");
  return scenes.size();
}

namespace {

void walk(const json& a, const json& b, const std::string& path, std::ostringstream& timings,
          std::ostringstream& verdicts) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key())) continue;
      const std::string sub = path.empty() ? it.key() : path + "." + it.key();
      const bool timing =
          it.key().size() > 3 && it.key().compare(it.key().size() - 3, 3, "_ms") == 0;
      if (timing && it->is_number() && b[it.key()].is_number()) {
        const double old_v = it->get<double>(), new_v = b[it.key()].get<double>();
        timings << "  " << sub << ": " << cell(json(old_v)) << " -> " << cell(json(new_v)) << " ms";
        if (old_v > 0) timings << " (x" << cell(json(new_v / old_v), 3) << ")";
        timings << '\n';
      } else if (it.key() == "verdict" && *it != b[it.key()]) {
        verdicts << "  " << sub << ": " << cell(*it) << " -> " << cell(b[it.key()]) << '\n';
      } else {
        walk(*it, b[it.key()], sub, timings, verdicts);
      }
    }
  } else if (a.is_array() && b.is_array()) {
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
      walk(a[i], b[i], path + "[" + std::to_string(i) + "]", timings, verdicts);
  }
}

// A scene of a results.json: its name and its numbers.
struct NamedScene {
  std::string name;
  const json* result;
};

// The scenes of a results.json ({"scenes": [{"scene": NAME, ...}, ...]}); InputError for a file
// of another shape.
std::vector<NamedScene> result_scenes(const JsonField& results) {
  std::vector<NamedScene> scenes;
  for (const JsonField& scene : results.member("scenes").elements())
    scenes.push_back({scene.member("scene").string(), &scene.value()});
  return scenes;
}

}  // namespace

std::string compare_results(const std::string& old_dir, const std::string& new_dir) {
  const std::string old_file = old_dir + "/results.json", new_file = new_dir + "/results.json";
  const json old_results = read_json_file(old_file);
  const json new_results = read_json_file(new_file);
  const std::vector<NamedScene> old_list = result_scenes(JsonField(old_results, old_file));
  const std::vector<NamedScene> new_list = result_scenes(JsonField(new_results, new_file));
  std::map<std::string, const json*> old_scenes;
  for (const auto& [name, s] : old_list) old_scenes[name] = s;
  std::ostringstream out;
  for (const auto& [name, scene] : new_list) {
    const json& s = *scene;
    auto it = old_scenes.find(name);
    if (it == old_scenes.end()) {
      out << name << ": new scene\n";
      continue;
    }
    std::ostringstream timings, verdicts;
    walk(*it->second, s, "", timings, verdicts);
    out << name << ":\n";
    out << (verdicts.str().empty() ? std::string("  verdicts unchanged\n") : verdicts.str());
    out << timings.str();
    old_scenes.erase(it);
  }
  for (const auto& [name, s] : old_scenes) out << name << ": missing from " << new_dir << '\n';
  return out.str();
}

}  // namespace cagebench::cli
