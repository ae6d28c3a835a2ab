#include "huecap/solve/butterworth.hpp"

#include <algorithm>
#include <cmath>

#include "huecap/error.hpp"

namespace huecap {

namespace {

struct Biquad {
    double b0, b1, b2, a1, a2;
};

// Second-order Butterworth low pass by the bilinear transform, cutoff pre-warped and corrected
// for two passes.
Biquad design(double cutoff_hz, double rate_hz) {
    const double pass_correction = std::pow(std::sqrt(2.0) - 1.0, 0.25);  // 0.802 for two passes
    const double wc = std::tan(M_PI * cutoff_hz / rate_hz) / pass_correction;
    const double k1 = std::sqrt(2.0) * wc, k2 = wc * wc;
    const double a0 = 1 + k1 + k2;
    Biquad q;
    q.b0 = k2 / a0;
    q.b1 = 2 * q.b0;
    q.b2 = q.b0;
    q.a1 = 2 * (k2 - 1) / a0;
    q.a2 = (1 - k1 + k2) / a0;
    return q;
}

// One pass, the state started as if the signal had always been x[0] (unit DC gain).
void run(const Biquad& q, std::vector<double>& x) {
    double x1 = x[0], x2 = x[0], y1 = x[0], y2 = x[0];
    for (double& v : x) {
        const double y = q.b0 * v + q.b1 * x1 + q.b2 * x2 - q.a1 * y1 - q.a2 * y2;
        x2 = x1, x1 = v, y2 = y1, y1 = y;
        v = y;
    }
}

}  // namespace

void butterworth_zero_phase(std::vector<double>& samples, double cutoff_hz, double rate_hz) {
    if (!(rate_hz > 0)) throw Error("low-pass filter: the take has no frame rate");
    if (!(cutoff_hz > 0 && cutoff_hz < 0.5 * rate_hz * 0.802))
        throw Error("low-pass cutoff " + std::to_string(cutoff_hz) + " Hz must be above 0 and below " +
                    std::to_string(0.5 * rate_hz * 0.802) + " Hz for " + std::to_string(rate_hz) + " frames/s");
    const int n = static_cast<int>(samples.size());
    if (n < 4) return;
    const Biquad q = design(cutoff_hz, rate_hz);
    // Odd reflection about the end samples, about one cutoff period long.
    const int pad = std::min(n - 1, std::max(6, static_cast<int>(std::lround(rate_hz / cutoff_hz))));
    std::vector<double> x;
    x.reserve(n + 2 * pad);
    for (int i = pad; i >= 1; --i) x.push_back(2 * samples[0] - samples[i]);
    x.insert(x.end(), samples.begin(), samples.end());
    for (int i = 1; i <= pad; ++i) x.push_back(2 * samples[n - 1] - samples[n - 1 - i]);
    run(q, x);
    std::reverse(x.begin(), x.end());
    run(q, x);
    std::reverse(x.begin(), x.end());
    std::copy(x.begin() + pad, x.begin() + pad + n, samples.begin());
}

void lowpass_markers(MarkerSequence& m, double cutoff_hz) {
    std::vector<double> run_samples;
    for (int k = 0; k < m.marker_count(); ++k) {
        int f = 0;
        while (f < m.frame_count()) {
            if (m.is_missing(f, k)) {
                ++f;
                continue;
            }
            const int start = f;
            while (f < m.frame_count() && !m.is_missing(f, k)) ++f;
            for (int axis = 0; axis < 3; ++axis) {
                run_samples.clear();
                for (int i = start; i < f; ++i) run_samples.push_back(m.at(i, k)[axis]);
                butterworth_zero_phase(run_samples, cutoff_hz, m.rate);
                for (int i = start; i < f; ++i) m.at(i, k)[axis] = static_cast<float>(run_samples[i - start]);
            }
        }
    }
}

}  // namespace huecap
