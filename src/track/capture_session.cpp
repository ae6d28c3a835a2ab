#include "huecap/track/capture_session.hpp"

#include <algorithm>
#include <cmath>

namespace huecap {

CaptureSession::CaptureSession(StereoRig rig, TrackerModel model, CaptureOptions options)
    : rig_(std::move(rig)), options_(options), tracker_(std::move(model), options.tracker) {
    const TrackerModel& m = tracker_.model();
    for (const TrackerMarker& marker : m.markers) sequence_.names.push_back(marker.name);
    sequence_.rate = options_.tracker.rate;
    sequence_.first_frame = 1;
    sequence_.source_format = "capture";
    sequence_.source_units = "m";
    sequence_.source_up_axis = "Y";
    stats_.missing.assign(m.markers.size(), 0);
    stats_.gaps.assign(m.markers.size(), 0);
    stats_.longest_gap.assign(m.markers.size(), 0);
    stats_.repaired.assign(m.markers.size(), 0);
    missing_run_.assign(m.markers.size(), 0);
}

const TrackedFrame& CaptureSession::add_frame(const std::vector<Blob>& left, const std::vector<Blob>& right) {
    links_ = link_blobs(rig_, left, right, options_.link);
    // Every marker has the same physical size, so sqrt(area) * depth is about the same for
    // all of them. A blob much larger than that is two markers merged (or a marker and a
    // patch of its colour), one much smaller is mostly hidden: either way its centre is off,
    // and at the paper's 0.14 m per pixel of disparity that is a large depth error.
    std::vector<double> sizes;
    auto size_of = [](const Blob& b, double z) { return std::sqrt(std::max(b.area, 0.0)) * z; };
    for (const StereoLink& l : links_) {
        const double z = l.point.rig.z();
        sizes.push_back(0.5 * (size_of(left[static_cast<std::size_t>(l.left)], z) +
                               size_of(right[static_cast<std::size_t>(l.right)], z)));
    }
    double typical_size = 0.0;
    if (sizes.size() >= 5) {
        std::vector<double> sorted = sizes;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
        typical_size = sorted[sorted.size() / 2];
    }
    std::vector<FramePoint> points;
    points.reserve(links_.size());
    for (StereoLink& l : links_) {
        const Blob& a = left[static_cast<std::size_t>(l.left)];
        const Blob& b = right[static_cast<std::size_t>(l.right)];
        // The two views of one marker have about the same area; a blob merged with another
        // or half hidden in one view does not.
        const double area_agreement =
            a.area > 0 && b.area > 0 ? std::min(a.area, b.area) / std::max(a.area, b.area) : 1.0;
        // Views that see as much of the ball as each other see the same part of it (the cameras
        // are a baseline apart, metres away): their visible centroids carry the same bias, which
        // cancels in the disparity, where a disc recovered from a soft, blurred outline in one
        // view only would not. Measured the same way, their radii agree, so the radius test
        // below is for the views that do not see the same part.
        const bool same_part = area_agreement >= options_.same_part_min_area_ratio &&
                               (a.centroid_offset != Eigen::Vector2d::Zero() || b.centroid_offset != Eigen::Vector2d::Zero());
        if (same_part) {
            const StereoPoint by_centroids = triangulate(rig_, a.centre + a.centroid_offset, b.centre + b.centroid_offset);
            if (std::abs(by_centroids.row_mismatch_px) <= options_.link.row_tolerance_px && by_centroids.rig.z() > 0)
                l.point = by_centroids;
        }
        if (typical_size > 0) {
            const double z = l.point.rig.z();
            const double big = std::max(size_of(a, z), size_of(b, z)) / typical_size;
            const double small = std::min(size_of(a, z), size_of(b, z)) / typical_size;
            if ((options_.max_size_ratio > 0 && big > options_.max_size_ratio) || small < options_.min_size_ratio) {
                ++stats_.rejected_size;
                continue;
            }
        }
        // Both views see one ball at one depth, so the same radius; a partly hidden marker whose
        // disc was recovered wrongly in one view (too little of its outline showed) does not.
        if (!same_part && options_.max_radius_mismatch > 0 && a.radius > 0 && b.radius > 0 &&
            std::abs(a.radius - b.radius) > options_.max_radius_mismatch * std::max(a.radius, b.radius)) {
            ++stats_.rejected_size;
            continue;
        }
        FramePoint p;
        p.position = l.point.world;
        p.colour_class = l.colour_class;
        p.depth_resolution_m = l.point.depth_resolution_m;
        p.confidence = std::clamp(std::min(a.confidence, b.confidence), 0.0, 1.0) * area_agreement *
                       (a.clipped || b.clipped ? 0.5 : 1.0);
        if (!(p.confidence > 0)) p.confidence = 0.01;
        points.push_back(p);
        stats_.abs_row_mismatch_px += std::abs(l.point.row_mismatch_px);
        stats_.depth_resolution_m += l.point.depth_resolution_m;
    }
    frame_ = tracker_.track(points);
    append_frame(sequence_, frame_);
    std::vector<char> taken(points.size(), 0);
    for (int p : frame_.point_of_marker)
        if (p >= 0) taken[static_cast<std::size_t>(p)] = 1;
    std::vector<FramePoint> left_over;
    for (std::size_t p = 0; p < points.size(); ++p)
        if (!taken[p]) left_over.push_back(points[p]);
    unlabelled_.add_frame(left_over);
    stats_.unlabelled += static_cast<long>(left_over.size());
    ++stats_.frames;
    stats_.left_blobs += static_cast<long>(left.size());
    stats_.right_blobs += static_cast<long>(right.size());
    stats_.points += static_cast<long>(points.size());
    for (std::size_t m = 0; m < frame_.point_of_marker.size(); ++m) {
        const bool missing = frame_.point_of_marker[m] < 0;
        if (missing) {
            ++stats_.missing[m];
            if (missing_run_[m] == 0) ++stats_.gaps[m];
            stats_.longest_gap[m] = std::max(stats_.longest_gap[m], ++missing_run_[m]);
        } else {
            ++stats_.labelled;
            missing_run_[m] = 0;
        }
        if (frame_.repaired[m]) ++stats_.repaired[m];
    }
    return frame_;
}

MarkerSequence CaptureSession::result(const std::vector<std::string>& drop_if_never_seen, bool with_unlabelled) const {
    MarkerSequence out = labelled_result(drop_if_never_seen);
    if (with_unlabelled) unlabelled_.append_to(out);
    return out;
}

MarkerSequence CaptureSession::labelled_result(const std::vector<std::string>& drop_if_never_seen) const {
    std::vector<int> keep;
    for (int m = 0; m < sequence_.marker_count(); ++m) {
        const bool droppable = std::find(drop_if_never_seen.begin(), drop_if_never_seen.end(),
                                         sequence_.names[static_cast<std::size_t>(m)]) != drop_if_never_seen.end();
        if (!(droppable && stats_.missing[static_cast<std::size_t>(m)] == stats_.frames)) keep.push_back(m);
    }
    if (keep.size() == sequence_.names.size()) return sequence_;
    MarkerSequence out = sequence_;
    out.names.clear();
    for (int m : keep) out.names.push_back(sequence_.names[static_cast<std::size_t>(m)]);
    out.positions.clear();
    out.residuals.clear();
    for (int f = 0; f < sequence_.frame_count(); ++f)
        for (int m : keep) {
            out.positions.push_back(sequence_.at(f, m));
            out.residuals.push_back(sequence_.residuals[static_cast<std::size_t>(f * sequence_.marker_count() + m)]);
        }
    return out;
}

}  // namespace huecap
