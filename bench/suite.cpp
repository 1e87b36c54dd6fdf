#include "cagebench/bench/suite.hpp"

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/json_file.hpp"
#include "cagebench/base/json_read.hpp"
#include "cagebench/bench/feature_json.hpp"
#include "cagebench/bench/intake_json.hpp"
#include "cagebench/bench/names.hpp"
#include "cagebench/bench/pipeline.hpp"
#include "cagebench/bench/progress.hpp"
#include "cagebench/bench/stage_results.hpp"
#include "cagebench/bench/table.hpp"
#include "cagebench/bench/versions.hpp"
#include "cagebench/bench/viewer.hpp"

#include <nlohmann/json.hpp>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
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

// The files a scene's results are computed from: the suite file, the scene file and the mesh
// file its object names (each that there is).
std::vector<std::string> scene_inputs(const Suite& suite, const Scene& scene) {
  std::vector<std::string> inputs;
  for (const std::string* file : {&suite.file, &scene.file, &scene.object.mesh_path})
    if (!file->empty()) inputs.push_back(*file);
  return inputs;
}

// What makes an earlier result file reusable by --resume: the same content of every input file
// (suite, scene and mesh), stages and repeat count. A file that cannot be read hashes as a marker,
// so that the scene runs again and reports the problem in its result.
json run_key(const Suite& suite, const Scene& scene, int repeat) {
  std::string text;
  for (const std::string& file : scene_inputs(suite, scene)) {
    try {
      text += fnv1a_hex(read_file(file));
    } catch (const InputError&) {
      text += "unreadable";
    }
    text += '\n';
  }
  return {{"hash", fnv1a_hex(text)}, {"stages", suite.stages}, {"repeat", repeat}};
}

// out_dir/scenes/NAME.json; InputError when that is not inside out_dir (load_suite already
// refuses scene names that would climb out) or is one of the scene's input files.
std::string result_path(const std::string& out_dir, const Suite& suite, const Scene& scene) {
  const std::string path = out_dir + "/scenes/" + scene.name + ".json";
  require_inside_folder(path, out_dir);
  require_safe_output("--out", path, scene_inputs(suite, scene));
  return path;
}

