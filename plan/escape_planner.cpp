#include "cagebench/plan/escape_planner.hpp"

#include "cagebench/base/child_process.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/geometry/random.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>

namespace cagebench {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

const std::vector<PlannerKind>& planner_kinds() {
  static const std::vector<PlannerKind> kinds = {PlannerKind::kRrtConnect, PlannerKind::kBiTrrt,
                                                 PlannerKind::kKpiece, PlannerKind::kPrm,
                                                 PlannerKind::kBitStar};
  return kinds;
}

// The pose of the object, as the motion from its start placement: its bounding-sphere centre
// (start: `centre`) moved to the state's position, the object turned about it by the state's
// rotation.
Motion motion_of(const ob::State* state, const Vec3& centre) {
  const auto* s = state->as<ob::SE3StateSpace::StateType>();
  const auto& q = s->rotation();
  const Eigen::Quaterniond rotation(q.w, q.x, q.y, q.z);
  Motion m = Motion::Identity();
  m.linear() = rotation.normalized().toRotationMatrix();
  m.translation() = Vec3(s->getX(), s->getY(), s->getZ()) - m.linear() * centre;
  return m;
}

Vec3 position_of(const ob::State* state) {
  const auto* s = state->as<ob::SE3StateSpace::StateType>();
  return Vec3(s->getX(), s->getY(), s->getZ());
}

double rotation_angle(const ob::State* a, const ob::State* b) {
  const auto& p = a->as<ob::SE3StateSpace::StateType>()->rotation();
  const auto& q = b->as<ob::SE3StateSpace::StateType>()->rotation();
  const double dot = std::abs(p.x * q.x + p.y * q.y + p.z * q.z + p.w * q.w);
  return 2 * std::acos(std::min(1.0, dot));
}

// Everything a run's checkers share: the collision world, the object's centre and radius, the
// motion-check step, and the count of collision queries.
struct RunContext {
  const CollisionWorld* world = nullptr;
  Vec3 centre = Vec3::Zero();
  double radius = 0;
  double step = 0;
  mutable std::uint64_t checks = 0;

  bool valid(const ob::State* state) const {
    ++checks;
    return !world->collides(motion_of(state, centre));
  }
  // An upper bound on how far any point of the object moves between two states: the centre's
  // displacement plus the radius times the angle turned.
  double displacement(const ob::State* a, const ob::State* b) const {
    return (position_of(a) - position_of(b)).norm() + radius * rotation_angle(a, b);
  }
};

class CollisionChecker : public ob::StateValidityChecker {
 public:
  CollisionChecker(const ob::SpaceInformationPtr& si, const RunContext& context)
      : ob::StateValidityChecker(si), context_(context) {}
  bool isValid(const ob::State* state) const override {
    return si_->satisfiesBounds(state) && context_.valid(state);
  }

 private:
  const RunContext& context_;
};

// Checks a motion at poses no farther apart than the step for any point of the object.
class StepMotionValidator : public ob::MotionValidator {
 public:
  StepMotionValidator(const ob::SpaceInformationPtr& si, const RunContext& context)
      : ob::MotionValidator(si), context_(context) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> last(nullptr, 0);
    return checkMotion(s1, s2, last);
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const int pieces =
        std::max(1, static_cast<int>(std::ceil(context_.displacement(s1, s2) / context_.step)));
    ob::State* probe = si_->allocState();
    bool ok = true;
    int i = 1;
    for (; i <= pieces; ++i) {
      si_->getStateSpace()->interpolate(s1, s2, double(i) / pieces, probe);
      if (!si_->isValid(probe)) {
        ok = false;
        break;
      }
    }
    if (ok) {
      ++valid_;
    } else {
      ++invalid_;
      last_valid.second = double(i - 1) / pieces;
      if (last_valid.first)
        si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
    }
    si_->freeState(probe);
    return ok;
  }

 private:
  const RunContext& context_;
};

