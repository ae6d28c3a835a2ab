#include "huecap/track/capture_session.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "huecap/error.hpp"

namespace huecap {

namespace {

constexpr double kPi = 3.14159265358979323846;

double size_of(const Blob& b, double z) { return std::sqrt(std::max(b.area, 0.0)) * z; }

// The same measure for a whole disc of radius `radius_px` at depth `z` (its area pi r^2), and
// back: the radius a marker of that size shows at that depth.
double disc_size(double radius_px, double z) { return radius_px * z * std::sqrt(kPi); }
double disc_radius(double size, double z) { return size / (std::sqrt(kPi) * z); }

// Every marker has the same physical size, so sqrt(area) * depth is about the same for all of
// them: the median over the links of single markers (0 with fewer than 5; merged blobs are
// more than one marker).
double typical_marker_size(const std::vector<Blob>& left, const std::vector<Blob>& right, const std::vector<StereoLink>& links) {
    std::vector<double> sizes;
    for (const StereoLink& l : links) {
        if (left[static_cast<std::size_t>(l.left)].merged || right[static_cast<std::size_t>(l.right)].merged) continue;
        const double z = l.point.rig.z();
        sizes.push_back(0.5 * (size_of(left[static_cast<std::size_t>(l.left)], z) + size_of(right[static_cast<std::size_t>(l.right)], z)));
    }
    if (sizes.size() < 5) return 0.0;
    std::nth_element(sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(sizes.size() / 2), sizes.end());
    return sizes[sizes.size() / 2];
}

// The other half of split blob i: the nearest split blob of its colour that overlaps it, not
// `gone`; blobs.size() when there is none.
std::size_t other_half(const std::vector<Blob>& blobs, std::size_t i, const std::vector<char>& gone) {
    std::size_t other = blobs.size();
    double nearest = 0.0;
    for (std::size_t j = 0; j < blobs.size(); ++j) {
        if (j == i || gone[j] || !blobs[j].split || blobs[j].colour_class != blobs[i].colour_class) continue;
        const double d = (blobs[j].centre - blobs[i].centre).norm();
        if (d < blobs[i].radius + blobs[j].radius && (other == blobs.size() || d < nearest)) {
            other = j;
            nearest = d;
        }
    }
    return other;
}

// Two merged markers that one view split and the other did not (its blob was too round, or its
// outline too soft, for the split): a half linked to the other view's unsplit blob while its
// partner stays unlinked, and that blob covering about as much as both halves. The two views see
// the pair from nearly the same place, so the blob is cut as the split view was: two halves at
// its centre plus each half's offset from the split pair's centroid. `links` index `split_view`
// on side `split_side`. Returns how many blobs of `whole_view` were cut.
int split_like_other_view(std::vector<Blob>& whole_view, const std::vector<Blob>& split_view, const std::vector<StereoLink>& links,
                          bool split_is_left, double min_area_share) {
    std::vector<char> linked(split_view.size(), 0), none(split_view.size(), 0), cut(whole_view.size(), 0);
    for (const StereoLink& l : links) linked[static_cast<std::size_t>(split_is_left ? l.left : l.right)] = 1;
    std::vector<Blob> added;
    for (const StereoLink& l : links) {
        const std::size_t i = static_cast<std::size_t>(split_is_left ? l.left : l.right);
        const std::size_t w = static_cast<std::size_t>(split_is_left ? l.right : l.left);
        const Blob& half = split_view[i];
        if (!half.split || whole_view[w].split || cut[w]) continue;
        const std::size_t k = other_half(split_view, i, none);
        if (k == split_view.size() || linked[k]) continue;
        const Blob& partner = split_view[k];
        const double pair_area = half.area + partner.area;
        Blob& whole = whole_view[w];
        if (whole.area < min_area_share * pair_area) continue;  // it sees one of the two
        const Eigen::Vector2d pair_centre = (half.area * half.centre + partner.area * partner.centre) / pair_area;
        const Eigen::Vector2d centre = whole.centre + whole.centroid_offset;
        const double scale = whole.area / pair_area;
        Blob second = whole;
        for (auto [piece, from] : {std::pair<Blob*, const Blob*>{&whole, &half}, std::pair<Blob*, const Blob*>{&second, &partner}}) {
            piece->centre = centre + (from->centre - pair_centre);
            piece->centroid_offset = Eigen::Vector2d::Zero();
            piece->area = from->area * scale;
            piece->radius = from->radius;
            piece->visible_fraction = from->visible_fraction;
            piece->split = true;
            piece->merged = false;
        }
        cut[w] = 1;
        added.push_back(second);
    }
    whole_view.insert(whole_view.end(), added.begin(), added.end());
    return static_cast<int>(added.size());
}

// Puts back together the two halves of a blob the detector split (merged_blob_split.hpp) when
// together they cover no more than `max_area_ratio` times one marker's area at their depth: a
// ball smeared by motion blur is a stadium, which two discs fit as well as two merged markers,
// but blur does not change how much of the image a marker covers. `depth` holds each blob's
// linked depth (NaN when unlinked). Returns how many blobs were put back together.
int rejoin_single_marker_splits(std::vector<Blob>& blobs, const std::vector<double>& depth, double typical_size,
                                double max_area_ratio) {
    const std::size_t n = blobs.size();
    std::vector<char> gone(n, 0);
    int rejoined = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!blobs[i].split || gone[i]) continue;
        const std::size_t other = other_half(blobs, i, gone);
        if (other == n) continue;
        const double z = std::isnan(depth[i]) ? depth[other]
                         : std::isnan(depth[other]) ? depth[i]
                                                    : 0.5 * (depth[i] + depth[other]);
        if (!(z > 0)) continue;
        const double area = blobs[i].area + blobs[other].area;
        const double ratio = std::pow(std::sqrt(area) * z / typical_size, 2);
        if (ratio > max_area_ratio) continue;
        Blob& one = blobs[i];
        const Blob& half = blobs[other];
        one.centre = (one.area * one.centre + half.area * half.centre) / area;
        one.centroid_offset = Eigen::Vector2d::Zero();
        one.area = area;
        one.radius = std::sqrt(area / kPi);
        one.visible_fraction = 1.0;
        one.confidence = std::min(one.confidence, half.confidence);
        one.split = false;
        gone[other] = 1;
        ++rejoined;
    }
    if (rejoined > 0) {
        std::size_t kept = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (!gone[i]) blobs[kept++] = blobs[i];
        blobs.resize(kept);
    }
    return rejoined;
}