// Removes what write_file_atomic left in the result folders when an earlier run was killed
// between writing a file and renaming it into place.
void remove_stale_results(const std::string& out_dir) {
  for (const char* folder : {"", "/scenes", "/images"})
    remove_stale_temporary_files(out_dir + folder);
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

// The cell of a value a table has nothing for.
const std::string kNoValue = "-";

// The table cell of a number, a count or a string (Table's cell()).
template <class T>
std::string value_cell(const T& value) {
  return cell(json(value));
}

// The cell of an optional value: kNoValue when there is none.
template <class T>
std::string value_cell(const std::optional<T>& value) {
  return value ? value_cell(*value) : kNoValue;
}

// The loop of the given feature kind that the tables show: the first verified one, else the
// first one tried; null when there is none.
const LoopStageEntry* shown_loop(const SceneResult& scene, FeatureKind kind) {
  if (!scene.loops) return nullptr;
  const LoopStageEntry* first = nullptr;
  for (const LoopStageEntry& l : scene.loops->loops) {
    if (l.kind != kind) continue;
    if (l.found) return &l;
    if (!first) first = &l;
  }
  return first;
}

// "escapes/trials", or "-" for trials not run.
std::string escapes_cell(const std::optional<EscapeTrialsResult>& trials) {
  return trials ? value_cell(trials->escapes) + "/" + value_cell(trials->trials) : kNoValue;
}

// The intake column: intake_summary (bench/intake_json.hpp), "refused (reason)", or "-" for a
// result file without the intake.
std::string intake_cell(const std::optional<IntakeStageResult>& intake) {
  if (!intake) return kNoValue;
  if (intake->refused) return "refused (" + *intake->refused + ")";
  return intake_summary(intake->report, true);
}

bool refused(const SceneResult& scene) {
  return scene.intake && scene.intake->refused;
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

// The theorem that certified a shown loop (which condition: Theorem 2, its reach or disc form,
// Theorem 1, ...); "-" when no loop is shown or it is undecided.
std::string certified_by(const LoopStageEntry* loop) {
  if (!loop || loop->certificate.verdict != Verdict::kCaged) return kNoValue;
  return to_string(loop->certificate.theorem);
}

}  // namespace

std::string to_string(ConfigurationGroup group) {
  switch (group) {
    case ConfigurationGroup::kCertified:
      return "certified cages";
    case ConfigurationGroup::kControl:
      return "opened controls";
    case ConfigurationGroup::kUndecided:
      return "undecided configurations";
  }
  return "?";
}

std::vector<PlannerAgreement> planner_agreement(const std::vector<SceneResult>& scenes) {
  std::vector<PlannerAgreement> groups;
  for (const ConfigurationGroup g : {ConfigurationGroup::kCertified, ConfigurationGroup::kControl,
                                     ConfigurationGroup::kUndecided}) {
    PlannerAgreement a;
    a.group = g;
    groups.push_back(a);
  }
  std::vector<bool> seen(groups.size(), false);
  for (const SceneResult& s : scenes) {
    if (!s.planner) continue;
    for (const PlannerRunsResult& c : s.planner->configurations) {
      if (!c.refused.empty()) continue;
      const ConfigurationGroup group = !c.verdict ? ConfigurationGroup::kControl
                                       : *c.verdict == Verdict::kCaged
                                           ? ConfigurationGroup::kCertified
                                           : ConfigurationGroup::kUndecided;
      const auto index = static_cast<std::size_t>(group);
      seen[index] = true;
      PlannerAgreement& a = groups[index];
      ++a.configurations;
      a.escaping += c.escapes > 0;
      a.runs += c.runs;
      a.escapes += c.escapes;
      // The escape stage's trials ran on the synthesis' configuration and its control.
      const bool tested =
          c.configuration == "certified cage" || c.configuration == "last verified attempt";
      const std::optional<EscapeTrialsResult>* trials = !s.escape ? nullptr
                                                        : tested  ? &s.escape->rigid
                                                        : c.configuration == "opened control"
                                                            ? &s.escape->control_rigid
                                                            : nullptr;
      if (trials && *trials) {
        a.trials = a.trials.value_or(0) + (*trials)->trials;
        a.trial_escapes += (*trials)->escapes;
      }
    }
  }
  std::vector<PlannerAgreement> present;
  for (std::size_t i = 0; i < groups.size(); ++i)
    if (seen[i]) present.push_back(groups[i]);
  return present;
}

Table agreement_table(const std::vector<std::pair<std::string, std::vector<SceneResult>>>& suites) {
  Table table{"Planner agreement",
              {"suite", "configurations", "count", "with an escape found", "share escaping",
               "planner escapes", "rigid trial escapes"},
              {}};
  std::vector<SceneResult> all;
  const auto add_rows = [&table](const std::string& suite,
                                 const std::vector<PlannerAgreement>& groups) {
    for (const PlannerAgreement& a : groups)
      table.rows.push_back(
          {suite, to_string(a.group), value_cell(a.configurations), value_cell(a.escaping),
           value_cell(static_cast<double>(a.escaping) / a.configurations),
           value_cell(a.escapes) + "/" + value_cell(a.runs),
           a.trials ? value_cell(a.trial_escapes) + "/" + value_cell(*a.trials) : kNoValue});
  };
  for (const auto& [suite, scenes] : suites) {
    add_rows(suite, planner_agreement(scenes));
    all.insert(all.end(), scenes.begin(), scenes.end());
  }
  if (suites.size() > 1) add_rows("all", planner_agreement(all));
  return table;
}

std::vector<Table> suite_tables(const std::vector<SceneResult>& scenes) {
  Table necks{"Necks",
              {"model", "tet vertices", "surface vertices", "necks", "d", "epsilon",
               "necks detection ms", "tetrahedralisation ms", "loop construction ms", "loop length",
               "loop verdict", "loop theorem", "intake"},
              {}};
  Table forks{"Double forks",
              {"model", "skeleton vertices", "mesh vertices", "forks", "d", "double forks ms",
               "skeleton ms", "loop construction ms", "loop verdict", "loop theorem", "intake"},
              {}};
  Table handles{
      "Handles",
      {"model", "genus", "handle loops", "tunnel loops", "mixed loops", "spurious loops",
       "min tunnel size", "interior loops", "clearance", "shortest loop", "handles ms", "intake"},
      {}};
  Table synthesis{"Cage synthesis",
                  {"model", "method", "gripper", "hands", "feature", "seeds", "success rate",
                   "attempts", "time per cage ms", "verdict", "theorem", "gap", "gap reach",
                   "epsilon", "penetration mm", "why not caged"},
                  {}};
  Table escape{"Escape trials",
               {"model", "configuration", "rigid escapes", "deformable escapes", "deformed trials",
                "max strain", "control rigid escapes", "control deformable escapes",
                "rigid trial ms", "deformable trial ms"},
               {}};
  Table planning{"Escape planning",
                 {"model", "configuration", "verdict", "runs", "escapes", "failed runs",
                  "median time to escape s", "budget s", "budget states"},
                 {}};
  for (const SceneResult& s : scenes) {
    const std::string& model = s.scene;
    if (s.planner)
      for (const PlannerRunsResult& c : s.planner->configurations) {
        planning.rows.push_back(
            {model, c.configuration, c.verdict ? to_string(*c.verdict) : "opened",
             c.refused.empty() ? value_cell(c.runs) : "refused", value_cell(c.escapes),
             value_cell(c.failed), c.escapes ? value_cell(c.median_escape_s) : kNoValue,
             value_cell(c.time_limit), c.max_states ? value_cell(c.max_states) : kNoValue});
      }
    if (refused(s)) {  // a row in the necks table, the one table that lists every scene
      std::vector<std::string> row(necks.columns.size(), kNoValue);
      row.front() = model;
      row.back() = intake_cell(s.intake);
      necks.rows.push_back(row);
    }
    if (s.features && s.features->necks) {
      const NeckStageResult& n = *s.features->necks;
      const Neck* first = n.necks.empty() ? nullptr : &n.necks.front();
      const LoopStageEntry* loop = shown_loop(s, FeatureKind::kNeck);
      necks.rows.push_back(
          {model, value_cell(n.tet_vertices), value_cell(s.features->surface_vertices),
           value_cell(n.necks.size()), first ? value_cell(first->d) : kNoValue,
           first ? value_cell(first->epsilon) : kNoValue, value_cell(n.necks_ms),
           value_cell(n.tetrahedralisation_ms), loop ? value_cell(loop->timing_ms) : kNoValue,
           loop ? value_cell(loop->length) : kNoValue,
           loop ? to_string(loop->certificate.verdict) : kNoValue, certified_by(loop),
           intake_cell(s.intake)});
    }
    if (s.features && s.features->forks) {
      const ForkStageResult& d = *s.features->forks;
      const DoubleFork* first = d.forks.empty() ? nullptr : &d.forks.front();
      const LoopStageEntry* loop = shown_loop(s, FeatureKind::kDoubleFork);
      forks.rows.push_back({model, value_cell(d.skeleton_vertices),
                            value_cell(s.features->surface_vertices), value_cell(d.forks.size()),
                            first ? value_cell(first->d) : kNoValue, value_cell(d.forks_ms),
                            value_cell(d.skeleton_ms),
                            loop ? value_cell(loop->timing_ms) : kNoValue,
                            loop ? to_string(loop->certificate.verdict) : kNoValue,
                            certified_by(loop), intake_cell(s.intake)});
    }
    if (s.features && s.features->handles) {
      const HandleStageResult& h = *s.features->handles;
      handles.rows.push_back(
          {model, value_cell(h.genus), value_cell(h.handle_loops), value_cell(h.tunnel_loops),
           value_cell(h.mixed_loops), value_cell(h.spurious_loops), value_cell(h.min_tunnel_size),
           value_cell(h.interior_inside), h.clearance ? value_cell(*h.clearance) : kNoValue,
           h.shortest_loop ? value_cell(*h.shortest_loop) : kNoValue, value_cell(h.handles_ms),
           intake_cell(s.intake)});
    }
    if (s.synthesis)
      for (const SynthesisMethodResult& m : s.synthesis->methods) {
        const CertificateSummary* c = m.certificate ? &*m.certificate : nullptr;
        std::string verdict = "not caged";
        for (SearchStop stop : {SearchStop::kAttemptBudget, SearchStop::kStopCondition}) {
          const auto stopped =
              std::count_if(m.seeds.begin(), m.seeds.end(),
                            [stop](const SynthesisSeedResult& r) { return r.stop == stop; });
          if (stopped > 0)
            verdict += " (" + std::to_string(stopped) + " of " + std::to_string(m.seeds.size()) +
                       " seeds stopped at the " + to_string(stop) + ")";
        }
        if (m.caged) verdict = c ? to_string(c->verdict) : kNoValue;
        synthesis.rows.push_back(
            {model, to_string(m.method), m.gripper.empty() ? kNoValue : m.gripper,
             value_cell(m.hands),
             m.handle    ? std::string("handle")
             : m.feature ? to_string(*m.feature)
                         : std::string("none"),
             value_cell(m.seeds.size()), value_cell(m.success_rate), value_cell(m.attempts),
             value_cell(m.time_per_cage_ms), verdict, c ? to_string(c->theorem) : kNoValue,
             c ? value_cell(c->gap) : kNoValue, c ? value_cell(c->gap_reach) : kNoValue,
             c ? value_cell(c->epsilon) : kNoValue, value_cell(m.penetration_mm),
             m.caged || m.failure_reason.empty() ? kNoValue : m.failure_reason});
      }
    if (s.escape) {
      const EscapeStageResult& e = *s.escape;
      const EscapeTrialsResult* d =
          e.deformable && e.deformable->deformable ? &*e.deformable : nullptr;
      escape.rows.push_back(
          {model, e.configuration, escapes_cell(e.rigid), escapes_cell(e.deformable),
           d ? value_cell(d->deformed_trials) : kNoValue, d ? value_cell(d->max_strain) : kNoValue,
           escapes_cell(e.control_rigid), escapes_cell(e.control_deformable),
           e.rigid ? value_cell(e.rigid->trial_ms) : kNoValue,
           e.deformable ? value_cell(e.deformable->trial_ms) : kNoValue});
    }
  }
  Table agree{
      "Planner and trials",
      {"configurations", "count", "with an escape found", "planner escapes", "rigid trial escapes"},
      {}};
  for (const PlannerAgreement& a : planner_agreement(scenes))
    agree.rows.push_back(
        {to_string(a.group), value_cell(a.configurations), value_cell(a.escaping),
         value_cell(a.escapes) + "/" + value_cell(a.runs),
         a.trials ? value_cell(a.trial_escapes) + "/" + value_cell(*a.trials) : kNoValue});
  Table hands = to_table(gripper_object_table(scenes));
  std::vector<Table> tables;
  for (Table* t : {&necks, &forks, &handles, &synthesis, &hands, &escape, &planning, &agree})
    if (!t->rows.empty()) tables.push_back(*t);
  return tables;
}

std::string to_string(GripperOutcome outcome) {
  switch (outcome) {
    case GripperOutcome::kCertified:
      return "certified";
    case GripperOutcome::kRuledOut:
      return "ruled out";
    case GripperOutcome::kFailed:
      return "failed";
    case GripperOutcome::kNoCandidate:
      return "no candidate";
  }
  return "unknown";
}

GripperObjectTable gripper_object_table(const std::vector<SceneResult>& scenes) {
  GripperObjectTable t;
  for (const SceneResult& s : scenes) {
    if (!s.synthesis) continue;
    GripperObjectRow row;
    row.object = s.scene;
    for (const SynthesisMethodResult& m : s.synthesis->methods) {
      if (m.gripper.empty()) continue;  // results written before hands were named
      const std::string hand = m.gripper + (m.hands == 2 ? " (2 hands)" : "");
      auto column = std::find(t.grippers.begin(), t.grippers.end(), hand);
      if (column == t.grippers.end()) column = t.grippers.insert(t.grippers.end(), hand);
      const auto index = static_cast<std::size_t>(column - t.grippers.begin());
      if (row.cells.size() <= index) row.cells.resize(index + 1);
      // The first method that caged, else the first method.
      std::optional<GripperObjectCell>& cell = row.cells[index];
      if (cell && (cell->outcome == GripperOutcome::kCertified || !m.caged)) continue;
      GripperObjectCell c;
      c.method = m.method;
      c.attempts = m.attempts;
      c.caged_seeds = m.caged_seeds;
      c.seeds = static_cast<int>(m.seeds.size());
      c.outcome = m.caged             ? GripperOutcome::kCertified
                  : m.ruled_out       ? GripperOutcome::kRuledOut
                  : m.candidates == 0 ? GripperOutcome::kNoCandidate
                                      : GripperOutcome::kFailed;
      if (!m.caged) c.reason = m.failure_reason;
      cell = c;
    }
    if (!row.cells.empty()) t.rows.push_back(std::move(row));
  }
  for (GripperObjectRow& row : t.rows) row.cells.resize(t.grippers.size());
  return t;
}

std::string gripper_object_cell(const GripperObjectCell& c) {
  const std::string attempts =
      std::to_string(c.attempts) + (c.attempts == 1 ? " attempt" : " attempts");
  switch (c.outcome) {
    case GripperOutcome::kCertified:
      return "certified" +
             (c.seeds > 1 ? " " + std::to_string(c.caged_seeds) + " of " + std::to_string(c.seeds) +
                                " seeds"
                          : std::string()) +
             " (" + to_string(c.method) + ", " + attempts + ")";
    case GripperOutcome::kRuledOut:
      return "ruled out: " + c.reason;
    case GripperOutcome::kNoCandidate:
      return "no candidate";
    case GripperOutcome::kFailed:
      return c.reason.empty() ? "failed (" + to_string(c.method) + ", " + attempts + ")"
                              : "failed (" + to_string(c.method) + "): " + c.reason;
  }
  return kNoValue;
}

Table to_table(const GripperObjectTable& t) {
  Table table{"Gripper x object", {"model"}, {}};
  table.columns.insert(table.columns.end(), t.grippers.begin(), t.grippers.end());
  for (const GripperObjectRow& row : t.rows) {
    std::vector<std::string> cells{row.object};
    for (const auto& c : row.cells) cells.push_back(c ? gripper_object_cell(*c) : kNoValue);
    table.rows.push_back(std::move(cells));
  }
  return table;
}

json to_json(const GripperObjectTable& t) {
  json rows = json::array();
  for (const GripperObjectRow& row : t.rows) {
    json cells = json::array();
    for (std::size_t k = 0; k < row.cells.size(); ++k) {
      if (!row.cells[k]) continue;
      const GripperObjectCell& c = *row.cells[k];
      json one = {{"gripper", t.grippers[k]},      {"outcome", to_string(c.outcome)},
                  {"method", to_string(c.method)}, {"attempts", c.attempts},
                  {"caged_seeds", c.caged_seeds},  {"seeds", c.seeds}};
      if (!c.reason.empty()) one["reason"] = c.reason;
      cells.push_back(one);
    }
    rows.push_back({{"object", row.object}, {"cells", cells}});
  }
  return {{"grippers", t.grippers}, {"objects", rows}};
}

SuiteRunCounts run_suite(const Suite& suite, const std::map<std::string, StageFunction>& stages,
                         const SuiteRunOptions& options) {
  for (const auto& stage : suite.stages)
    if (!stages.count(stage)) throw InputError(suite.name + ": unknown stage '" + stage + "'");
  if (options.shard_count < 1 || options.shard_index < 0 ||
      options.shard_index >= options.shard_count)
    throw InputError("--shard K/N needs 0 <= K < N");
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < suite.scenes.size(); ++i)
    if (static_cast<int>(i % options.shard_count) == options.shard_index) todo.push_back(i);
  std::error_code ec;
  fs::create_directories(options.out_dir + "/scenes", ec);
  if (ec || !fs::is_directory(options.out_dir + "/scenes"))
    throw InputError("--out: cannot create the folder " + options.out_dir + "/scenes");
  if (options.resume) remove_stale_results(options.out_dir);
  std::vector<std::string> paths;  // checked before any scene runs
  for (std::size_t index : todo)
    paths.push_back(result_path(options.out_dir, suite, suite.scenes[index]));

  Progress progress(todo.size(), suite.name, options.quiet);
  std::vector<int> failed(todo.size(), 0), refused(todo.size(), 0);
  const int jobs = options.jobs > 0
                       ? options.jobs
                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(std::size_t(0), todo.size(), [&](std::size_t i) {
      const Scene& scene = suite.scenes[todo[i]];
      const json key = run_key(suite, scene, options.repeat);
      const std::string& path = paths[i];
      if (options.resume && reusable(path, key)) {
        progress.step(scene.name + " (kept)");
        return;
      }
      SceneResult record;  // the file's own keys; the stages add theirs to `result`
      record.scene = scene.name;
      record.index = todo[i];
      record.file = scene.file;
      record.suite = suite.name;
      record.seed = scene.seed;
      json result = to_json(record);
      result["run_key"] = key;
      try {
        PipelineState state = make_pipeline_state(scene, options.out_dir, &suite);
        record.intake = IntakeStageResult{std::nullopt, state.intake};
        for (const auto& stage : suite.stages) stages.at(stage)(state, options.repeat, result);
      } catch (const IntakeRefused& e) {
        record.intake = IntakeStageResult{e.what(), {}};
        refused[i] = 1;
      } catch (const std::exception& e) {
        record.error = e.what();
        failed[i] = 1;
      }
      record.complete = true;
      result = merge_details(to_json(record), result);
      write_file_atomic(path, result.dump(2) + "\n");
      progress.step(scene.name + (failed[i] ? " (error)" : refused[i] ? " (refused)" : ""));
    });
  });
  write_suite_tables({options.out_dir}, options.out_dir);
  return {static_cast<int>(std::count(failed.begin(), failed.end(), 1)),
          static_cast<int>(std::count(refused.begin(), refused.end(), 1))};
}