// The goal: the object's bounding sphere clear of the tools' bounding sphere, i.e. its centre
// farther than `clear` from the tools' centre. Goal poses are sampled just beyond that, in any
// orientation.
class ClearOfTools : public ob::GoalSampleableRegion {
 public:
  ClearOfTools(const ob::SpaceInformationPtr& si, const Vec3& tools_centre, double clear,
               unsigned int samples)
      : ob::GoalSampleableRegion(si), centre_(tools_centre), clear_(clear), samples_(samples) {
    setThreshold(0);
  }
  double distanceGoal(const ob::State* state) const override {
    return std::max(0.0, clear_ - (position_of(state) - centre_).norm());
  }
  bool isSatisfied(const ob::State* state) const override {
    return (position_of(state) - centre_).norm() > clear_;
  }
  bool isSatisfied(const ob::State* state, double* distance) const override {
    if (distance) *distance = distanceGoal(state);
    return isSatisfied(state);
  }
  void sampleGoal(ob::State* state) const override {
    Vec3 direction;
    do {
      direction = Vec3(rng_.gaussian01(), rng_.gaussian01(), rng_.gaussian01());
    } while (direction.norm() < 1e-9);
    const Vec3 p = centre_ + 1.02 * clear_ * direction.normalized();
    auto* s = state->as<ob::SE3StateSpace::StateType>();
    s->setXYZ(p.x(), p.y(), p.z());
    double q[4];
    rng_.quaternion(q);
    s->rotation().x = q[0];
    s->rotation().y = q[1];
    s->rotation().z = q[2];
    s->rotation().w = q[3];
  }
  unsigned int maxSampleCount() const override { return samples_; }

 private:
  Vec3 centre_;
  double clear_;
  unsigned int samples_;
  mutable ompl::RNG rng_;
};

ob::PlannerPtr make_planner(PlannerKind kind, const ob::SpaceInformationPtr& si) {
  switch (kind) {
    case PlannerKind::kRrtConnect:
      return std::make_shared<og::RRTConnect>(si);
    case PlannerKind::kBiTrrt:
      return std::make_shared<og::BiTRRT>(si);
    case PlannerKind::kKpiece:
      return std::make_shared<og::KPIECE1>(si);
    case PlannerKind::kPrm:
      return std::make_shared<og::LazyPRM>(si);
    case PlannerKind::kBitStar: {
      auto planner = std::make_shared<og::BITstar>(si);
      planner->setStopOnSolnImprovement(true);
      return planner;
    }
  }
  throw InputError("unknown planner");
}

// The step of options, or the automatic one: half the thinnest tool, and at most a twentieth of
// the object's radius, so that neither a tool nor a thin part of the object is jumped over.
double motion_step(const CollisionWorld& world, const PlanOptions& options) {
  if (options.step > 0) return options.step;
  return std::min(0.5 * world.thinnest_tool(), world.body_sphere().radius / 20);
}

void validate(const PlanOptions& options) {
  if (!std::isfinite(options.time_limit) || options.time_limit <= 0)
    throw InputError("the planning time must be a positive number of seconds");
  if (options.runs < 1) throw InputError("at least one planning run is needed");
  if (!std::isfinite(options.step) || options.step < 0)
    throw InputError("the motion-check step must be 0 (automatic) or a positive length");
}

// A run travels from the child process as its numbers, then the path's motions.
std::string serialise(const PlanRun& run) {
  std::string bytes;
  auto put = [&](const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); };
  const std::int32_t outcome = static_cast<std::int32_t>(run.outcome);
  const std::uint64_t poses = run.path.size();
  put(&run.seed, sizeof run.seed);
  put(&outcome, sizeof outcome);
  put(&run.seconds, sizeof run.seconds);
  put(&run.states_checked, sizeof run.states_checked);
  put(&run.path_length, sizeof run.path_length);
  put(&run.path_rotation, sizeof run.path_rotation);
  put(&run.min_clearance, sizeof run.min_clearance);
  put(&poses, sizeof poses);
  for (const Motion& m : run.path) put(m.matrix().data(), 16 * sizeof(double));
  bytes += run.failure;
  return bytes;
}

