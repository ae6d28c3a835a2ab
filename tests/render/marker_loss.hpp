#pragma once
// Where the front end lost each truth marker of a synthetic take, frame by frame: not detected
// in a view, merged with another same-colour marker into one blob, linked but dropped by the
// size or radius test, not linked within 10 cm, handed to the tracker and labelled as another
// marker, or left unlabelled. The label matrix (HUECAP_LABEL_DETAIL) tallies it for the samples
// both cameras saw that were not found.
#include <array>
#include <string>
#include <vector>

#include "huecap/capture/stereo_capture.hpp"
#include "huecap/marker_sequence.hpp"
#include "huecap/stereo/rig.hpp"
#include "huecap/synth/visibility.hpp"

namespace huecap::test {

enum class LossStage {
    none,             // labelled under its own name, or kept as an unlabelled point
    not_in_left,      // no blob of its colour at its projection
    not_in_right,
    merged_left,      // its nearest blob is also another same-colour marker's
    merged_right,
    too_large,        // linked (within 10 cm) but dropped by the size test as merged
    too_small,        // ... as mostly hidden
    radii_disagree,   // ... by the radius test
    not_linked,       // blobs in both views, but no link of its colour within 10 cm
    far_off,          // the nearest link within 30 cm but more than 10 cm off (kept or dropped)
    other_label,      // kept within 10 cm, and the tracker gave the point another marker's name
    unlabelled,       // kept within 10 cm and no marker took it
    count
};

inline const char* loss_stage_name(LossStage s) {
    static const char* names[] = {"found",   "no blob L",  "no blob R", "merged L",  "merged R", "size: large",
                                  "size: small", "radii",  "not linked", "link >10cm", "other label", "unlabelled"};
    return names[static_cast<int>(s)];
}

class MarkerLoss {
public:
    MarkerLoss(const MarkerSequence& truth, const StereoRig& rig, const TrackerModel& model) : truth_(truth), rig_(rig) {
        for (const std::string& name : truth.names) {
            int c = -1;
            for (const TrackerMarker& m : model.markers)
                if (m.name == name) c = m.colour_class;
            colour_.push_back(c);
        }
    }

    // The stage of every truth marker in `frame`, from the capture's last frame and how much of
    // each marker each view saw (`seen` holds `frame`).
    void add_frame(int frame, const StereoCapture& capture, const synth::TakeVisibility& seen) {
        const int n = truth_.marker_count();
        std::vector<StereoProjection> proj(static_cast<std::size_t>(n));
        for (int m = 0; m < n; ++m) proj[static_cast<std::size_t>(m)] = project(rig_, truth_.at(frame, m).cast<double>());
        const std::vector<int> left = nearest_blobs(proj, capture.left_blobs(), seen, frame, true);
        const std::vector<int> right = nearest_blobs(proj, capture.right_blobs(), seen, frame, false);
        const std::vector<StereoLink>& links = capture.last_links();
        const std::vector<LinkFate>& fates = capture.last_fates();
        std::vector<int> kept_index(links.size(), -1);
        for (std::size_t l = 0, k = 0; l < links.size(); ++l)
            if (fates[l] == LinkFate::kept) kept_index[l] = static_cast<int>(k++);
        const TrackedFrame& tracked = capture.last_frame();
        std::vector<LossStage> out(static_cast<std::size_t>(n), LossStage::none);
        std::vector<std::string> notes(static_cast<std::size_t>(n));
        for (int m = 0; m < n; ++m) {
            const auto um = static_cast<std::size_t>(m);
            const Eigen::Vector3d at = truth_.at(frame, m).cast<double>();
            const int own = marker_index(capture.model(), truth_.names[um]);
            if (own >= 0 && tracked.point_of_marker[static_cast<std::size_t>(own)] >= 0) continue;
            std::size_t best = links.size();
            double nearest = 0.30;
            for (std::size_t l = 0; l < links.size(); ++l) {
                if (links[l].colour_class != colour_[um]) continue;
                const double d = (links[l].point.world - at).norm();
                if (d < nearest) {
                    nearest = d;
                    best = l;
                }
            }
            LossStage s = LossStage::not_linked;
            // (Markers both views see a tenth of have their blob looked for; others are "no blob".)
            if (left[um] < 0) s = LossStage::not_in_left;
            else if (right[um] < 0) s = LossStage::not_in_right;
            else if (shared(left, m)) s = LossStage::merged_left;
            else if (shared(right, m)) s = LossStage::merged_right;
            if (best < links.size()) {
                if (nearest > 0.10) {
                    if (s == LossStage::not_linked) s = LossStage::far_off;
                } else if (fates[best] == LinkFate::too_large) s = LossStage::too_large;
                else if (fates[best] == LinkFate::too_small) s = LossStage::too_small;
                else if (fates[best] == LinkFate::radii_disagree) s = LossStage::radii_disagree;
                else {
                    s = LossStage::unlabelled;
                    for (int p : tracked.point_of_marker)
                        if (p == kept_index[best]) s = LossStage::other_label;
                }
            }
            out[um] = s;
            std::string& note = notes[um];
            const auto partner = [&](const std::vector<int>& blob_of) {
                for (int o = 0; o < n; ++o)
                    if (o != m && blob_of[static_cast<std::size_t>(o)] == blob_of[um]) return truth_.names[static_cast<std::size_t>(o)];
                return std::string();
            };
            char px[64];
            const Eigen::Vector2d p = s == LossStage::not_in_right ? proj[um].right : proj[um].left;
            std::snprintf(px, sizeof px, "(%.0f,%.0f)", p.x(), p.y());
            if (s == LossStage::merged_left) note = "+" + partner(left);
            else if (s == LossStage::merged_right) note = "+" + partner(right);
            else if (s == LossStage::not_in_left || s == LossStage::not_in_right) note = px;
        }
        stages_.push_back(std::move(out));
        notes_.push_back(std::move(notes));
    }

