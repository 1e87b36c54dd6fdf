#pragma once
// Error kinds shared by every module: InputError is the user's input (exit code 2); anything
// else thrown is an internal error (exit code 1).

#include <stdexcept>
#include <string>

namespace cagebench {

// Bad input: a missing or malformed file, an unusable mesh, a wrong option value.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace cagebench
