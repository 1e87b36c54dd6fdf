#pragma once
// What every fuzz target shares: the bytes of one input written to a file named as the reader
// expects (the readers take paths, as the command line gives them), and the rule that a refusal
// (InputError, base/error.hpp) is a normal outcome. Anything else a reader lets out (another
// exception, a crash, a sanitizer report) is a finding.

#include "cagebench/base/error.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace cagebench::fuzz {

// A folder of this process's own under $TMPDIR (else /tmp), created on first use and removed
// when the process exits normally.
const std::string& scratch_dir();

// Writes `size` bytes at `data` to scratch_dir()/name (replacing it; `name` may hold one
// sub-folder, created when missing) and returns the file's path.
std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& name);

// Prints the refusal's message on stderr when $CAGEBENCH_FUZZ_VERBOSE is set (to see which seeds
// a reader accepts), else nothing.
void note_refusal(const InputError& refusal);

// Runs `read`; an InputError (the documented refusal of bad input) ends it quietly, anything else
// propagates to the fuzzer.
template <class Read>
void refusal_is_fine(Read&& read) {
  try {
    read();
  } catch (const InputError& refusal) {
    note_refusal(refusal);
  }
}

}  // namespace cagebench::fuzz
