#pragma once
// One take through the stereo front end, frame by frame: left and right blobs -> link table ->
// triangulated points -> labelled markers, with the figures a user needs to judge the take.
// Image reading and detection stay outside (the capture layer, capture/stereo_capture.hpp,
// does them), so this runs on blobs from any detector or from a test.
#include <vector>

#include "huecap/detect/blob.hpp"
#include "huecap/marker_sequence.hpp"
#include "huecap/stereo/link.hpp"
#include "huecap/stereo/rig.hpp"
#include "huecap/track/marker_tracker.hpp"
#include "huecap/track/unlabelled_points.hpp"

namespace huecap {

struct CaptureOptions {
    LinkOptions link;
    TrackerOptions tracker;  // tracker.rate is the take's frame rate
    // A link is dropped when either blob's sqrt(area) x depth is above max or below min times
    // the frame's median (with at least 5 links): merged or mostly hidden markers, whose
    // centres are off. 0 turns either test off. The defaults keep all but about 1% of
    // good matches on synthetic takes and drop most merged or half-hidden ones.
    double max_size_ratio = 1.15;
    double min_size_ratio = 0.7;
    // A link is dropped when its blobs' radii (of the whole disc, see Blob) differ by more than
    // this fraction of the larger: one view's partial disc was recovered wrongly. 0 turns it off.
    // Links triangulated from the visible centroids (below) are not radius-tested.
    double max_radius_mismatch = 0.07;
    // A link whose blobs' visible areas agree within this ratio (smaller over larger) is taken
    // as both views seeing the same part of the ball: it is triangulated from the two visible
    // centroids (Blob::centroid_offset), not from a disc one view recovered alone. Above 1 turns
    // it off. It applies to links whose discs disagree (max_radius_mismatch) and to balls at
    // least this share visible in both views; for balls more hidden, by a limb near them and so
    // with parallax between the views, the two discs are closer (huecap demo's walk: knee 2.36
    // -> 1.85 deg; the Cycles walk: 0.20 -> 0.33 of the eq. 11 step).
    double same_part_min_area_ratio = 0.9;
    double same_part_min_visible_fraction = 0.95;
    // A link whose one view sees its ball whole and whose other view's blob is larger than that
    // (at least this times its area) with a partial-disc circle larger than its radius is a
    // marker with a sliver of a same-colour marker behind it in that view (an elbow behind the
    // other, side-on): the front marker is placed on the whole view's row, inside that circle,
    // and kept as one marker (capture_session.cpp, front_disc_on_row). 0 turns it off. Above
    // 1 / same_part_min_area_ratio, so views whose areas agree that well keep the same-part rule:
    // at 1.05 the Cycles footage's blurred, shaded balls passed as slivers (FootageTakes, limb
    // suit at 10 fps: 1.0 -> 2.9% mislabelled).
    double min_sliver_area_ratio = 1.12;
    // The two halves of a blob the detector split (Blob::split) are put back into one blob when
    // together they cover at most this times one marker's area (the frame's typical size) at
    // their depth: one marker smeared by motion blur, not two merged (whose union covers 1.28
    // or more at the separations the split accepts). 0 turns it off.
    double max_rejoined_area_ratio = 1.2;
    // A blob linked to one half of a split pair in the other view, whose other half found no
    // partner, is cut the same way when it covers at least this share of the pair's area (two
    // merged markers whose split failed in this view). 0 turns it off.
    double min_other_view_area_share = 0.75;
    // A merged link, dropped by the size test as too large (two same-colour markers merged, or
    // one with a sliver of another behind it) or by the radius test with one view's disc larger
    // than one marker (such a sliver in that view only), is still a point the cameras saw: it is
    // written as an unlabelled point (UnlabelledPoints, trajectories of their own), never
    // labelled, at the blobs' visible centroids, or at the front marker's disc where the other
    // view sees a whole one (capture_session.cpp). False drops it. Links dropped as mostly
    // hidden stay dropped: their centres are off by up to half a radius, tens of centimetres in
    // depth, and the solve takes unlabelled runs into gaps (huecap demo's walk: knee 1.85 ->
    // 6.8 deg when they were kept).
    bool keep_dropped_as_unlabelled = true;
};

struct CaptureStats {
    int frames = 0;
    long left_blobs = 0, right_blobs = 0;  // summed over frames
    long points = 0;                       // triangulated links, summed
    long rejected_size = 0;                // links dropped by the size or radius test, summed
    long rejoined = 0;                     // split blobs put back together (one marker), summed
    long split_from_other_view = 0;        // blobs cut as the other view split them, summed
    long labelled = 0;                     // labelled marker samples, summed
    double abs_row_mismatch_px = 0.0;      // summed over links
    double depth_resolution_m = 0.0;       // eq. 11, summed over links
    std::vector<int> missing;  // per marker: frames without a sample
    std::vector<int> gaps;     // per marker: runs of missing frames (leading and trailing included)
    std::vector<int> longest_gap;  // per marker: frames in its longest run of missing frames
    std::vector<int> repaired;     // per marker: frames whose label the body check changed
    long unlabelled = 0;           // points written as unlabelled (no marker took them, or merged and kept:
                                   // keep_dropped_as_unlabelled), summed

