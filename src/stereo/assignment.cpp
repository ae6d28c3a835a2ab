#include "huecap/stereo/assignment.hpp"

#include <algorithm>
#include <cmath>

#include "huecap/error.hpp"

namespace huecap {

std::vector<int> assign_min_cost(const Eigen::MatrixXd& cost, double unpaired_cost) {
    const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
    std::vector<int> result(static_cast<std::size_t>(rows), -1);
    if (rows == 0 || cols == 0) return result;
    if (!(unpaired_cost >= 0) || !std::isfinite(unpaired_cost))
        throw Error("assignment: the unpaired cost must be finite and not negative");

    // Square problem of size rows + cols: real pairs, "row unpaired" and "column unpaired"
    // dummies, and free dummy-dummy pairs. `big` exceeds any total of allowed costs, so a
    // forbidden pair is never chosen while a dummy is available.
    double largest = unpaired_cost;
    for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j)
            if (std::isfinite(cost(i, j))) largest = std::max(largest, std::abs(cost(i, j)));
    const int n = rows + cols;
    const double big = (largest + 1.0) * (n + 1) * 4.0;
    Eigen::MatrixXd a = Eigen::MatrixXd::Constant(n, n, big);
    for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j)
            if (std::isfinite(cost(i, j))) a(i, j) = cost(i, j);
    for (int i = 0; i < rows; ++i) a(i, cols + i) = unpaired_cost;
    for (int j = 0; j < cols; ++j) a(rows + j, j) = unpaired_cost;
    a.bottomRightCorner(cols, rows).setZero();

    // Hungarian method with row and column potentials (1-based, column 0 is a sentinel).
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> u(static_cast<std::size_t>(n + 1), 0.0), v(static_cast<std::size_t>(n + 1), 0.0);
    std::vector<int> p(static_cast<std::size_t>(n + 1), 0), way(static_cast<std::size_t>(n + 1), 0);
    for (int i = 1; i <= n; ++i) {
        p[0] = i;
        int j0 = 0;
        std::vector<double> minv(static_cast<std::size_t>(n + 1), inf);
        std::vector<char> used(static_cast<std::size_t>(n + 1), 0);
        do {
            used[j0] = 1;
            const int i0 = p[j0];
            double delta = inf;
            int j1 = 0;
            for (int j = 1; j <= n; ++j) {
                if (used[j]) continue;
                const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
                if (cur < minv[j]) {
                    minv[j] = cur;
                    way[j] = j0;
                }
                if (minv[j] < delta) {
                    delta = minv[j];
                    j1 = j;
                }
            }
            for (int j = 0; j <= n; ++j) {
                if (used[j]) {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
        } while (p[j0] != 0);
        do {
            const int j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    for (int j = 1; j <= cols; ++j) {
        const int i = p[j] - 1;
        if (i < rows && std::isfinite(cost(i, j - 1))) result[static_cast<std::size_t>(i)] = j - 1;
    }
    return result;
}

}  // namespace huecap