// The front marker of a blob whose partial-disc circle (Blob::radius) is larger than the
// marker's `radius_px`, being round it and a sliver of a same-colour marker behind it: the
// marker's disc inside that circle, touching it on the side the visible centroid leans to. The
// visible centroid when the blob has no such circle or lean.
Eigen::Vector2d front_disc_centre(const Blob& b, double radius_px) {
    const double lean = b.centroid_offset.norm();
    if (!(lean > 0.1) || !(b.radius > radius_px)) return b.centre + b.centroid_offset;
    return b.centre + (b.radius - radius_px) / lean * b.centroid_offset;
}

// A ball the view sees whole: no partial-disc fit, round, and no larger than one marker at depth
// `z` (`max_size`, sqrt(area) x depth).
bool seen_whole(const Blob& o, double z, double max_size) {
    return o.visible_fraction >= 0.95 && o.roundness >= 0.9 && o.centroid_offset == Eigen::Vector2d::Zero() &&
           size_of(o, z) <= max_size;
}

// The front marker of blob `b`, a marker with a sliver of a same-colour one behind it, whose
// partial-disc circle (Blob::radius) is the circle round both, when the other view sees that
// marker whole with radius `radius_px` on image row `row` (in b's pixels): the disc of that
// radius inside b's circle and touching it, centred on that row (a rectified rig sees a point on
// one row in both views), on the side b's visible centroid leans to. The sliver pulls b's
// circle and centroid towards it; the row and the other view's radius leave one place for the
// disc. False when b's circle is not larger than the disc or b has no partial-disc circle.
bool front_disc_on_row(const Blob& b, double radius_px, double row, Eigen::Vector2d& out) {
    const double reach = b.radius - radius_px;
    if (!(reach > 0) || b.centroid_offset == Eigen::Vector2d::Zero()) return false;
    const double dy = row - b.centre.y();
    const double dx = std::sqrt(std::max(0.0, reach * reach - dy * dy));
    const Eigen::Vector2d right(b.centre.x() + dx, row), left(b.centre.x() - dx, row);
    out = (right - b.centre).dot(b.centroid_offset) >= (left - b.centre).dot(b.centroid_offset) ? right : left;
    return true;
}

// Row `row_of` of side `from` in side `to`'s raw pixels about `near`: rectified rows agree
// (the parallel model's raw rows are rectified).
double matching_row(const StereoRig& rig, StereoSide from, const Eigen::Vector2d& row_of, StereoSide to, const Eigen::Vector2d& near) {
    return rig.rectify(from, row_of).y() - (rig.rectify(to, near).y() - near.y());
}

