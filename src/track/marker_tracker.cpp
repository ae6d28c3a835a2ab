#include "huecap/track/marker_tracker.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "huecap/error.hpp"
#include "huecap/stereo/assignment.hpp"

namespace huecap {

namespace {

// One assignment problem: some markers of one class, their predictions and gates, and the
// class's points still free.
struct Candidates {
    std::vector<int> markers;
    std::vector<Eigen::Vector3d> predicted;
    // A second guess for lost markers (the rest pose placed on this frame's labelled markers);
    // NaN when there is none. A point is judged by the nearer of the two.
    std::vector<Eigen::Vector3d> from_body;
    std::vector<double> gate_base;  // before the point's own depth uncertainty
};

double distance_to_prediction(const Candidates& c, std::size_t a, const Eigen::Vector3d& point) {
    double d = (point - c.predicted[a]).norm();
    if (a < c.from_body.size() && c.from_body[a].allFinite()) d = std::min(d, (point - c.from_body[a]).norm());
    return d;
}

// Costs are squared distances over the gate (0..1 inside it); leaving a marker and a point
// unpaired costs 0.5 each, so a lone marker takes any point in its gate, but a marker is never
// pushed onto a far point just so that another marker can take its near one.
std::vector<int> match(const Candidates& c, const std::vector<FramePoint>& points, const std::vector<int>& free_points,
                       double depth_sigma_px, std::vector<double>& normalised_distance) {
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(c.markers.size()), static_cast<Eigen::Index>(free_points.size()));
    for (std::size_t a = 0; a < c.markers.size(); ++a)
        for (std::size_t b = 0; b < free_points.size(); ++b) {
            const FramePoint& p = points[static_cast<std::size_t>(free_points[b])];
            const double gate = c.gate_base[a] + depth_sigma_px * p.depth_resolution_m;
            const double r = distance_to_prediction(c, a, p.position) / gate;
            cost(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = r <= 1.0 ? r * r : kForbidden;
        }
    const std::vector<int> m = assign_min_cost(cost, 0.5);
    normalised_distance.assign(c.markers.size(), 0.0);
    for (std::size_t a = 0; a < m.size(); ++a)
        if (m[a] >= 0) normalised_distance[a] = std::sqrt(cost(static_cast<Eigen::Index>(a), m[a]));
    return m;
}

TrackedFrame empty_frame(std::size_t markers) {
    TrackedFrame f;
    f.positions.assign(markers, missing_position());
    f.confidence.assign(markers, kMissing);
    f.point_of_marker.assign(markers, -1);
    f.repaired.assign(markers, 0);
    return f;
}

void label(TrackedFrame& f, std::size_t marker, int point_index, const FramePoint& p, double confidence) {
    f.positions[marker] = p.position.cast<float>();
    f.confidence[marker] = static_cast<float>(std::clamp(confidence, 1e-3, 1.0));
    f.point_of_marker[marker] = point_index;
}

}  // namespace

MarkerTracker::MarkerTracker(TrackerModel model, TrackerOptions options)
    : model_(std::move(model)), options_(options), body_check_(model_, options.body_check) {
    model_.validate();
    if (!(options_.rate > 0)) throw Error("tracker: the frame rate must be positive");
    tracks_.resize(model_.markers.size());
    pairs_.resize(model_.markers.size() * model_.markers.size());
    // Markers on one bone or one rigid segment: a parent and its child, or two children of one
    // marker (the hips off the pelvis). Others can be still relative to each other for a while
    // (a hand resting by the hip) and then move apart.
    const std::size_t n = model_.markers.size();
    one_bone_.assign(n * n, 0);
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b) {
            const int pa = model_.markers[a].parent, pb = model_.markers[b].parent;
            one_bone_[a * n + b] = pa == static_cast<int>(b) || pb == static_cast<int>(a) || (pa >= 0 && pa == pb);
        }
}

