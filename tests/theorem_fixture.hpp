#pragma once
// A certificate's theorem built in one expression, for tests that write expected names and cells.

#include "cagebench/certificate/certificate.hpp"

namespace cagebench::testing {

// The theorem `kind` with the given qualifiers (the reach condition, Corollary 1, the gap reach).
inline Theorem theorem(TheoremKind kind, bool reach = false, bool corollary_1 = false,
                       bool gap_reach = false) {
  Theorem t;
  t.kind = kind;
  t.reach = reach;
  t.corollary_1 = corollary_1;
  t.gap_reach = gap_reach;
  return t;
}

}  // namespace cagebench::testing