std::optional<PlanRun> deserialise(const std::string& bytes) {
  PlanRun run;
  std::size_t at = 0;
  auto get = [&](void* p, std::size_t n) {
    if (at + n > bytes.size()) return false;
    std::memcpy(p, bytes.data() + at, n);
    at += n;
    return true;
  };
  std::int32_t outcome = 0;
  std::uint64_t poses = 0;
  if (!get(&run.seed, sizeof run.seed) || !get(&outcome, sizeof outcome) ||
      !get(&run.seconds, sizeof run.seconds) ||
      !get(&run.states_checked, sizeof run.states_checked) ||
      !get(&run.path_length, sizeof run.path_length) ||
      !get(&run.path_rotation, sizeof run.path_rotation) ||
      !get(&run.min_clearance, sizeof run.min_clearance) || !get(&poses, sizeof poses))
    return std::nullopt;
  if (outcome < 0 || outcome > static_cast<int>(PlanOutcome::kFailed)) return std::nullopt;
  run.outcome = static_cast<PlanOutcome>(outcome);
  if (poses > (bytes.size() - at) / (16 * sizeof(double))) return std::nullopt;
  run.path.resize(poses);
  for (Motion& m : run.path)
    if (!get(m.matrix().data(), 16 * sizeof(double))) return std::nullopt;
  run.failure = bytes.substr(at);
  return run;
}

}  // namespace

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (PlannerKind k : planner_kinds()) n.push_back(to_string(k));
    return n;
  }();
  return names;
}

std::string to_string(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::kRrtConnect:
      return "rrtconnect";
    case PlannerKind::kBiTrrt:
      return "bitrrt";
    case PlannerKind::kKpiece:
      return "kpiece";
    case PlannerKind::kPrm:
      return "prm";
    case PlannerKind::kBitStar:
      return "bitstar";
  }
  return "unknown";
}

PlannerKind planner_kind_from_string(const std::string& name) {
  for (PlannerKind k : planner_kinds())
    if (to_string(k) == name) return k;
  std::string known;
  for (const std::string& n : planner_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown planner '" + name + "': expected one of " + known);
}

std::string to_string(PlanOutcome outcome) {
  switch (outcome) {
    case PlanOutcome::kEscaped:
      return "escaped";
    case PlanOutcome::kNoEscape:
      return "no escape";
    case PlanOutcome::kFailed:
      return "failed";
  }
  return "unknown";
}

std::uint64_t run_seed(std::uint64_t seed, int index) {
  return splitmix64(splitmix64(seed) ^ (0xA0761D6478BD642Full * std::uint64_t(index + 1)));
}

PlanRun plan_escape_run(const CollisionWorld& world, const PlanOptions& options,
                        std::uint64_t seed) {
  validate(options);
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const std::uint32_t seed32 = static_cast<std::uint32_t>(seed ^ (seed >> 32));
  ompl::RNG::setSeed(seed32 == 0 ? 1 : seed32);

  RunContext context;
  context.world = &world;
  context.centre = world.body_sphere().center;
  context.radius = world.body_sphere().radius;
  context.step = motion_step(world, options);
  const Ball tools = world.tools_sphere();
  const double clear = tools.radius + context.radius;

  PlanRun run;
  run.seed = seed;
  if ((context.centre - tools.center).norm() > clear) {  // nothing to escape from
    run.outcome = PlanOutcome::kEscaped;
    run.path = {Motion::Identity()};
    run.min_clearance = world.clearance(Motion::Identity());
    return run;
  }

  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  const double half = 1.1 * clear;
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, tools.center[i] - half);
    bounds.setHigh(i, tools.center[i] + half);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<CollisionChecker>(si, context));
  si->setMotionValidator(std::make_shared<StepMotionValidator>(si, context));
  si->setup();

  ob::ScopedState<ob::SE3StateSpace> start(space);
  start->setXYZ(context.centre.x(), context.centre.y(), context.centre.z());
  start->rotation().setIdentity();
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  problem->addStartState(start);
  // BIT* takes every goal sample the goal offers at its start; the others draw them as they go.
  const unsigned int goal_samples = options.planner == PlannerKind::kBitStar ? 64 : UINT_MAX;
  problem->setGoal(std::make_shared<ClearOfTools>(si, tools.center, clear, goal_samples));
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(objective->infiniteCost());
  problem->setOptimizationObjective(objective);

  const ob::PlannerPtr planner = make_planner(options.planner, si);
  planner->setProblemDefinition(problem);
  planner->setup();
  const auto begin = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = planner->solve(ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(options.time_limit),
      ob::PlannerTerminationCondition(
          [&] { return options.max_states > 0 && context.checks >= options.max_states; })));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  run.states_checked = context.checks;
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !problem->hasExactSolution()) {
    run.outcome = PlanOutcome::kNoEscape;
    return run;
  }
  run.outcome = PlanOutcome::kEscaped;
  auto path = *problem->getSolutionPath()->as<og::PathGeometric>();
  og::PathSimplifier simplifier(si);
  simplifier.reduceVertices(path);
  simplifier.collapseCloseVertices(path);
  const std::vector<ob::State*>& states = path.getStates();
  run.min_clearance = std::numeric_limits<double>::infinity();
  ob::State* probe = si->allocState();
  for (std::size_t k = 0; k < states.size(); ++k) {
    run.path.push_back(motion_of(states[k], context.centre));
    run.min_clearance = std::min(run.min_clearance, world.clearance(run.path.back()));
    if (k + 1 == states.size()) break;
    run.path_length += (position_of(states[k + 1]) - position_of(states[k])).norm();
    run.path_rotation += rotation_angle(states[k], states[k + 1]);
    // Clearance is sampled every four motion-check steps (collision was checked at every step).
    const int pieces =
        std::max(1, static_cast<int>(std::ceil(context.displacement(states[k], states[k + 1]) /
                                               (4 * context.step))));
    for (int i = 1; i < pieces; ++i) {
      space->interpolate(states[k], states[k + 1], double(i) / pieces, probe);
      run.min_clearance =
          std::min(run.min_clearance, world.clearance(motion_of(probe, context.centre)));
    }
  }
  si->freeState(probe);
  return run;
}

