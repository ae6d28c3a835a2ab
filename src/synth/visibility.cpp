#include "huecap/synth/visibility.hpp"

#include "huecap/error.hpp"

namespace huecap::synth {

void TakeVisibility::add_frame(const std::vector<render::MarkerVisibility>& left_view,
                               const std::vector<render::MarkerVisibility>& right_view) {
    if (left_view.size() != right_view.size() || (markers > 0 && static_cast<int>(left_view.size()) != markers))
        throw Error("visibility: " + std::to_string(left_view.size()) + " left and " + std::to_string(right_view.size()) +
                    " right markers in a frame of a take of " + std::to_string(markers));
    markers = static_cast<int>(left_view.size());
    for (const auto& v : left_view) left.push_back(v.fraction());
    for (const auto& v : right_view) right.push_back(v.fraction());
}

bool TakeVisibility::seen_by_both(int frame, int marker, double fraction) const {
    const std::size_t k = static_cast<std::size_t>(frame) * static_cast<std::size_t>(markers) + static_cast<std::size_t>(marker);
    return left[k] >= fraction && right[k] >= fraction;
}

double TakeVisibility::share_seen_by_both(double fraction) const {
    long seen = 0;
    for (std::size_t k = 0; k < left.size(); ++k) seen += left[k] >= fraction && right[k] >= fraction;
    return left.empty() ? 0.0 : static_cast<double>(seen) / static_cast<double>(left.size());
}

bool unlabelled_at(const MarkerSequence& captured, const MarkerSequence& truth, int frame, int marker) {
    if (frame >= captured.frame_count()) return false;
    for (int u = 0; u < captured.marker_count(); ++u) {
        const std::string& name = captured.names[static_cast<std::size_t>(u)];
        if (name.empty() || name[0] != '*' || captured.is_missing(frame, u)) continue;
        const double e = (captured.at(frame, u) - truth.at(frame, marker)).norm();
        bool nearest = e < 0.10;
        for (int o = 0; o < truth.marker_count() && nearest; ++o)
            nearest = o == marker || truth.is_missing(frame, o) || (captured.at(frame, u) - truth.at(frame, o)).norm() >= e;
        if (nearest) return true;
    }
    return false;
}

VisibleCount count_visible(const MarkerSequence& captured, const MarkerSequence& truth, const TakeVisibility& seen,
                           double fraction) {
    if (seen.markers != truth.marker_count() && seen.markers != 0)
        throw Error("visibility of " + std::to_string(seen.markers) + " markers for a truth of " +
                    std::to_string(truth.marker_count()));
    VisibleCount v;
    const int frames = std::min(truth.frame_count(), seen.frame_count());
    for (int m = 0; m < truth.marker_count(); ++m) {
        const int c = captured.find(truth.names[static_cast<std::size_t>(m)]);
        for (int f = 0; f < frames; ++f) {
            if (!seen.seen_by_both(f, m, fraction)) continue;
            ++v.visible;
            if (c >= 0 && f < captured.frame_count() && !captured.is_missing(f, c))
                ++v.found;
            else if (unlabelled_at(captured, truth, f, m))
                ++v.unlabelled;
        }
    }
    return v;
}

}  // namespace huecap::synth
