#include "huecap/synth/visibility.hpp"

#include "huecap/error.hpp"
#include "huecap/solve/marker_set.hpp"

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

double ball_share_in_image(const render::Camera& camera, const Eigen::Vector3d& centre, double radius) {
    const double z = camera.depth(centre);
    if (!(z > 0)) return 0.0;
    const Eigen::Vector2d c = camera.project(centre);
    const double r = camera.fx * radius / z;
    // Pixel (0, 0)'s centre is at (0, 0): the image spans -0.5 .. width - 0.5.
    const double x0 = -0.5, y0 = -0.5, x1 = camera.width - 0.5, y1 = camera.height - 0.5;
    if (c.x() - r >= x0 && c.x() + r <= x1 && c.y() - r >= y0 && c.y() + r <= y1) return 1.0;
    constexpr int n = 64;  // a grid over the disc's square
    long in_disc = 0, in_image = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double dx = (2.0 * (i + 0.5) / n - 1.0) * r, dy = (2.0 * (j + 0.5) / n - 1.0) * r;
            if (dx * dx + dy * dy > r * r) continue;
            ++in_disc;
            const double x = c.x() + dx, y = c.y() + dy;
            in_image += x >= x0 && x < x1 && y >= y0 && y < y1;
        }
    return in_disc > 0 ? static_cast<double>(in_image) / static_cast<double>(in_disc) : 0.0;
}

void count_outside_image_as_hidden(render::MarkerVisibility& v, double share_in_image) {
    if (share_in_image >= 1.0) return;
    v.total_pixels = share_in_image > 0 ? v.total_pixels / share_in_image : 0.0;
    if (share_in_image <= 0) v.visible_pixels = 0.0;
}

bool nearer_another_marker(const MarkerSequence& truth, int frame, int own, const Eigen::Vector3f& at) {
    const double e = (at - truth.at(frame, own)).cast<double>().norm();
    for (int o = 0; o < truth.marker_count(); ++o)
        if (o != own && !truth.is_missing(frame, o) && (at - truth.at(frame, o)).cast<double>().norm() < e) return true;
    return false;
}

bool unlabelled_at(const MarkerSequence& captured, const MarkerSequence& truth, int frame, int marker) {
    if (frame >= captured.frame_count()) return false;
    for (int u = 0; u < captured.marker_count(); ++u) {
        if (!is_unlabelled(captured.names[static_cast<std::size_t>(u)]) || captured.is_missing(frame, u)) continue;
        const Eigen::Vector3f at = captured.at(frame, u);
        if ((at - truth.at(frame, marker)).cast<double>().norm() < 0.10 && !nearer_another_marker(truth, frame, marker, at))
            return true;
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