namespace {

// Each scene's file as read: the document (results.json holds it as it is) and its typed part.
struct SceneFile {
  json document;
  SceneResult result;
};

// The complete scene files under each dir/scenes, keyed by scene index and name (a later
// directory's file for the same scene wins); the suite name of the first one read.
std::map<std::pair<std::size_t, std::string>, SceneFile> read_scene_files(
    const std::vector<std::string>& dirs, std::string& suite_name) {
  std::map<std::pair<std::size_t, std::string>, SceneFile> by_scene;
  for (const auto& dir : dirs) {
    const fs::path scenes_dir = fs::path(dir) / "scenes";
    std::error_code ec;
    if (!fs::is_directory(scenes_dir, ec)) throw InputError(dir + ": no scenes/ folder of results");
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(scenes_dir))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      json document = read_json_file(file.string());
      const JsonField f(document, file.string());
      if (!f.member("complete").boolean()) continue;
      SceneResult result = scene_result_from_json(f);
      if (suite_name.empty()) suite_name = result.suite;
      std::pair<std::size_t, std::string> key{result.index, result.scene};
      by_scene[key] = {std::move(document), std::move(result)};
    }
  }
  return by_scene;
}

}  // namespace

std::pair<std::string, std::vector<SceneResult>> read_scene_results(const std::string& dir) {
  std::string suite_name;
  std::vector<SceneResult> scenes;
  for (auto& [key, scene] : read_scene_files({dir}, suite_name))
    scenes.push_back(std::move(scene.result));
  return {suite_name, std::move(scenes)};
}