// A link's left blob `a` and right blob `b`, one of which sees the marker whole, the other (the
// left one when `sliver_in_left`) it with a sliver behind it: that view's front disc
// (front_disc_on_row) on the whole view's row, replacing `at_a` or `at_b`. False when the
// blob's circle is not larger than the whole disc.
bool place_front_disc(const StereoRig& rig, const Blob& a, const Blob& b, bool sliver_in_left, Eigen::Vector2d& at_a,
                      Eigen::Vector2d& at_b) {
    if (sliver_in_left)
        return front_disc_on_row(a, b.radius, matching_row(rig, StereoSide::right, b.centre, StereoSide::left, a.centre), at_a);
    return front_disc_on_row(b, a.radius, matching_row(rig, StereoSide::left, a.centre, StereoSide::right, b.centre), at_b);
}

// Each blob's linked depth (NaN when unlinked), for one side.
std::vector<double> linked_depths(std::size_t blobs, const std::vector<StereoLink>& links, bool left_side) {
    std::vector<double> depth(blobs, std::numeric_limits<double>::quiet_NaN());
    for (const StereoLink& l : links) depth[static_cast<std::size_t>(left_side ? l.left : l.right)] = l.point.rig.z();
    return depth;
}

// The point two image positions triangulate to, when they do (positive disparity) within the
// link's row tolerance and in front of the rig: a link re-placed at other image positions
// (visible centroids, a front disc) keeps its own point otherwise.
bool triangulate_within(const StereoRig& rig, const Eigen::Vector2d& left, const Eigen::Vector2d& right,
                        double row_tolerance_px, StereoPoint& out) {
    try {
        const StereoPoint p = triangulate(rig, left, right);
        if (!(std::abs(p.row_mismatch_px) <= row_tolerance_px) || !(p.rig.z() > 0)) return false;
        out = p;
        return true;
    } catch (const Error&) {
        return false;  // no positive disparity there
    }
}

// Both views see a marker with a sliver of a same-colour one behind it, each blob's circle round
// both: the two front discs (the marker's radius at the point's depth `z`, from the frame's typical
// size) each where its view's visible centroid leans (front_disc_centre), then both moved onto
// the mean of their rows (front_disc_on_row); the depth they give sets the radius again, three
// rounds. False when they do not triangulate (at_a, at_b then unchanged).
bool front_discs_on_one_row(const StereoRig& rig, const Blob& a, const Blob& b, double typical_size, double z,
                            double row_tolerance_px, Eigen::Vector2d& at_a, Eigen::Vector2d& at_b) {
    const double shift_a = rig.rectify(StereoSide::left, a.centre).y() - a.centre.y();
    const double shift_b = rig.rectify(StereoSide::right, b.centre).y() - b.centre.y();
    Eigen::Vector2d placed_a = at_a, placed_b = at_b;
    for (int round = 0; round < 3; ++round) {
        const double radius = disc_radius(typical_size, z);
        Eigen::Vector2d pa = front_disc_centre(a, radius), pb = front_disc_centre(b, radius);
        const double row = 0.5 * (pa.y() + shift_a + pb.y() + shift_b);
        front_disc_on_row(a, radius, row - shift_a, pa);
        front_disc_on_row(b, radius, row - shift_b, pb);
        StereoPoint p;
        if (!triangulate_within(rig, pa, pb, row_tolerance_px, p)) return false;
        placed_a = pa;
        placed_b = pb;
        z = p.rig.z();
    }
    at_a = placed_a;
    at_b = placed_b;
    return true;
}

bool any_split(const std::vector<Blob>& blobs) {
    return std::any_of(blobs.begin(), blobs.end(), [](const Blob& b) { return b.split; });
}

}  // namespace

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