void MarkerTracker::check_rigid_pairs(TrackedFrame& frame, const std::vector<char>& found_again) {
    const std::size_t n = model_.markers.size();
    const auto labelled = [&](std::size_t m) { return frame.point_of_marker[m] >= 0; };
    const auto distance = [&](std::size_t a, std::size_t b) {
        return static_cast<double>((frame.positions[a] - frame.positions[b]).norm());
    };
    if (options_.rigid_min_frames > 0)
        for (std::size_t m = 0; m < n; ++m) {
            if (!labelled(m) || !found_again[m]) continue;
            // A broken bone refuses the point; a pair off one bone only when more such pairs
            // break than hold (they were still for a while, which a moving limb ends).
            int bone_broken = 0, other_broken = 0, held = 0;
            for (std::size_t k = 0; k < n; ++k) {
                if (k == m || !labelled(k)) continue;
                const std::size_t pair = std::min(m, k) * n + std::max(m, k);
                const PairDistance& p = pairs_[pair];
                if (p.frames < options_.rigid_min_frames || p.std_dev() > options_.rigid_max_std_m) continue;
                if (std::abs(distance(m, k) - p.mean) <= std::max(options_.rigid_tolerance_m, 4.0 * p.std_dev()))
                    ++held;
                else if (one_bone_[pair])
                    ++bone_broken;
                else
                    ++other_broken;
            }
            if (bone_broken == 0 && 2 * other_broken <= held) continue;
            frame.positions[m] = missing_position();
            frame.confidence[m] = kMissing;
            frame.point_of_marker[m] = -1;
        }
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b) {
            if (!labelled(a) || !labelled(b)) continue;
            PairDistance& p = pairs_[a * n + b];
            const double d = distance(a, b);
            ++p.frames;
            const double delta = d - p.mean;
            p.mean += delta / p.frames;
            p.m2 += delta * (d - p.mean);
        }
}

double MarkerTracker::track_gate(const Track& t) const {
    const double dt = 1.0 / options_.rate, ahead = dt * (t.missing + 1);
    return options_.gate_m + options_.growth_m_s * dt * t.missing + options_.speed_gate * t.velocity.norm() +
           0.5 * options_.accel_m_s2 * ahead * ahead;
}

double MarkerTracker::reacquire_gate() const {
    const double dt = 1.0 / options_.rate;
    return options_.reacquire_gate_m + 0.5 * options_.accel_m_s2 * dt * dt;
}

namespace {

// The rest pose placed on the trunk: world = A rest + t (A a scaled rotation).
struct TrunkPlacement {
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    double rms_m = 0.0;
    Eigen::Vector3d place(const Eigen::Vector3d& rest) const { return A * rest + t; }
};

}  // namespace

