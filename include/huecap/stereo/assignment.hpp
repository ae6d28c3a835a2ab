#pragma once
// Minimum-cost one-to-one assignment (the Hungarian method, O(n^3) with potentials), shared by
// the stereo link table and the frame-to-frame tracker.
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace huecap {

inline constexpr double kForbidden = std::numeric_limits<double>::infinity();

// cost is rows x cols; kForbidden (or any non-finite value) marks a pair that must not be made.
// Each row is paired with at most one column and vice versa. A pair is made only when its cost
// is below the cost of leaving both unpaired (unpaired_cost each), so the result minimises
//   sum(cost of made pairs) + unpaired_cost * (number of rows and columns left unpaired).
// Returns, per row, the column it is paired with or -1.
std::vector<int> assign_min_cost(const Eigen::MatrixXd& cost, double unpaired_cost);

}  // namespace huecap
