// The minimum-cost assignment against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

#include "huecap/stereo/assignment.hpp"

using namespace huecap;

namespace {

double total(const Eigen::MatrixXd& cost, double unpaired, const std::vector<int>& match) {
    double sum = 0.0;
    int paired = 0;
    for (std::size_t i = 0; i < match.size(); ++i)
        if (match[i] >= 0) {
            sum += cost(static_cast<Eigen::Index>(i), match[i]);
            ++paired;
        }
    return sum + unpaired * static_cast<double>(cost.rows() + cost.cols() - 2 * paired);
}

// Every partial one-to-one matching, by recursion over rows.
double brute_force(const Eigen::MatrixXd& cost, double unpaired) {
    double best = std::numeric_limits<double>::infinity();
    std::vector<int> match(static_cast<std::size_t>(cost.rows()), -1);
    std::vector<char> used(static_cast<std::size_t>(cost.cols()), 0);
    std::function<void(int)> go = [&](int row) {
        if (row == cost.rows()) {
            best = std::min(best, total(cost, unpaired, match));
            return;
        }
        match[static_cast<std::size_t>(row)] = -1;
        go(row + 1);
        for (int j = 0; j < cost.cols(); ++j) {
            if (used[static_cast<std::size_t>(j)] || !std::isfinite(cost(row, j))) continue;
            used[static_cast<std::size_t>(j)] = 1;
            match[static_cast<std::size_t>(row)] = j;
            go(row + 1);
            used[static_cast<std::size_t>(j)] = 0;
        }
        match[static_cast<std::size_t>(row)] = -1;
    };
    go(0);
    return best;
}

}  // namespace

TEST(Assignment, MatchesBruteForceWithForbiddenPairsAndUnpairedCost) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(0.0, 10.0);
    std::uniform_int_distribution<int> size(0, 5);
    for (int trial = 0; trial < 400; ++trial) {
        const int rows = size(rng), cols = size(rng);
        Eigen::MatrixXd cost(rows, cols);
        for (int i = 0; i < rows; ++i)
            for (int j = 0; j < cols; ++j) cost(i, j) = u(rng) < 2.5 ? kForbidden : u(rng);
        const double unpaired = trial % 2 ? 3.0 : 1e6;
        const std::vector<int> match = assign_min_cost(cost, unpaired);
        ASSERT_EQ(match.size(), static_cast<std::size_t>(rows));
        std::vector<int> cols_used;
        for (int j : match)
            if (j >= 0) {
                ASSERT_LT(j, cols);
                cols_used.push_back(j);
            }
        std::sort(cols_used.begin(), cols_used.end());
        EXPECT_EQ(std::adjacent_find(cols_used.begin(), cols_used.end()), cols_used.end()) << "a column used twice";
        for (std::size_t i = 0; i < match.size(); ++i)
            if (match[i] >= 0) {
                EXPECT_TRUE(std::isfinite(cost(static_cast<Eigen::Index>(i), match[i])));
            }
        EXPECT_NEAR(total(cost, unpaired, match), brute_force(cost, unpaired), 1e-6) << "trial " << trial;
    }
}

TEST(Assignment, GlobalOptimumBeatsGreedy) {
    // Greedy row by row would give row 0 column 0 (cost 1) and row 1 column 1 (cost 10).
    Eigen::MatrixXd cost(2, 2);
    cost << 1, 2, 2, 10;
    EXPECT_EQ(assign_min_cost(cost, 100), (std::vector<int>{1, 0}));
}