std::size_t write_suite_tables(const std::vector<std::string>& dirs, const std::string& out_dir) {
  std::string suite_name;
  auto by_scene = read_scene_files(dirs, suite_name);
  std::vector<SceneResult> scenes;
  std::vector<json> documents;
  for (auto& [key, scene] : by_scene) {
    scenes.push_back(std::move(scene.result));
    documents.push_back(std::move(scene.document));
  }

  fs::create_directories(out_dir);
  const std::vector<Table> tables = suite_tables(scenes);
  std::string all = "# " + (suite_name.empty() ? std::string("results") : suite_name) + "\n\n";
  for (const Table& t : tables) {
    const std::string base = out_dir + "/" + table_file_name(t.title);
    write_file_atomic(base + ".csv", to_csv(t));
    write_file_atomic(base + ".md", to_markdown(t));
    all += to_markdown(t) + "\n";
  }
  std::vector<std::string> errors;
  for (const SceneResult& s : scenes)
    if (s.error) errors.push_back(s.scene + ": " + *s.error);
  if (!errors.empty()) {
    all += "### Errors\n\n";
    for (const auto& e : errors) all += "- " + e + "\n";
  }
  std::vector<std::string> refusals;
  for (const SceneResult& s : scenes)
    if (refused(s)) refusals.push_back(s.scene + ": " + *s.intake->refused);
  if (!refusals.empty()) {
    all += (errors.empty() ? "" : "\n") + std::string("### Refused objects\n\n");
    for (const auto& r : refusals) all += "- " + r + "\n";
  }
  write_file_atomic(out_dir + "/tables.md", all);

  json versions = json::object();
  for (const auto& [lib, version] : core_library_versions()) versions[lib] = version;
  json results = {
      {"suite", suite_name},
      {"machine", {{"cpu", cpu_model()}, {"cores", std::thread::hardware_concurrency()}}},
      {"versions", versions},
      {"scenes", documents}};
  const GripperObjectTable hands = gripper_object_table(scenes);
  if (!hands.rows.empty()) results["gripper_object"] = to_json(hands);
  write_file_atomic(out_dir + "/results.json", results.dump(2) + "\n");
  // The interactive page of the tables and scenes (bench/viewer.hpp).
  write_suite_viewer(out_dir, suite_name, tables, documents);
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
