#pragma once
// The stages of the long computations, as they report them to their caller: an algorithm says
// when it enters and leaves a stage, and the caller times the stages or shows progress. The
// algorithms keep no clock; the one timer is the bench's (bench/timer.hpp).

#include <cstddef>
#include <functional>

namespace cagebench {

enum class Stage {
  kTetrahedralisation,  // the solid's tet mesh (neck detection)
  kDistanceField,       // distance of the tet-mesh vertices to the surface
  kNeckSearch,          // superlevel filtration, paths and necks
  kSkeleton,            // curve skeleton of the surface
  kForkSearch,          // double forks on the skeleton
  kEscapeTrial,         // one escape trial (index: the trial's index in its run)
};

enum class StageEvent { kBegin, kEnd };

// Called as a stage begins and as it ends; `index` tells repeated stages apart (0 when the stage
// is not repeated). A stage may be entered more than once with the same index (a second fork
// search); its times add up. Escape trials run in parallel, so a listener may be called from
// several threads at once and must be thread-safe; it must not throw. An empty listener listens to
// nothing.
using StageListener = std::function<void(Stage stage, StageEvent event, std::size_t index)>;

// Reports kBegin to `listener` on construction and kEnd on destruction (also when unwinding).
// `listener` must outlive the scope.
class StageScope {
 public:
  StageScope(const StageListener& listener, Stage stage, std::size_t index = 0)
      : listener_(listener), stage_(stage), index_(index) {
    if (listener_) listener_(stage_, StageEvent::kBegin, index_);
  }
  StageScope(const StageScope&) = delete;
  StageScope& operator=(const StageScope&) = delete;
  ~StageScope() {
    if (listener_) listener_(stage_, StageEvent::kEnd, index_);
  }

 private:
  const StageListener& listener_;
  Stage stage_;
  std::size_t index_;
};

}  // namespace cagebench
