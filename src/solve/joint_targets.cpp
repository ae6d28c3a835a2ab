#include "huecap/solve/joint_targets.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <map>

#include "huecap/error.hpp"
#include "huecap/solve/marker_names.hpp"

namespace huecap {

static std::string joined(const std::vector<std::string>& v, std::size_t limit = 60) {
    std::string s;
    for (std::size_t i = 0; i < v.size() && i < limit; ++i) s += (i ? ", " : "") + v[i];
    if (v.size() > limit) s += ", ... (" + std::to_string(v.size()) + " in all)";
    return s;
}

// A set's markers found among a file's columns by key (see marker_names.hpp), through the
// marker's name or any of its aliases.
class ColumnLookup {
public:
    ColumnLookup(const MarkerSet& set, const std::vector<std::string>& labels) : set_(set) {
        const auto keys = marker_name_keys(labels);
        for (int i = 0; i < static_cast<int>(labels.size()); ++i)
            if (!keys[i].empty()) by_key_.emplace(keys[i], i);
    }
    // The file column of a set marker, or -1.
    int find(const std::string& marker) const {
        if (const auto it = by_key_.find(marker_name_key(marker)); it != by_key_.end()) return it->second;
        if (const MarkerDefinition* d = set_.find_marker(marker))
            for (const auto& alias : d->aliases)
                if (const auto it = by_key_.find(marker_name_key(alias)); it != by_key_.end()) return it->second;
        return -1;
    }
    bool has(const std::string& marker) const { return find(marker) >= 0; }
    const std::map<std::string, int>& by_key() const { return by_key_; }

private:
    const MarkerSet& set_;
    std::map<std::string, int> by_key_;
};

MarkerBinding bind_marker_set(const MarkerSet& set, const Skeleton& skeleton,
                              const std::vector<std::string>& file_labels,
                              const std::map<std::string, Eigen::Vector3d>& cluster_offsets) {
    const ColumnLookup columns(set, file_labels);
    MarkerBinding b;
    std::vector<char> used(file_labels.size(), 0);
    std::vector<std::string> problems;
    std::map<std::string, int> mapped;  // set marker -> file column, for the report
    for (const JointFormula& f : set.joints) {
        const int joint = skeleton.find(f.joint);
        if (joint < 0) {
            if (f.optional) continue;
            throw Error("marker set " + set.name + " defines joint '" + f.joint +
                        "', which the skeleton does not have (joints: " + joined([&] {
                            std::vector<std::string> n;
                            for (const auto& j : skeleton.joints) n.push_back(j.name);
                            return n;
                        }()) + ")");
        }
        std::vector<std::string> absent;
        for (const auto& m : f.all_markers())
            if (!columns.has(m)) absent.push_back(m);
        const auto learned = cluster_offsets.find(f.joint);
        const bool fixed_cluster = f.cluster_offset.has_value();
        const bool cluster_present = !f.cluster.empty() && std::all_of(f.cluster.begin(), f.cluster.end(), [&](const std::string& m) {
            return columns.has(m);
        });
        const bool own = !f.markers.empty() && absent.empty();
        if (!own && cluster_present && (learned != cluster_offsets.end() || fixed_cluster)) {
            MarkerBinding::Term t;
            t.joint = joint;
            t.formula = &f;
            for (const auto& m : f.cluster) {
                t.cluster_columns.push_back(columns.find(m));
                used[t.cluster_columns.back()] = 1;
                mapped.emplace(m, t.cluster_columns.back());
            }
            t.cluster_local = learned != cluster_offsets.end() ? learned->second : *f.cluster_offset;
            b.terms.push_back(std::move(t));
            continue;
        }
        if (!own) {
            if (f.optional) {
                b.skipped_joints.push_back(f.joint);
                continue;
            }
            if (absent.empty()) absent = f.cluster;
            std::string why = "joint " + f.joint + " needs " + joined(absent);
            if (cluster_present) why += ", or a static trial with them (--calibrate) to follow its cluster " + joined(f.cluster);
            problems.push_back(why);
            b.undefined_joints.push_back({f.joint, why});
            continue;
        }
        MarkerBinding::Term t;
        t.joint = joint;
        t.formula = &f;
        auto cols = [&](const std::vector<std::string>& names) {
            std::vector<int> c;
            for (const auto& n : names) {
                c.push_back(columns.find(n));
                used[c.back()] = 1;
                mapped.emplace(n, c.back());
            }
            return c;
        };
        t.mean_columns = cols(f.markers);
        double total = 0;
        for (double w : f.weights) total += w;
        for (double w : f.weights) t.mean_weights.push_back(w / total);
        if (f.frame) {
            t.x_from = cols(f.frame->x_from), t.x_to = cols(f.frame->x_to);
            t.y_from = cols(f.frame->y_from), t.y_to = cols(f.frame->y_to);
            t.width_from = cols(f.width_from), t.width_to = cols(f.width_to);
        }
        b.terms.push_back(std::move(t));
    }
    if (b.terms.empty()) {
        std::vector<std::string> present;
        for (const auto& [key, col] : columns.by_key()) present.push_back(file_labels[col]);
        throw Error("marker set " + set.name + " defines no joint from this file's markers" +
                    (problems.empty() ? std::string() : ": " + joined(problems, 20)) + " (the file has " +
                    joined(present) + ")");
    }
    for (const auto& [marker, col] : mapped) b.name_mapping.emplace_back(marker, file_labels[col]);
    for (std::size_t i = 0; i < file_labels.size(); ++i)
        if (!used[i] && !is_unlabelled(file_labels[i])) b.unused_markers.push_back(file_labels[i]);
    return b;
}

MarkerSet marker_set_from_joint_names(const Skeleton& skeleton, const std::vector<std::string>& file_labels) {
    const auto keys = marker_name_keys(file_labels);
    std::map<std::string, int> columns;
    for (int i = 0; i < static_cast<int>(keys.size()); ++i)
        if (!keys[i].empty()) columns.emplace(keys[i], i);
    MarkerSet set;
    set.name = "joint names";
    set.description = "one marker per joint, named after the joint";
    for (const auto& j : skeleton.joints) {
        const auto it = columns.find(marker_name_key(j.name));
        if (it == columns.end()) continue;
        JointFormula f;
        f.joint = j.name;
        f.markers = {j.name};  // the same key as the file's label
        f.weights = {1.0};
        set.joints.push_back(f);
        set.markers.push_back({f.markers[0], "", j.name, false, {}});
    }
    if (set.joints.empty()) {
        std::vector<std::string> joints;
        for (const auto& j : skeleton.joints) joints.push_back(j.name);
        throw Error("no marker is named after a joint of the skeleton: markers " + joined(file_labels) +
                    "; joints " + joined(joints) + " (give --markerset to say how markers define joints)");
    }
    return set;
}

// Mean of the given columns at one frame, NaN when any is missing.
static Eigen::Vector3d mean_of(const MarkerSequence& m, int frame, const std::vector<int>& cols) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (int c : cols) s += m.at(frame, c).cast<double>();
    return s / static_cast<double>(cols.size());
}

