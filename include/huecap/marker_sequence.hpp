#pragma once
// A take of 3-D marker positions: the meeting point of the capture front end and the file
// readers (C3D, TRC, CSV), and the input of the solver.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace huecap {

inline constexpr float kMissing = std::numeric_limits<float>::quiet_NaN();

// Internal convention: metres, right-handed, Y up. Positions are stored frame-major
// (frame * marker_count() + marker). A missing sample is NaN in all three coordinates.
struct MarkerSequence {
    std::vector<std::string> names;
    double rate = 0.0;     // frames per second
    int first_frame = 1;   // number of the first frame as the source counts it
    std::vector<Eigen::Vector3f> positions;
    // Empty, or one per sample: the source's residual or the capture's confidence
    // (NaN when unknown). Units as the source gives them.
    std::vector<float> residuals;

    // Where it came from, for `huecap info` and for writing back in the same style.
    std::string source_format;   // "c3d", "trc", "csv", "capture"
    std::string source_units;    // "mm", "m", "cm"
    std::string source_up_axis;  // "Y", "Z"

    int marker_count() const { return static_cast<int>(names.size()); }
    int frame_count() const {
        return names.empty() ? 0 : static_cast<int>(positions.size() / names.size());
    }
    double duration() const { return rate > 0 ? frame_count() / rate : 0.0; }

    Eigen::Vector3f& at(int frame, int marker) { return positions[index(frame, marker)]; }
    const Eigen::Vector3f& at(int frame, int marker) const {
        return positions[index(frame, marker)];
    }
    bool is_missing(int frame, int marker) const { return !at(frame, marker).allFinite(); }

    // Index of a marker by exact name, or -1.
    int find(const std::string& name) const;
    // Allocates frames x markers, all missing.
    void resize(int frames);
    int missing_count(int marker) const;

private:
    std::size_t index(int frame, int marker) const {
        return static_cast<std::size_t>(frame) * names.size() + static_cast<std::size_t>(marker);
    }
};

inline Eigen::Vector3f missing_position() {
    return Eigen::Vector3f::Constant(kMissing);
}

}  // namespace huecap
