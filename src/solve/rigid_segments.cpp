#include "huecap/solve/rigid_segments.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "huecap/solve/marker_set.hpp"

namespace huecap {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<int> sampled_frames(int frames, int max_frames) {
    std::vector<int> out;
    const int n = std::min(frames, std::max(1, max_frames));
    for (int i = 0; i < n; ++i) out.push_back(static_cast<int>(static_cast<long long>(i) * frames / n));
    return out;
}

}  // namespace

Eigen::Isometry3d rigid_fit(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
    Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < a.size(); ++i) ca += a[i], cb += b[i];
    ca /= static_cast<double>(a.size()), cb /= static_cast<double>(b.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < a.size(); ++i) C += (b[i] - cb) * (a[i] - ca).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = svd.matrixU() * D * svd.matrixV().transpose();
    T.translation() = cb - T.linear() * ca;
    return T;
}

RigidSegments find_rigid_segments(const MarkerSequence& m, const RigidSegmentOptions& o) {
    RigidSegments out;
    const std::vector<int> frames = sampled_frames(m.frame_count(), o.max_frames);
    std::vector<int> cols;
    for (int k = 0; k < m.marker_count(); ++k) {
        if (is_unlabelled(m.names[k])) continue;
        int seen = 0;
        for (int f : frames) seen += !m.is_missing(f, k);
        if (seen >= std::max(3.0, o.min_valid_share * static_cast<double>(frames.size()))) cols.push_back(k);
        else out.unused.push_back(k);
    }
    const int n = static_cast<int>(cols.size());
    // Spread of every pair: the standard deviation of its distance over the frames both are seen.
    std::vector<double> spread(static_cast<std::size_t>(n) * n, kInf);
    for (int a = 0; a < n; ++a) {
        spread[static_cast<std::size_t>(a) * n + a] = 0;
        for (int b = a + 1; b < n; ++b) {
            double s = 0, s2 = 0;
            int c = 0;
            for (int f : frames) {
                if (m.is_missing(f, cols[a]) || m.is_missing(f, cols[b])) continue;
                const double d = (m.at(f, cols[a]) - m.at(f, cols[b])).cast<double>().norm();
                s += d, s2 += d * d, ++c;
            }
            if (c < 10) continue;
            const double mean = s / c;
            spread[static_cast<std::size_t>(a) * n + b] = spread[static_cast<std::size_t>(b) * n + a] =
                std::sqrt(std::max(0.0, s2 / c - mean * mean));
        }
    }
    // Average linkage (the mean spread over the two groups' pairs, which one loose skin marker
    // does not dominate), merging while it stays under max_spread.
    std::vector<std::vector<int>> groups;
    for (int a = 0; a < n; ++a) groups.push_back({a});
    struct Merge {
        double height;
        std::vector<std::vector<int>> before;  // the groups just before it
    };
    std::vector<Merge> merges;
    auto linkage = [&](const std::vector<int>& g, const std::vector<int>& h) {
        double sum = 0;
        for (int a : g)
            for (int b : h) sum += spread[static_cast<std::size_t>(a) * n + b];
        return sum / static_cast<double>(g.size() * h.size());
    };
    while (groups.size() > 1) {
        double best = kInf;
        std::size_t bi = 0, bj = 0;
        for (std::size_t i = 0; i < groups.size(); ++i)
            for (std::size_t j = i + 1; j < groups.size(); ++j) {
                const double l = linkage(groups[i], groups[j]);
                if (l < best) best = l, bi = i, bj = j;
            }
        if (!(best < kInf) || best > o.max_spread_m) break;
        merges.push_back({best, groups});
        groups[bi].insert(groups[bi].end(), groups[bj].begin(), groups[bj].end());
        groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(bj));
    }
    // Clean takes (little noise, stiff joints) part more finely than max_spread: a merge whose
    // spread jumps well above the one before it joins two segments, so the grouping stops there.
    std::vector<std::vector<int>> cut = groups;
    out.cut_m = o.max_spread_m;
    double widest = o.strong_gap;
    for (std::size_t i = 1; i < merges.size(); ++i) {
        const double ratio = merges[i].height / std::max(merges[i - 1].height, o.noise_floor_m);
        if (ratio >= widest) widest = ratio, cut = merges[i].before, out.cut_m = merges[i].height;
    }
    std::sort(cut.begin(), cut.end(), [](const auto& a, const auto& b) { return a.front() < b.front(); });
    for (auto& g : cut) {
        std::sort(g.begin(), g.end());
        if (g.size() < 3) {
            for (int a : g) out.unused.push_back(cols[a]);
            continue;
        }
        std::vector<int> members;
        for (int a : g) members.push_back(cols[a]);
        double worst = 0;
        for (int a : g)
            for (int b : g) worst = std::max(worst, spread[static_cast<std::size_t>(a) * n + b]);
        out.members.push_back(members);
        out.spread_m.push_back(worst);
    }
    std::sort(out.unused.begin(), out.unused.end());
    // Mean shapes: aligned to the first frame that sees the whole segment, then averaged.
    for (const auto& members : out.members) {
        std::vector<Eigen::Vector3d> ref;
        for (int f = 0; f < m.frame_count() && ref.empty(); ++f) {
            bool all = true;
            for (int k : members) all = all && !m.is_missing(f, k);
            if (!all) continue;
            for (int k : members) ref.push_back(m.at(f, k).cast<double>());
        }
        std::vector<Eigen::Vector3d> sum(members.size(), Eigen::Vector3d::Zero());
        std::vector<int> count(members.size(), 0);
        if (ref.empty()) {  // never all seen at once: each marker's own mean (rare, crude)
            for (std::size_t i = 0; i < members.size(); ++i)
                for (int f : frames)
                    if (!m.is_missing(f, members[i])) sum[i] += m.at(f, members[i]).cast<double>(), ++count[i];
        } else {
            for (int f : frames) {
                std::vector<Eigen::Vector3d> a, b;
                std::vector<std::size_t> idx;
                for (std::size_t i = 0; i < members.size(); ++i)
                    if (!m.is_missing(f, members[i])) a.push_back(m.at(f, members[i]).cast<double>()), b.push_back(ref[i]), idx.push_back(i);
                if (a.size() < 3) continue;
                const Eigen::Isometry3d T = rigid_fit(a, b);  // this frame onto the reference
                for (std::size_t i = 0; i < a.size(); ++i) sum[idx[i]] += T * a[i], ++count[idx[i]];
            }
        }
        std::vector<Eigen::Vector3d> shape(members.size());
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < members.size(); ++i) shape[i] = count[i] ? Eigen::Vector3d(sum[i] / count[i]) : ref[i], centre += shape[i];
        centre /= static_cast<double>(members.size());
        for (auto& p : shape) p -= centre;
        out.shape.push_back(shape);
    }
    return out;
}

std::vector<std::vector<Eigen::Isometry3d>> segment_poses(const MarkerSequence& m, const RigidSegments& s) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::vector<Eigen::Isometry3d>> out(s.members.size());
    for (std::size_t g = 0; g < s.members.size(); ++g) {
        out[g].resize(m.frame_count());
        std::vector<Eigen::Vector3d> a, b;
        for (int f = 0; f < m.frame_count(); ++f) {
            a.clear(), b.clear();
            for (std::size_t i = 0; i < s.members[g].size(); ++i)
                if (!m.is_missing(f, s.members[g][i])) a.push_back(s.shape[g][i]), b.push_back(m.at(f, s.members[g][i]).cast<double>());
            Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            if (a.size() >= 3) T = rigid_fit(a, b);
            else T.translation().setConstant(nan);
            out[g][f] = T;
        }
    }
    return out;
}

}  // namespace huecap
