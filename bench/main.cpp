// cagebench: finds, proves and tests caging grasps of 3D objects.

#include "cagebench/bench/command_line.hpp"

int main(int argc, char** argv) {
  return cagebench::cli::run_command_line(argc, argv);
}
