#include "huecap/solve/target_uncertainty.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "huecap/error.hpp"

namespace huecap {

void weigh_by_stereo_uncertainty(JointTargets& t, const StereoUncertainty& model) {
    if (!model.valid()) throw Error("stereo uncertainty: focal length, baseline and pixel noise must be positive");
    std::vector<double> across;
    for (int f = 0; f < t.frames; ++f)
        for (int j = 0; j < t.joints; ++j)
            if (t.targeted(j) && t.has(f, j)) {
                // The smallest eigenvalue of the covariance is the across-ray variance.
                const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(model.covariance(t.at(f, j)), Eigen::EigenvaluesOnly);
                across.push_back(std::sqrt(e.eigenvalues()[0]));
            }
    if (across.empty()) return;
    std::nth_element(across.begin(), across.begin() + across.size() / 2, across.end());
    const double reference = across[across.size() / 2];
    t.noise_m = reference;
    t.shapes.assign(t.positions.size(), Eigen::Matrix3d::Identity());
    for (int f = 0; f < t.frames; ++f)
        for (int j = 0; j < t.joints; ++j)
            if (t.targeted(j) && t.has(f, j))
                t.shapes[static_cast<std::size_t>(f) * t.joints + j] = reference * reference * model.covariance(t.at(f, j)).inverse();
}

}  // namespace huecap