    LossStage at(int frame, int marker) const {
        return frame < static_cast<int>(stages_.size()) ? stages_[static_cast<std::size_t>(frame)][static_cast<std::size_t>(marker)]
                                                        : LossStage::none;
    }

    // What else is known of a loss: the marker merged with, or where a blob was looked for.
    const std::string& note(int frame, int marker) const {
        return notes_[static_cast<std::size_t>(frame)][static_cast<std::size_t>(marker)];
    }

private:
    static int marker_index(const TrackerModel& model, const std::string& name) {
        for (std::size_t i = 0; i < model.markers.size(); ++i)
            if (model.markers[i].name == name) return static_cast<int>(i);
        return -1;
    }

    // Per truth marker that the view sees a tenth of or more, the nearest blob of its colour
    // whose disc reaches its projection (-1).
    std::vector<int> nearest_blobs(const std::vector<StereoProjection>& proj, const std::vector<Blob>& blobs,
                                   const synth::TakeVisibility& seen, int frame, bool left) const {
        std::vector<int> out(proj.size(), -1);
        for (std::size_t m = 0; m < proj.size(); ++m) {
            const std::size_t k = static_cast<std::size_t>(frame) * static_cast<std::size_t>(seen.markers) + m;
            if ((left ? seen.left : seen.right)[k] < 0.1) continue;
            const Eigen::Vector2d p = left ? proj[m].left : proj[m].right;
            double nearest = 0;
            for (std::size_t b = 0; b < blobs.size(); ++b) {
                if (blobs[b].colour_class != colour_[m]) continue;
                const double d = (blobs[b].centre - p).norm();
                if (d <= std::max(blobs[b].radius, std::sqrt(blobs[b].area / 3.14159)) + 1.5 && (out[m] < 0 || d < nearest)) {
                    out[m] = static_cast<int>(b);
                    nearest = d;
                }
            }
        }
        return out;
    }

    static bool shared(const std::vector<int>& blob_of, int m) {
        for (std::size_t o = 0; o < blob_of.size(); ++o)
            if (static_cast<int>(o) != m && blob_of[o] == blob_of[static_cast<std::size_t>(m)]) return true;
        return false;
    }

    const MarkerSequence& truth_;
    const StereoRig& rig_;
    std::vector<int> colour_;                     // per truth marker
    std::vector<std::vector<LossStage>> stages_;  // per frame, per truth marker
    std::vector<std::vector<std::string>> notes_;
};

}  // namespace huecap::test