// Frame of a marker cluster: origin its mean, x to the second marker, y towards the third.
static bool cluster_frame(const MarkerSequence& m, int frame, const std::vector<int>& cols, Eigen::Vector3d& origin,
                          Eigen::Matrix3d& axes) {
    origin = mean_of(m, frame, cols);
    const Eigen::Vector3d a = m.at(frame, cols[0]).cast<double>();
    const Eigen::Vector3d x = (m.at(frame, cols[1]).cast<double>() - a).normalized();
    const Eigen::Vector3d y = m.at(frame, cols[2]).cast<double>() - a;
    if (!(x.cross(y).norm() > 0.02 * y.norm())) return false;  // collinear cluster
    const Eigen::Vector3d z = x.cross(y).normalized();
    axes.col(0) = x, axes.col(1) = z.cross(x), axes.col(2) = z;
    return origin.allFinite() && axes.allFinite();
}

std::map<std::string, Eigen::Vector3d> learn_cluster_offsets(const MarkerSet& set, const Skeleton& skeleton,
                                                             const MarkerSequence& st) {
    std::map<std::string, Eigen::Vector3d> out;
    const ColumnLookup columns(set, st.names);
    MarkerSet direct = set;  // the static trial's own markers define the joints
    for (auto& f : direct.joints) f.optional = true, f.cluster_offset.reset();
    const MarkerBinding b = bind_marker_set(direct, skeleton, st.names);
    const JointTargets targets = compute_joint_targets(b, st, skeleton.joint_count());
    for (const auto& f : set.joints) {
        if (f.cluster.empty()) continue;
        const int joint = skeleton.find(f.joint);
        std::vector<int> cols;
        for (const auto& m : f.cluster)
            if (columns.has(m)) cols.push_back(columns.find(m));
        if (joint < 0 || cols.size() != f.cluster.size() || !targets.targeted(joint)) continue;
        std::vector<double> local[3];
        for (int fr = 0; fr < targets.frames; ++fr) {
            Eigen::Vector3d origin;
            Eigen::Matrix3d axes;
            if (!targets.has(fr, joint) || !cluster_frame(st, fr, cols, origin, axes)) continue;
            const Eigen::Vector3d l = axes.transpose() * (targets.at(fr, joint) - origin);
            for (int k = 0; k < 3; ++k) local[k].push_back(l[k]);
        }
        if (local[0].empty()) continue;
        Eigen::Vector3d median;
        for (int k = 0; k < 3; ++k) {
            std::nth_element(local[k].begin(), local[k].begin() + local[k].size() / 2, local[k].end());
            median[k] = local[k][local[k].size() / 2];
        }
        out[f.joint] = median;
    }
    return out;
}

