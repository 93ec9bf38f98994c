#pragma once
// How a transcription's variables and constraint rows fall on its knots, stated once so that
// solvers which work knot by knot (the knot-structured KKT solver) read it from here and
// never from block names. A row belongs to the earliest knot of the variables it depends on;
// the dynamics defects also depend on the next knot, every other row on one knot only.
#include <vector>

namespace torq {

struct KnotLayout {
  int num_knots = 0;
  std::vector<int> variable_knot;    // per decision variable
  std::vector<bool> variable_fixed;  // its bounds are equal (a given initial q, v = 0 at the ends)
  std::vector<int> row_knot;         // per constraint row
  /// The row also depends on variables of knot row_knot + 1 (a dynamics defect).
  std::vector<bool> row_couples_next_knot;
};

}  // namespace torq