    double mean_row_mismatch_px() const { return points > 0 ? abs_row_mismatch_px / points : 0.0; }
    double mean_depth_resolution_m() const { return points > 0 ? depth_resolution_m / points : 0.0; }
    double markers_per_frame() const { return frames > 0 ? static_cast<double>(labelled) / frames : 0.0; }
};

// What became of one link of a frame: handed to the tracker, or dropped and by which test.
enum class LinkFate { kept, too_large, too_small, radii_disagree };

class CaptureSession {
public:
    // Throws Error when the model is invalid.
    CaptureSession(StereoRig rig, TrackerModel model, CaptureOptions options = {});

    // Links, triangulates and labels one stereo frame. A point's confidence is the lower of
    // its two blobs', times the ratio of their areas (smaller over larger), halved when a blob
    // touches the image border.
    const TrackedFrame& add_frame(const std::vector<Blob>& left, const std::vector<Blob>& right);

    const std::vector<StereoLink>& last_links() const { return links_; }
    // Per link of last_links(), in its order: kept (a point handed to the tracker; the kept
    // links in order are the tracker's points) or dropped by the size or radius test.
    const std::vector<LinkFate>& last_fates() const { return fates_; }
    const TrackedFrame& last_frame() const { return frame_; }
    const CaptureStats& stats() const { return stats_; }
    const TrackerModel& model() const { return tracker_.model(); }
    const MarkerSequence& sequence() const { return sequence_; }
    // The take so far; markers in `drop_if_never_seen` (by name) that never got a sample are
    // left out (optional markers the actor did not wear). With `with_unlabelled`, the points no
    // marker took follow as unlabelled trajectories *1, *2, ... (see UnlabelledPoints).
    MarkerSequence result(const std::vector<std::string>& drop_if_never_seen = {}, bool with_unlabelled = true) const;
    const UnlabelledPoints& unlabelled() const { return unlabelled_; }

private:
    MarkerSequence labelled_result(const std::vector<std::string>& drop_if_never_seen) const;

    StereoRig rig_;
    CaptureOptions options_;
    MarkerTracker tracker_;
    MarkerSequence sequence_;
    CaptureStats stats_;
    std::vector<StereoLink> links_;
    std::vector<LinkFate> fates_;
    TrackedFrame frame_;
    std::vector<int> missing_run_;  // per marker: frames missing since last seen
    UnlabelledPoints unlabelled_;
    UnlabelledPoints dropped_;  // merged links, kept apart (keep_dropped_as_unlabelled)
};

}  // namespace huecap