JointTargets compute_joint_targets(const MarkerBinding& b, const MarkerSequence& markers, int joint_count) {
    JointTargets t;
    t.frames = markers.frame_count();
    t.joints = joint_count;
    t.rate = markers.rate;
    t.first_frame = markers.first_frame;
    t.positions.assign(static_cast<std::size_t>(t.frames) * joint_count,
                       Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
    t.weights.assign(joint_count, 0.0);
    t.sources.assign(joint_count, "");
    for (const auto& term : b.terms) {
        t.weights[term.joint] = term.formula->weight;
        std::string src;
        for (const auto& n : term.cluster_columns.empty() ? term.formula->all_markers() : term.formula->cluster)
            src += (src.empty() ? "" : " ") + n;
        t.sources[term.joint] = src;
    }
    for (int f = 0; f < t.frames; ++f) {
        for (const auto& term : b.terms) {
            if (!term.cluster_columns.empty()) {
                Eigen::Vector3d origin;
                Eigen::Matrix3d frame;
                const bool ok = cluster_frame(markers, f, term.cluster_columns, origin, frame);
                t.at(f, term.joint) = ok ? Eigen::Vector3d(origin + frame * term.cluster_local)
                                         : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
                continue;
            }
            Eigen::Vector3d p = Eigen::Vector3d::Zero();
            for (std::size_t i = 0; i < term.mean_columns.size(); ++i)
                p += term.mean_weights[i] * markers.at(f, term.mean_columns[i]).cast<double>();
            const JointFormula& fm = *term.formula;
            if (fm.frame) {
                const Eigen::Vector3d x = mean_of(markers, f, term.x_to) - mean_of(markers, f, term.x_from);
                const Eigen::Vector3d y = mean_of(markers, f, term.y_to) - mean_of(markers, f, term.y_from);
                // Nearly parallel axes span no frame: the target is missing rather than wrong.
                const double spread = x.cross(y).norm();
                if (!(spread > 0.02 * x.norm() * y.norm())) {
                    t.at(f, term.joint) = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
                    continue;
                }
                const Eigen::Vector3d ex = x.normalized();
                const Eigen::Vector3d ez = ex.cross(y).normalized();
                const Eigen::Vector3d ey = ez.cross(ex);
                Eigen::Vector3d local = fm.offset;
                if (!term.width_from.empty())
                    local += fm.offset_per_width *
                             (mean_of(markers, f, term.width_to) - mean_of(markers, f, term.width_from)).norm();
                p += local.x() * ex + local.y() * ey + local.z() * ez;
            }
            // A degenerate frame (coincident frame markers) gives NaN too.
            t.at(f, term.joint) = p.allFinite() ? p : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
        }
    }
    return t;
}

}  // namespace huecap