const TrackedFrame& CaptureSession::add_frame(const std::vector<Blob>& left_blobs, const std::vector<Blob>& right_blobs) {
    links_ = link_blobs(rig_, left_blobs, right_blobs, options_.link);
    // A blob much larger than the typical marker size is two markers merged (or a marker and a
    // patch of its colour), one much smaller is mostly hidden: either way its centre is off,
    // and at the paper's 0.14 m per pixel of disparity that is a large depth error.
    double typical_size = typical_marker_size(left_blobs, right_blobs, links_);
    // Split blobs that were one marker are put back together, a merged pair that only one view
    // split is cut in the other view too; after either the frame is linked again.
    const bool rejoin = options_.max_rejoined_area_ratio > 0, cut_like_other = options_.min_other_view_area_share > 0;
    const bool fix_splits = (rejoin || cut_like_other) && typical_size > 0 && (any_split(left_blobs) || any_split(right_blobs));
    std::vector<Blob> left_fixed, right_fixed;
    if (fix_splits) {
        left_fixed = left_blobs;
        right_fixed = right_blobs;
    }
    if (fix_splits && rejoin) {
        const int rejoined =
            rejoin_single_marker_splits(left_fixed, linked_depths(left_blobs.size(), links_, true), typical_size,
                                        options_.max_rejoined_area_ratio) +
            rejoin_single_marker_splits(right_fixed, linked_depths(right_blobs.size(), links_, false), typical_size,
                                        options_.max_rejoined_area_ratio);
        stats_.rejoined += rejoined;
        if (rejoined > 0) {
            links_ = link_blobs(rig_, left_fixed, right_fixed, options_.link);
            typical_size = typical_marker_size(left_fixed, right_fixed, links_);
        }
    }
    if (fix_splits && cut_like_other) {
        const int cut = split_like_other_view(right_fixed, left_fixed, links_, true, options_.min_other_view_area_share) +
                        split_like_other_view(left_fixed, right_fixed, links_, false, options_.min_other_view_area_share);
        stats_.split_from_other_view += cut;
        if (cut > 0) {
            links_ = link_blobs(rig_, left_fixed, right_fixed, options_.link);
            typical_size = typical_marker_size(left_fixed, right_fixed, links_);
        }
    }
    const std::vector<Blob>& left = fix_splits ? left_fixed : left_blobs;
    const std::vector<Blob>& right = fix_splits ? right_fixed : right_blobs;
    std::vector<FramePoint> points, dropped;
    points.reserve(links_.size());
    fates_.assign(links_.size(), LinkFate::kept);
    for (std::size_t li = 0; li < links_.size(); ++li) {
        StereoLink& l = links_[li];
        const Blob& a = left[static_cast<std::size_t>(l.left)];
        const Blob& b = right[static_cast<std::size_t>(l.right)];
        // The two views of one marker have about the same area; a blob merged with another
        // or half hidden in one view does not.
        const double area_agreement =
            a.area > 0 && b.area > 0 ? std::min(a.area, b.area) / std::max(a.area, b.area) : 1.0;
        // Both views see one ball at one depth, so the same radius; a partly hidden marker whose
        // disc was recovered wrongly in one view (too little of its outline showed) does not.
        const bool radii_disagree = options_.max_radius_mismatch > 0 && a.radius > 0 && b.radius > 0 &&
                                    std::abs(a.radius - b.radius) > options_.max_radius_mismatch * std::max(a.radius, b.radius);
        // One view sees the marker whole and the other it with a sliver of a same-colour marker
        // behind it (an elbow behind the other, side-on): that blob's circle and centroid lean to
        // the sliver, its area is larger than the whole disc's (a ball only blurred or shaded at
        // its rim is not), and the front marker is placed on the whole view's row instead
        // (front_disc_on_row).
        const double z_linked = l.point.rig.z(), max_size = options_.max_size_ratio * typical_size;
        const bool a_whole = typical_size > 0 && seen_whole(a, z_linked, max_size);
        const bool b_whole = typical_size > 0 && seen_whole(b, z_linked, max_size);
        const auto with_sliver = [&](const Blob& o, const Blob& whole) {
            return o.centroid_offset != Eigen::Vector2d::Zero() && o.radius > (1 + options_.max_radius_mismatch) * whole.radius &&
                   o.area >= options_.min_sliver_area_ratio * whole.area;
        };
        const bool sliver_in_left = options_.min_sliver_area_ratio > 0 && b_whole && !a_whole && with_sliver(a, b);
        const bool sliver_in_right = options_.min_sliver_area_ratio > 0 && a_whole && !b_whole && with_sliver(b, a);
        bool front_placed = false;
        if (sliver_in_left || sliver_in_right) {
            Eigen::Vector2d at_a = a.centre, at_b = b.centre;
            front_placed = place_front_disc(rig_, a, b, sliver_in_left, at_a, at_b) &&
                           triangulate_within(rig_, at_a, at_b, options_.link.row_tolerance_px, l.point);
        }
        // Views that see as much of the ball as each other see the same part of it (the cameras
        // are a baseline apart, metres away): their visible centroids carry the same bias, which
        // cancels in the disparity, where a disc recovered from a soft, blurred outline in one
        // view only would not. That holds for a ball nearly whole in both views (its rim lost to
        // shading or blur) and rescues a link whose discs disagree; a ball half hidden by a limb
        // near it is seen with parallax, and two sharp disc fits are closer there.
        const bool same_part =
            !front_placed && area_agreement >= options_.same_part_min_area_ratio &&
            (a.centroid_offset != Eigen::Vector2d::Zero() || b.centroid_offset != Eigen::Vector2d::Zero()) &&
            (radii_disagree || std::min(a.visible_fraction, b.visible_fraction) >= options_.same_part_min_visible_fraction);
        if (same_part)
            triangulate_within(rig_, a.centre + a.centroid_offset, b.centre + b.centroid_offset, options_.link.row_tolerance_px,
                               l.point);
        double size_ratio = 1.0;  // FramePoint::size_ratio
        if (typical_size > 0) {
            const double z = l.point.rig.z();
            // A front marker placed beside a sliver is one marker's size in the view that sees it whole.
            const Blob& whole = sliver_in_left ? b : a;
            const double big = front_placed ? size_of(whole, z) / typical_size : std::max(size_of(a, z), size_of(b, z)) / typical_size;
            const double small = front_placed ? size_of(whole, z) / typical_size : std::min(size_of(a, z), size_of(b, z)) / typical_size;
            size_ratio = big;
            if (options_.max_size_ratio > 0 && big > options_.max_size_ratio)
                fates_[li] = LinkFate::too_large;
            else if (small < options_.min_size_ratio)
                fates_[li] = LinkFate::too_small;
        }
        // A blob the detector found merged (Blob::merged) is more than one marker, whatever its size.
        if (a.merged || b.merged) fates_[li] = LinkFate::too_large;
        if (fates_[li] == LinkFate::kept && !same_part && !front_placed && radii_disagree) fates_[li] = LinkFate::radii_disagree;
        // Merged: too large, or dropped by the radius test where one view's disc is larger than
        // one marker (a marker with a sliver of a same-colour one behind it in that view only:
        // the circle the partial-disc fit puts round both).
        const bool merged =
            fates_[li] == LinkFate::too_large ||
            (fates_[li] == LinkFate::radii_disagree && typical_size > 0 &&
             disc_size(std::max(a.radius, b.radius), l.point.rig.z()) > options_.max_size_ratio * typical_size);
        const bool kept = fates_[li] == LinkFate::kept;
        if (!kept) ++stats_.rejected_size;
        // A dropped link is a point only when it is kept as merged.
        if (!kept && !(options_.keep_dropped_as_unlabelled && merged)) continue;
        FramePoint p;
        p.size_ratio = size_ratio;
        p.position = l.point.world;
        p.colour_class = l.colour_class;
        p.depth_resolution_m = l.point.depth_resolution_m;
        p.confidence = std::clamp(std::min(a.confidence, b.confidence), 0.0, 1.0) * area_agreement *
                       (a.clipped || b.clipped ? 0.5 : 1.0);
        if (!(p.confidence > 0)) p.confidence = 0.01;
        if (merged && !same_part) {
            // Kept as a merged point: where one view sees a whole disc, at the other's front marker
            // (place_front_disc), since there a sliver in one view only moves the disparity by all
            // of its pull; where both see a sliver, different ones (their areas disagree), at both
            // front discs on one row (front_discs_on_one_row); else at the blobs' visible
            // centroids, which a sliver seen alike in both views moves alike.
            Eigen::Vector2d at_a = a.centre + a.centroid_offset, at_b = b.centre + b.centroid_offset;
            if (a_whole != b_whole)
                place_front_disc(rig_, a, b, b_whole, at_a, at_b);
            else if (typical_size > 0 && !a_whole && area_agreement < options_.same_part_min_area_ratio)
                front_discs_on_one_row(rig_, a, b, typical_size, l.point.rig.z(), options_.link.row_tolerance_px, at_a, at_b);
            StereoPoint kept_at;
            if (triangulate_within(rig_, at_a, at_b, options_.link.row_tolerance_px, kept_at)) p.position = kept_at.world;
        }
        if (!kept) {
            dropped.push_back(p);
            continue;
        }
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
    dropped_.add_frame(dropped);
    stats_.unlabelled += static_cast<long>(left_over.size() + dropped.size());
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
    if (with_unlabelled) {
        unlabelled_.append_to(out);
        dropped_.append_to(out);
    }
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
