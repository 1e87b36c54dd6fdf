#pragma once
// The outcome of asking for a gripper's caging loop at a finger angle where its pad corners do
// not bound a window (robots/gripper.hpp, caging_loop). A description is refused when this happens
// at any of the angles checked along its finger range as it is loaded; between them it can still
// happen, and then it is a fact of that pose: a pose file names it as a bad pose, a synthesis
// records it as the attempt's outcome.

#include <stdexcept>
#include <string>

namespace cagebench {

class NoCagingLoop : public std::runtime_error {
 public:
  // what(): "gripper NAME has no caging loop at phi = PHI: PROBLEM".
  NoCagingLoop(const std::string& gripper, double phi, const std::string& problem);

  double phi() const { return phi_; }
  // What is wrong with the window: "the window is not enclosed", "a pad corner is not on the
  // window boundary", ...
  const std::string& problem() const { return problem_; }

 private:
  double phi_;
  std::string problem_;
};

}  // namespace cagebench