std::vector<Eigen::Vector3d> MarkerTracker::place_trunk(const TrackedFrame& frame) const {
    // The trunk placed on the trunk's labels alone: swinging arms would pull a fit of the rest
    // pose (arms down) off the shoulders.
    const std::size_t n = model_.markers.size();
    const Eigen::Vector3d none = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    std::vector<Eigen::Vector3d> trunk(n, none);
    std::vector<std::size_t> labelled;
    for (std::size_t m = 0; m < n; ++m)
        if (body_check_.on_trunk(m) && frame.point_of_marker[m] >= 0) {
            trunk[m] = frame.positions[m].cast<double>();
            labelled.push_back(m);
        }
    const double tolerance = body_check_.options().placed_tolerance_m;
    // The midline alone says nothing of the yaw: fitting it needs two of the markers off it.
    // An upright trunk first; a bow or a lean pitches it about its own left-right axis, so when
    // the upright fit does not agree, the pitch (-30 to 90 degrees, forwards positive) that fits
    // best is tried with the same yaw and size.
    const auto fit_trunk = [&](const std::vector<Eigen::Vector3d>& labels, TrunkPlacement& fit) {
        int count = 0, sided = 0;
        for (std::size_t m = 0; m < n; ++m)
            if (labels[m].allFinite()) {
                ++count;
                sided += !model_.markers[m].on_midline();
            }
        TemplateFit upright;
        if (count >= 4 && sided >= 2) upright = fit_template(model_, labels, options_.alignment);
        else if (count >= 2) upright = fit_template_translation(model_, labels, body_check_.facing_yaw(), scale_);
        else return false;
        const auto fitted = [&](const Eigen::Matrix3d& A) {
            TrunkPlacement f;
            f.A = A;
            for (std::size_t m = 0; m < n; ++m)
                if (labels[m].allFinite()) f.t += (labels[m] - A * model_.markers[m].rest_position) / count;
            double sse = 0.0;
            for (std::size_t m = 0; m < n; ++m)
                if (labels[m].allFinite()) sse += (f.place(model_.markers[m].rest_position) - labels[m]).squaredNorm();
            f.rms_m = std::sqrt(sse / count);
            return f;
        };
        const Eigen::Matrix3d yaw = upright.scale * Eigen::AngleAxisd(upright.yaw_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
        fit = fitted(yaw);
        if (fit.rms_m > tolerance && count >= 3)
            for (int deg = -30; deg <= 90; deg += 5) {
                const TrunkPlacement bent = fitted(yaw * Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix());
                if (bent.rms_m < fit.rms_m) fit = bent;
            }
        return fit.rms_m <= tolerance;
    };
    TrunkPlacement fit;
    bool agreed = fit_trunk(trunk, fit);
    // One wrong trunk label (a hidden shoulder on its elbow's point) spoils the fit of the
    // others: the best fit without one of them stands when that label is a bone's length from
    // where the others put it (placed_outlier_m), and the label then pays for its distance. A
    // body leaning or built off the rest pose moves its trunk markers less than that.
    bool left_one_out = false;
    for (std::size_t i = 0; !agreed && i < labelled.size(); ++i) {
        const std::size_t m = labelled[i];
        std::vector<Eigen::Vector3d> without = trunk;
        without[m] = none;
        TrunkPlacement other;
        if (!fit_trunk(without, other) ||
            (other.place(model_.markers[m].rest_position) - trunk[m]).norm() < body_check_.options().placed_outlier_m)
            continue;
        if (!left_one_out || other.rms_m < fit.rms_m) fit = other;
        left_one_out = true;
    }
    agreed = agreed || left_one_out;
    std::vector<Eigen::Vector3d> placed;
    if (agreed)
        for (const TrackerMarker& m : model_.markers) placed.push_back(fit.place(m.rest_position));
    return placed;
}

void MarkerTracker::check_body(TrackedFrame& frame, const std::vector<FramePoint>& points,
                               const std::vector<char>& steady, const std::vector<char>& merged) {
    const std::vector<Eigen::Vector3d> placed = place_trunk(frame);
    std::vector<int> checked = body_check_.check(points, frame.point_of_marker, scale_, steady, placed);
    for (int& p : checked)
        if (p >= 0 && merged[static_cast<std::size_t>(p)]) p = -1;
    for (std::size_t m = 0; m < checked.size(); ++m) {
        if (checked[m] == frame.point_of_marker[m]) continue;
        frame.repaired[m] = 1;
        if (checked[m] < 0) {
            frame.positions[m] = missing_position();
            frame.confidence[m] = kMissing;
            frame.point_of_marker[m] = -1;
            continue;
        }
        const FramePoint& pt = points[static_cast<std::size_t>(checked[m])];
        label(frame, m, checked[m], pt, 0.5 * pt.confidence);
    }
    body_check_.learn(points, frame.point_of_marker, scale_);
}

TrackedFrame MarkerTracker::start(const std::vector<FramePoint>& points) {
    const std::size_t n = model_.markers.size();
    TrackedFrame frame = empty_frame(n);
    TemplateFit fit = align_template(model_, points, options_.alignment);
    // Side-on, half the body is hidden from one camera or the other for the whole take, so the
    // points seen, not the model's markers, say how many the alignment should place.
    const double wanted = std::max(static_cast<double>(options_.min_start_markers),
                                   options_.min_start_fraction * static_cast<double>(points.size()));
    if (fit.labelled < std::min(wanted, static_cast<double>(n))) return frame;
    // The rest pose stands with its arms down; a take may start in any pose, so the body check
    // sorts out the same-colour markers the alignment placed by that pose alone.
    scale_ = fit.scale;
    body_check_.set_facing(fit.yaw_rad);
    // A point another marker of its colour, left without one, could be about as well (the one
    // yellow point of a neck and head, the other hidden) is nobody's yet: a wrong label at the
    // start would teach the body check the wrong bones.
    std::vector<int> ambiguous;
    for (std::size_t m = 0; m < n; ++m) {
        const int p = fit.point_of_marker[m];
        if (p < 0) continue;
        const Eigen::Vector3d& x = points[static_cast<std::size_t>(p)].position;
        const double d = (x - fit.place(model_.markers[m].rest_position)).norm();
        for (std::size_t k = 0; k < n; ++k)
            if (k != m && fit.point_of_marker[k] < 0 && model_.markers[k].colour_class == model_.markers[m].colour_class &&
                d > options_.ambiguity_ratio * (x - fit.place(model_.markers[k].rest_position)).norm()) {
                ambiguous.push_back(static_cast<int>(m));
                break;
            }
    }
    for (int m : ambiguous) fit.point_of_marker[static_cast<std::size_t>(m)] = -1;
    fit.point_of_marker = body_check_.check(points, fit.point_of_marker, scale_);
    for (std::size_t m = 0; m < n; ++m) {
        const int p = fit.point_of_marker[m];
        if (p < 0) {
            tracks_[m].missing = tracks_[m].ever_seen ? tracks_[m].missing + 1 : 0;
            continue;
        }
        const FramePoint& pt = points[static_cast<std::size_t>(p)];
        const double d = (pt.position - fit.place(model_.markers[m].rest_position)).norm();
        const double agreement = 1.0 - 0.5 * std::min(1.0, d / options_.alignment.max_distance_m);
        label(frame, m, p, pt, 0.5 * pt.confidence * agreement);
        Track& t = tracks_[m];
        t.ever_seen = true;
        t.missing = 0;
        t.position = pt.position;
        t.velocity.setZero();
        t.body_at_last_seen = body_;
    }
    return frame;
}

TrackedFrame MarkerTracker::track(const std::vector<FramePoint>& all_points) {
    ++frame_;
    const std::size_t n = model_.markers.size();
    // Points the model can use: finite, of a class some marker has.
    std::vector<FramePoint> points;
    std::vector<int> original_index;
    for (std::size_t i = 0; i < all_points.size(); ++i) {
        const FramePoint& p = all_points[i];
        if (!p.position.allFinite()) continue;
        if (std::none_of(model_.markers.begin(), model_.markers.end(),
                         [&](const TrackerMarker& m) { return m.colour_class == p.colour_class; }))
            continue;
        points.push_back(p);
        original_index.push_back(static_cast<int>(i));
    }
    auto to_original = [&](TrackedFrame& f) {
        for (int& p : f.point_of_marker)
            if (p >= 0) p = original_index[static_cast<std::size_t>(p)];
        return f;
    };

    const bool any_active = std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) {
        return t.ever_seen && t.missing <= options_.coast_frames;
    });
    if (!any_active) {
        TrackedFrame f = start(points);
        return to_original(f);
    }

    TrackedFrame frame = empty_frame(n);
    std::vector<char> point_used(points.size(), 0), merged(points.size(), 0);
    const double max_step = options_.max_speed_m_s / options_.rate;

    // Where every marker seen before is expected, for the ambiguity test: by its velocity
    // while tracked, carried by the body (as it moved up to the last frame) once lost.
    const long long long_gap = static_cast<long long>(2 * options_.rate);
    std::vector<Eigen::Vector3d> rival(n, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
    std::vector<double> rival_gate(n, 0.0);
    for (std::size_t m = 0; m < n; ++m) {
        const Track& t = tracks_[m];
        if (!t.ever_seen) continue;
        if (t.missing <= options_.coast_frames) {
            rival[m] = t.position + t.velocity * (t.missing + 1);
            rival_gate[m] = track_gate(t);
        } else if (t.missing <= long_gap) {
            rival[m] = t.position + (body_ + body_velocity_ - t.body_at_last_seen);
            rival_gate[m] = reacquire_gate();
        }
    }

    auto run_stage = [&](const std::map<int, Candidates>& by_class, double confidence_scale) {
        for (const auto& [cls, cand] : by_class) {
            std::vector<int> free_points;
            for (std::size_t p = 0; p < points.size(); ++p)
                if (!point_used[p] && points[p].colour_class == cls) free_points.push_back(static_cast<int>(p));
            if (free_points.empty()) continue;
            std::vector<double> distance;
            const std::vector<int> m = match(cand, points, free_points, options_.depth_sigma_px, distance);
            std::vector<char> matched_now(n, 0);
            for (std::size_t a = 0; a < m.size(); ++a)
                if (m[a] >= 0) matched_now[static_cast<std::size_t>(cand.markers[a])] = 1;
            for (std::size_t a = 0; a < m.size(); ++a) {
                if (m[a] < 0) continue;
                const int p = free_points[static_cast<std::size_t>(m[a])];
                point_used[static_cast<std::size_t>(p)] = 1;
                const FramePoint& pt = points[static_cast<std::size_t>(p)];
                // A point that another marker of the same colour, left without a point, could
                // claim almost as well (two markers merged into one blob, or one hidden and the
                // point between them) is nobody's: a gap is better than a possible swap.
                const double da = distance_to_prediction(cand, a, pt.position);
                bool ambiguous = false;
                for (std::size_t b = 0; b < n && !ambiguous; ++b) {
                    if (static_cast<int>(b) == cand.markers[a] || model_.markers[b].colour_class != cls ||
                        matched_now[b] || frame.point_of_marker[b] >= 0 || !rival[b].allFinite())
                        continue;
                    const double gate_b = rival_gate[b] + options_.depth_sigma_px * pt.depth_resolution_m;
                    const double db = (pt.position - rival[b]).norm();
                    const bool two_in_one = pt.size_ratio > options_.merged_size_ratio;
                    ambiguous = db <= 2 * gate_b && (two_in_one || da > options_.ambiguity_ratio * db);
                    merged[static_cast<std::size_t>(p)] = ambiguous && two_in_one;
                }
                if (ambiguous) continue;
                const double agreement = 1.0 - 0.5 * distance[a] * distance[a];
                label(frame, static_cast<std::size_t>(cand.markers[a]), p, pt, confidence_scale * pt.confidence * agreement);
            }
        }
    };

    // Stage 1: markers tracked until recently, by constant velocity.
    std::map<int, Candidates> active;
    for (std::size_t m = 0; m < n; ++m) {
        const Track& t = tracks_[m];
        if (!t.ever_seen || t.missing > options_.coast_frames) continue;
        Candidates& c = active[model_.markers[m].colour_class];
        c.markers.push_back(static_cast<int>(m));
        c.predicted.push_back(t.position + t.velocity * (t.missing + 1));
        // Fast markers (a foot in swing) change velocity the most between frames.
        c.gate_base.push_back(track_gate(t));
    }
    run_stage(active, 1.0);
    std::vector<char> found_again(n, 0);  // labelled by stage 2 below
    for (std::size_t m = 0; m < n; ++m) found_again[m] = frame.point_of_marker[m] < 0;

    // The body's motion this frame, from markers seen in both frames.
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    int moved = 0;
    for (std::size_t m = 0; m < n; ++m)
        if (frame.point_of_marker[m] >= 0 && tracks_[m].ever_seen && tracks_[m].missing == 0) {
            delta += frame.positions[m].cast<double>() - tracks_[m].position;
            ++moved;
        }
    delta = moved > 0 ? Eigen::Vector3d(delta / moved) : body_velocity_;
    if (delta.norm() > max_step) delta *= max_step / delta.norm();
    body_velocity_ = delta;
    body_ += delta;

    // Stage 2: markers lost for longer or never seen, from the points left. A lost marker's
    // last position carried by the body drifts (a foot in swing moves unlike the body's mean,
    // and the last point may have been a poor one from a part-hidden blob), so the rest pose
    // placed on this frame's labelled markers gives a second guess.
    std::vector<Eigen::Vector3d> labelled(n, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
    for (std::size_t m = 0; m < n; ++m)
        if (frame.point_of_marker[m] >= 0) labelled[m] = frame.positions[m].cast<double>();
    const TemplateFit fit = fit_template(model_, labelled, options_.alignment);
    std::map<int, Candidates> lost;
    for (std::size_t m = 0; m < n; ++m) {
        const Track& t = tracks_[m];
        if (frame.point_of_marker[m] >= 0) continue;
        const bool coasting = t.ever_seen && t.missing <= options_.coast_frames;
        const Eigen::Vector3d from_body = fit.labelled >= 3
                                              ? fit.place(model_.markers[m].rest_position)
                                              : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
        Eigen::Vector3d predicted;
        if (coasting) predicted = from_body;  // its own velocity had its turn in stage 1
        else if (t.ever_seen && t.missing <= long_gap) predicted = t.position + (body_ - t.body_at_last_seen);
        else predicted = from_body;
        if (!predicted.allFinite()) continue;
        Candidates& c = lost[model_.markers[m].colour_class];
        c.markers.push_back(static_cast<int>(m));
        c.predicted.push_back(predicted);
        c.from_body.push_back(from_body);
        // A coasting marker is still near its last track: no wider gate than stage 1's. One
        // never seen (or lost too long) is placed by this frame's body alone, so how far it moved
        // since an earlier frame does not widen its gate.
        const bool by_body_alone = !t.ever_seen || t.missing > long_gap;
        c.gate_base.push_back(coasting        ? track_gate(t) - options_.speed_gate * t.velocity.norm()
                              : by_body_alone ? options_.reacquire_gate_m
                                              : reacquire_gate());
    }
    run_stage(lost, 0.5);
    std::vector<char> steady(n, 0);
    for (std::size_t m = 0; m < n; ++m)
        steady[m] = !found_again[m] && tracks_[m].ever_seen && tracks_[m].missing == 0;
    check_body(frame, points, steady, merged);
    for (std::size_t m = 0; m < n; ++m) found_again[m] = found_again[m] || frame.repaired[m];
    check_rigid_pairs(frame, found_again);

    // Update the tracks.
    for (std::size_t m = 0; m < n; ++m) {
        Track& t = tracks_[m];
        if (frame.point_of_marker[m] < 0) {
            ++t.missing;
            continue;
        }
        const Eigen::Vector3d now = frame.positions[m].cast<double>();
        if (t.ever_seen && t.missing == 0 && !frame.repaired[m]) {
            Eigen::Vector3d v = 0.6 * (now - t.position) + 0.4 * t.velocity;
            if (v.norm() > max_step) v *= max_step / v.norm();
            t.velocity = v;
        } else {
            t.velocity = body_velocity_;  // re-acquired: its own velocity is unknown
        }
        t.position = now;
        t.ever_seen = true;
        t.missing = 0;
        t.body_at_last_seen = body_;
    }
    return to_original(frame);
}

void append_frame(MarkerSequence& sequence, const TrackedFrame& frame) {
    if (frame.positions.size() != sequence.names.size())
        throw Error("append_frame: the frame has " + std::to_string(frame.positions.size()) +
                    " markers, the sequence " + std::to_string(sequence.names.size()));
    if (sequence.residuals.size() != sequence.positions.size())
        sequence.residuals.resize(sequence.positions.size(), kMissing);
    sequence.positions.insert(sequence.positions.end(), frame.positions.begin(), frame.positions.end());
    sequence.residuals.insert(sequence.residuals.end(), frame.confidence.begin(), frame.confidence.end());
}

MarkerSequence track_take(const TrackerModel& model, const std::vector<std::vector<FramePoint>>& frames,
                          const TrackerOptions& options) {
    MarkerTracker tracker(model, options);
    MarkerSequence seq;
    for (const TrackerMarker& m : model.markers) seq.names.push_back(m.name);
    seq.rate = options.rate;
    seq.first_frame = 1;
    seq.source_format = "capture";
    seq.source_units = "m";
    seq.source_up_axis = "Y";
    for (const auto& points : frames) append_frame(seq, tracker.track(points));
    return seq;
}

}  // namespace huecap
