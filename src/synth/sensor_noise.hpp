#pragma once
// Sensor noise for synthetic images: zero-mean Gaussian noise of a given standard deviation
// (8-bit levels) added to every channel, the result rounded and clipped to 0..255.
#include <opencv2/core.hpp>
#include <vector>

namespace huecap::synth::detail {

// Since an image's levels are whole numbers, rounding the noisy value is adding the noise
// rounded to a whole number; that rounded noise is drawn from its exact distribution by table
// lookup on 16-bit uniform numbers (tails beyond about 4.3 sigma, 1 in 65536, are cut),
// several times faster than Gaussian numbers in floating point.
class SensorNoise {
public:
    explicit SensorNoise(double sigma);
    // Adds noise in place to an 8-bit image (any number of channels), drawing from `rng`.
    void add(cv::Mat& image, cv::RNG& rng) const;

private:
    std::vector<short> rounded_;  // per 16-bit uniform number: the rounded noise value
};

}  // namespace huecap::synth::detail