PlanReport plan_escapes(const PlanBody& body, const PlanTools& tools, const PlanOptions& options,
                        const PlanRunListener& listener) {
  validate(options);
  const CollisionWorld world(body, tools);
  if (const auto problem = world.start_problem())
    throw InputError("the start pose is in collision: " + *problem);
  PlanReport report;
  report.options = options;
  report.step = motion_step(world, options);
  report.object_sphere = world.body_sphere();
  report.tools_sphere = world.tools_sphere();
  report.runs.resize(options.runs);
  // A run that does not end within its time limit and a minute more is killed and counted failed.
  const double deadline = options.time_limit + 60;
  tbb::parallel_for(0, options.runs, 1, [&](int i) {
    const std::uint64_t seed = run_seed(options.seed, i);
    const auto attempt = [&] {
      return run_in_child_process(
          [&]() -> std::optional<std::string> {
            try {
              return serialise(plan_escape_run(world, options, seed));
            } catch (const std::exception& e) {
              PlanRun failed;
              failed.seed = seed;
              failed.failure = std::string("the planner stopped: ") + e.what();
              return serialise(failed);
            }
          },
          deadline);
    };
    // A child that dies without an answer is started again (twice at most): the run is the same
    // for its seed, and a child forked while other threads of this process hold a lock it needs
    // may not get far.
    std::optional<PlanRun> run;
    std::string why;
    for (int tries = 0; tries < 3 && !run; ++tries) {
      const ChildResult child = attempt();
      if (child.bytes) run = deserialise(*child.bytes);
      why = child.bytes && !run ? "the child process sent a malformed answer" : child.why();
    }
    if (!run) {
      run = PlanRun{};
      run->seed = seed;
      run->seconds = options.time_limit;
      run->failure = why + " (3 tries)";
    }
    report.runs[i] = *run;
    if (listener) listener(i, report.runs[i]);
  });
  for (const PlanRun& r : report.runs) {
    report.escapes += r.outcome == PlanOutcome::kEscaped;
    report.failed += r.outcome == PlanOutcome::kFailed;
  }
  return report;
}

double median_escape_seconds(const PlanReport& report) {
  std::vector<double> times;
  for (const PlanRun& r : report.runs)
    if (r.outcome == PlanOutcome::kEscaped) times.push_back(r.seconds);
  if (times.empty()) return 0;
  std::sort(times.begin(), times.end());
  const std::size_t n = times.size();
  return n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
}

}  // namespace cagebench
