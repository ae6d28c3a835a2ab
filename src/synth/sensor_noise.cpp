#include "sensor_noise.hpp"

#include <cmath>

#include "huecap/error.hpp"

namespace huecap::synth::detail {

// For each 16-bit uniform number u, the whole number k whose probability mass under the
// rounded Gaussian, P(round(N(0, sigma)) = k) = Phi((k + 1/2) / sigma) - Phi((k - 1/2) / sigma),
// contains (u + 1/2) / 65536.
SensorNoise::SensorNoise(double sigma) : rounded_(1 << 16, 0) {
    if (!(sigma > 0)) return;
    auto cdf = [&](int k) { return 0.5 * std::erfc(-(k + 0.5) / (sigma * std::sqrt(2.0))); };
    int k = -32767;
    while (k < 0 && cdf(k) < 0.5 / rounded_.size()) k = k / 2;  // jump close to the left tail
    while (k > -32767 && cdf(k - 1) >= 0.5 / rounded_.size()) --k;
    for (std::size_t u = 0; u < rounded_.size(); ++u) {
        const double p = (u + 0.5) / rounded_.size();
        while (k < 32767 && cdf(k) < p) ++k;
        rounded_[u] = static_cast<short>(k);
    }
}

void SensorNoise::add(cv::Mat& image, cv::RNG& rng) const {
    if (image.depth() != CV_8U) throw Error("sensor noise: the image must have 8-bit channels");
    const short* table = rounded_.data();
    const int values = image.cols * image.channels();
    for (int y = 0; y < image.rows; ++y) {
        unsigned char* row = image.ptr<unsigned char>(y);
        int x = 0;
        for (; x + 1 < values; x += 2) {
            const unsigned bits = rng.next();
            row[x] = cv::saturate_cast<unsigned char>(row[x] + table[bits & 0xffff]);
            row[x + 1] = cv::saturate_cast<unsigned char>(row[x + 1] + table[bits >> 16]);
        }
        if (x < values) row[x] = cv::saturate_cast<unsigned char>(row[x] + table[rng.next() & 0xffff]);
    }
}

}  // namespace huecap::synth::detail
