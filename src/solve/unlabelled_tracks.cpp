// Unlabelled tracks adopted by labelled markers (see unlabelled_tracks.hpp).
#include "huecap/solve/unlabelled_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "huecap/solve/marker_set.hpp"

namespace huecap {

namespace {

struct RigidPair {
    int other = -1;
    double mean = 0, spread = 0;
};

struct Run {
    int column = -1, first = 0, last = 0;
};

}  // namespace

std::vector<AdoptedTrack> adopt_unlabelled_tracks(MarkerSequence& m, const UnlabelledTrackOptions& o) {
    std::vector<AdoptedTrack> adopted;
    if (!o.enabled) return adopted;
    const int F = m.frame_count(), M = m.marker_count();
    std::vector<int> labelled, unlabelled;
    for (int i = 0; i < M; ++i) (is_unlabelled(m.names[i]) ? unlabelled : labelled).push_back(i);
    if (unlabelled.empty() || labelled.size() < 2) return adopted;
    auto has = [&](int f, int i) { return !m.is_missing(f, i); };
    auto dist = [&](int f, int a, int b) { return static_cast<double>((m.at(f, a) - m.at(f, b)).norm()); };

    // The rigid pairs of each labelled marker, from the frames where both are seen.
    std::vector<std::vector<RigidPair>> rigid(M);
    for (int a : labelled)
        for (int b : labelled) {
            if (a == b) continue;
            double sum = 0, sq = 0;
            int n = 0;
            for (int f = 0; f < F; ++f)
                if (has(f, a) && has(f, b)) {
                    const double d = dist(f, a, b);
                    sum += d, sq += d * d, ++n;
                }
            if (n < 10) continue;
            const double mean = sum / n, spread = std::sqrt(std::max(0.0, sq / n - mean * mean));
            if (spread < o.rigid_spread_m) rigid[a].push_back({b, mean, std::max(spread, o.min_spread_m)});
        }

    // The runs of the unlabelled tracks.
    std::vector<Run> runs;
    for (int u : unlabelled)
        for (int f = 0; f < F;) {
            if (!has(f, u)) {
                ++f;
                continue;
            }
            Run r{u, f, f};
            while (r.last + 1 < F && has(r.last + 1, u)) ++r.last;
            runs.push_back(r);
            f = r.last + 1;
        }

    // How well a run fits a marker: RMS deviation of its rigid distances, in spreads; infinite
    // when the marker is present in a frame of the run, nothing rigid is seen, or the run
    // duplicates another labelled marker.
    auto misfit = [&](const Run& r, int a) {
        double sq = 0;
        int n = 0;
        for (int f = r.first; f <= r.last; ++f) {
            if (has(f, a)) return std::numeric_limits<double>::infinity();
            for (int b : labelled)
                if (has(f, b) && dist(f, r.column, b) < o.duplicate_m) return std::numeric_limits<double>::infinity();
            for (const RigidPair& p : rigid[a])
                if (has(f, p.other)) {
                    const double z = (dist(f, r.column, p.other) - p.mean) / p.spread;
                    sq += z * z, ++n;
                }
        }
        return n > 0 ? std::sqrt(sq / n) : std::numeric_limits<double>::infinity();
    };

    // Best fits first; a marker that has taken a run is present in its frames from then on.
    struct Candidate {
        double fit;
        std::size_t run;
        int marker;
    };
    std::vector<Candidate> candidates;
    for (std::size_t k = 0; k < runs.size(); ++k)
        for (int a : labelled)
            if (const double fit = misfit(runs[k], a); fit < o.max_deviation) candidates.push_back({fit, k, a});
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) { return x.fit < y.fit; });
    std::vector<char> taken(runs.size(), 0);
    for (const Candidate& c : candidates) {
        const Run& r = runs[c.run];
        if (taken[c.run] || !(misfit(r, c.marker) < o.max_deviation)) continue;
        taken[c.run] = 1;
        const int best = c.marker;
        for (int f = r.first; f <= r.last; ++f) {
            m.at(f, best) = m.at(f, r.column);
            m.at(f, r.column) = missing_position();
            if (m.residuals.size() == m.positions.size()) {
                const std::size_t to = static_cast<std::size_t>(f) * M + best, from = static_cast<std::size_t>(f) * M + r.column;
                m.residuals[to] = m.residuals[from];
                m.residuals[from] = std::numeric_limits<float>::quiet_NaN();
            }
        }
        adopted.push_back({m.names[best], m.names[r.column], r.first, r.last});
    }
    std::sort(adopted.begin(), adopted.end(), [](const AdoptedTrack& x, const AdoptedTrack& y) {
        return x.marker != y.marker ? x.marker < y.marker : x.first < y.first;
    });
    return adopted;
}

}  // namespace huecap
