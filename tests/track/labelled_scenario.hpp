#pragma once
// Noisy point clouds of the synthetic walk for the tracker tests, and how a labelling of them
// scores against the truth.
#include <algorithm>
#include <cstdio>
#include <random>
#include <tuple>

#include "huecap/marker_sequence.hpp"
#include "synthetic_walk.hpp"

namespace huecap::test {

struct Scenario {
    std::vector<std::vector<Eigen::Vector3d>> truth;
    std::vector<std::vector<char>> hidden;  // per frame, per marker
    std::vector<std::vector<FramePoint>> points;
};

inline int index_of(const char* name) {
    for (std::size_t i = 0; i < walk_markers().size(); ++i)
        if (std::string(walk_markers()[i].name) == name) return static_cast<int>(i);
    return -1;
}

// Noisy points (isotropic 8 mm plus 15 mm along the view axis, as a far stereo rig gives),
// shuffled, with random 2% dropouts, one false point a frame near the actor, and the given
// occlusions; markers coloured by `colours` (per walk marker).
inline Scenario make_scenario(const WalkSettings& s, int frames,
                              const std::vector<std::tuple<const char*, int, int>>& occlusions, unsigned seed,
                              const std::vector<int>& colours = paper15_colours()) {
    Scenario sc;
    sc.truth = synthetic_walk(frames, s);
    std::mt19937 rng(seed);
    std::normal_distribution<double> n8(0, 0.008), n15(0, 0.015);
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<int> colour(0, 5);
    for (int f = 0; f < frames; ++f) {
        std::vector<char> hidden(16, 0);
        for (const auto& [name, from, to] : occlusions)
            if (f >= from && f <= to) hidden[static_cast<std::size_t>(index_of(name))] = 1;
        if (f > 0)
            for (auto& h : hidden)
                if (u(rng) < 0.02) h = 1;
        std::vector<FramePoint> pts;
        for (std::size_t m = 0; m < 16; ++m) {
            if (hidden[m]) continue;
            FramePoint p;
            p.position = sc.truth[static_cast<std::size_t>(f)][m] + Eigen::Vector3d(n8(rng), n8(rng), n8(rng) + n15(rng));
            p.colour_class = colours[m];
            p.depth_resolution_m = 0.10;
            p.confidence = 0.9;
            pts.push_back(p);
        }
        FramePoint ghost;
        ghost.position = sc.truth[static_cast<std::size_t>(f)][0] +
                         Eigen::Vector3d(u(rng) - 0.5, 2 * u(rng) - 1, u(rng) - 0.5).normalized() * (0.55 + 0.5 * u(rng));
        ghost.colour_class = colour(rng);
        ghost.depth_resolution_m = 0.10;
        ghost.confidence = 0.5;
        pts.push_back(ghost);
        std::shuffle(pts.begin(), pts.end(), rng);
        sc.points.push_back(pts);
        sc.hidden.push_back(hidden);
    }
    return sc;
}

// The walk 6 s long from 0.37 s into it (mid-step), seen at `heading_rad`, with the `hidden`
// markers hidden for the whole take (what a side-on view leaves out).
inline Scenario hidden_for_the_take(const std::vector<const char*>& hidden, double rate, double heading_rad,
                                    unsigned seed, const std::vector<int>& colours = paper15_colours()) {
    WalkSettings s;
    s.rate = rate;
    s.heading_rad = heading_rad;
    s.start_s = 0.37;
    const int frames = static_cast<int>(std::lround(6 * rate));
    std::vector<std::tuple<const char*, int, int>> occlusions;
    for (const char* name : hidden) occlusions.emplace_back(name, 0, frames);
    return make_scenario(s, frames, occlusions, seed, colours);
}

struct Score {
    int visible = 0, labelled = 0, wrong = 0, hidden = 0, hidden_labelled = 0;
    int longest_wrong_run = 0;  // frames, over markers: how long a wrong label lasted at most
};

// A labelled sample more than 8 cm from its truth is wrong; with `fail_on_wrong` each one fails
// the calling test.
inline Score score(const Scenario& sc, const MarkerSequence& seq, bool fail_on_wrong = true) {
    Score s;
    std::vector<int> run(16, 0);
    for (int f = 0; f < seq.frame_count(); ++f)
        for (int m = 0; m < 16; ++m) {
            const bool missing = seq.is_missing(f, m);
            bool wrong = false;
            if (sc.hidden[static_cast<std::size_t>(f)][static_cast<std::size_t>(m)]) {
                ++s.hidden;
                if (!missing) ++s.hidden_labelled;
                wrong = !missing;
            } else {
                ++s.visible;
                if (!missing) {
                    ++s.labelled;
                    const double err = (seq.at(f, m).cast<double>() -
                                        sc.truth[static_cast<std::size_t>(f)][static_cast<std::size_t>(m)]).norm();
                    if (err > 0.08) {
                        ++s.wrong;
                        wrong = true;
                        if (fail_on_wrong)
                            ADD_FAILURE() << "frame " << f << " marker " << walk_markers()[static_cast<std::size_t>(m)].name
                                          << " is " << err << " m from its truth";
                    }
                }
            }
            run[static_cast<std::size_t>(m)] = wrong ? run[static_cast<std::size_t>(m)] + 1 : 0;
            s.longest_wrong_run = std::max(s.longest_wrong_run, run[static_cast<std::size_t>(m)]);
        }
    return s;
}

}  // namespace huecap::test
