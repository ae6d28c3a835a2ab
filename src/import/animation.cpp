#include "huecap/import/animation.hpp"

#include <assimp/anim.h>
#include <assimp/metadata.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "huecap/error.hpp"
#include "huecap/import/assimp_scene.hpp"
#include "huecap/import/node_skeleton.hpp"

namespace huecap {

namespace {

// Assimp leaves ticks per second at 0 when the file does not say; its own tools assume 25.
constexpr double kDefaultTicksPerSecond = 25.0;

struct FlatNode {
    const aiNode* node;
    int parent;
    const aiNodeAnim* channel;
    Eigen::Vector3d t, s;  // the node's own transform, decomposed
    Eigen::Quaterniond r;
};

void flatten(const aiNode* node, int parent, std::vector<FlatNode>& out) {
    aiVector3D s, t;
    aiQuaternion r;
    node->mTransformation.Decompose(s, r, t);
    out.push_back({node, parent, nullptr, {t.x, t.y, t.z}, {s.x, s.y, s.z}, {r.w, r.x, r.y, r.z}});
    const int me = static_cast<int>(out.size()) - 1;
    for (unsigned i = 0; i < node->mNumChildren; ++i) flatten(node->mChildren[i], me, out);
}

// Index of the last key at or before `time` (0 when before all), for keys sorted by mTime.
template <typename Key>
std::size_t key_before(const Key* keys, unsigned n, double time) {
    const Key* it = std::upper_bound(keys, keys + n, time,
                                     [](double t, const Key& k) { return t < k.mTime; });
    return it == keys ? 0 : static_cast<std::size_t>(it - keys - 1);
}

template <typename Key>
double blend_factor(const Key* keys, unsigned n, std::size_t i, double time) {
    if (i + 1 >= n) return 0.0;
    const double span = keys[i + 1].mTime - keys[i].mTime;
    return span > 0 ? std::clamp((time - keys[i].mTime) / span, 0.0, 1.0) : 0.0;
}

Eigen::Vector3d sample(const aiVectorKey* keys, unsigned n, double time, const Eigen::Vector3d& fallback) {
    if (n == 0) return fallback;
    const std::size_t i = key_before(keys, n, time);
    const double u = blend_factor(keys, n, i, time);
    const aiVector3D& a = keys[i].mValue;
    const aiVector3D& b = keys[std::min<std::size_t>(i + 1, n - 1)].mValue;
    return Eigen::Vector3d(a.x, a.y, a.z) * (1 - u) + Eigen::Vector3d(b.x, b.y, b.z) * u;
}

Eigen::Quaterniond sample(const aiQuatKey* keys, unsigned n, double time, const Eigen::Quaterniond& fallback) {
    if (n == 0) return fallback;
    const std::size_t i = key_before(keys, n, time);
    const double u = blend_factor(keys, n, i, time);
    const aiQuaternion& a = keys[i].mValue;
    const aiQuaternion& b = keys[std::min<std::size_t>(i + 1, n - 1)].mValue;
    const Eigen::Quaterniond qa(a.w, a.x, a.y, a.z), qb(b.w, b.x, b.y, b.z);
    return qa.normalized().slerp(u, qb.normalized());
}

// Rates takes are made at; a rate within 0.01% of one of them is that rate (keys stored as float
// milliseconds put 29.97 Hz at 29.9701 Hz; 24 and 23.976 are 0.1% apart).
constexpr double kCommonRates[] = {24000.0 / 1001, 24, 25, 30000.0 / 1001, 30, 48, 50, 60000.0 / 1001, 60,
                                   72, 90, 96, 100, 120000.0 / 1001, 120, 144, 240, 250, 480, 1000};

std::optional<double> snapped_rate(double rate) {
    for (double r : kCommonRates)
        if (std::abs(rate - r) <= 1e-4 * r) return r;
    const double whole = std::round(rate);
    if (whole > 0 && std::abs(rate - whole) <= 1e-4 * whole) return whole;
    return std::nullopt;
}

// What assimp passes on from an FBX file's GlobalSettings: "FrameRate" (the TimeMode enum) and
// "CustomFrameRate" (for TimeMode 14, custom). nullopt when the file states no rate (TimeMode 0,
// "default", or another format).
std::optional<double> stated_frame_rate(const aiScene& scene) {
    if (!scene.mMetaData) return std::nullopt;
    auto number = [&](const char* key) -> std::optional<double> {
        const aiMetadata& m = *scene.mMetaData;
        for (unsigned i = 0; i < m.mNumProperties; ++i) {
            if (std::string(m.mKeys[i].C_Str()) != key) continue;
            const aiMetadataEntry& e = m.mValues[i];
            switch (e.mType) {
                case AI_INT32: return *static_cast<const int32_t*>(e.mData);
                case AI_UINT64: return static_cast<double>(*static_cast<const uint64_t*>(e.mData));
                case AI_FLOAT: return *static_cast<const float*>(e.mData);
                case AI_DOUBLE: return *static_cast<const double*>(e.mData);
                default: return std::nullopt;
            }
        }
        return std::nullopt;
    };
    const auto mode = number("FrameRate");
    if (!mode) return std::nullopt;
    // FBX SDK FbxTime::EMode: 1 = 120, 2 = 100, 3 = 60, 4 = 50, 5 = 48, 6 = 30, 7 = 30 drop,
    // 8 = NTSC drop frame, 9 = NTSC full frame, 10 = PAL, 11 = cinema (24), 12 = 1000,
    // 13 = cinema ND (23.976), 14 = custom, 15 = 96, 16 = 72, 17 = 59.94, 18 = 119.88.
    static const std::map<int, double> modes = {
        {1, 120}, {2, 100}, {3, 60}, {4, 50}, {5, 48}, {6, 30}, {7, 30}, {8, 30000.0 / 1001},
        {9, 30000.0 / 1001}, {10, 25}, {11, 24}, {12, 1000}, {13, 24000.0 / 1001}, {15, 96}, {16, 72},
        {17, 60000.0 / 1001}, {18, 120000.0 / 1001}};
    const int m = static_cast<int>(*mode);
    if (m == 14) {
        const auto custom = number("CustomFrameRate");
        if (custom && *custom > 0 && std::isfinite(*custom)) return snapped_rate(*custom).value_or(*custom);
        return std::nullopt;
    }
    const auto it = modes.find(m);
    return it == modes.end() ? std::nullopt : std::optional<double>(it->second);
}

// The rate the keys were written at: the median spacing of successive keys (in seconds) over all
// channels gives the number of frames between the first and the last key, and that number over
// the time between them is the rate (exact when those two keys sit on the grid, however far the
// others stray). Spacings under half a millisecond are left out: merging the x, y and z curves
// of a channel leaves keys a hair apart (taking the smallest spacing read such a take as
// 21,372 Hz). nullopt with fewer than two keys.
std::optional<double> rate_from_keys(const aiAnimation& anim, double ticks_per_second) {
    std::vector<double> spacings;
    double first = INFINITY, last = -INFINITY;
    auto look = [&](double a, double b) {
        first = std::min(first, a), last = std::max(last, b);
        const double d = (b - a) / ticks_per_second;
        if (d > 5e-4) spacings.push_back(d);
    };
    for (unsigned c = 0; c < anim.mNumChannels; ++c) {
        const aiNodeAnim* ch = anim.mChannels[c];
        for (unsigned k = 1; k < ch->mNumPositionKeys; ++k)
            look(ch->mPositionKeys[k - 1].mTime, ch->mPositionKeys[k].mTime);
        for (unsigned k = 1; k < ch->mNumRotationKeys; ++k)
            look(ch->mRotationKeys[k - 1].mTime, ch->mRotationKeys[k].mTime);
    }
    if (spacings.empty()) return std::nullopt;
    std::nth_element(spacings.begin(), spacings.begin() + spacings.size() / 2, spacings.end());
    const double rough = 1.0 / spacings[spacings.size() / 2];
    const double span = (last - first) / ticks_per_second;
    const double steps = std::round(span * rough);
    return steps >= 1 ? steps / span : rough;
}

// The take's rate: as the file states it (FBX), else from the key times, snapped to a common
// rate. Keys off any common rate are sampled at the rate they give, with a note saying how to
// choose one; a take without keys to tell is a one-frame clip, said at 30 Hz.
double frame_rate(const aiScene& scene, const aiAnimation* anim, double tps, const std::string& file,
                  std::vector<std::string>* warnings) {
    auto note = [&](const std::string& text) {
        if (warnings) warnings->push_back(file + ": " + text);
    };
    if (const auto stated = stated_frame_rate(scene)) return *stated;
    const auto keyed = anim ? rate_from_keys(*anim, tps) : std::nullopt;
    if (!keyed) {
        if (anim) note("the animation has fewer than two keys per channel: read at 30 Hz (give --rate to choose)");
        return 30.0;
    }
    if (const auto snapped = snapped_rate(*keyed)) return *snapped;
    note("the file states no frame rate and its keys are " + std::to_string(1000.0 / *keyed) +
         " ms apart, no common rate: sampled at " + std::to_string(*keyed) + " Hz (give --rate to choose)");
    return *keyed;
}

}  // namespace

Clip sample_animation(const AssimpScene& assimp, const NodeSkeleton& rig,
                      const AnimationImportOptions& options) {
    const aiScene& scene = assimp.scene();
    const aiAnimation* anim = nullptr;
    for (unsigned a = 0; a < scene.mNumAnimations && !anim; ++a)
        if (options.animation.empty() || options.animation == scene.mAnimations[a]->mName.C_Str())
            anim = scene.mAnimations[a];
    if (!anim && !options.animation.empty()) {
        std::string names;
        for (unsigned a = 0; a < scene.mNumAnimations; ++a)
            names += std::string(a ? ", " : "") + "'" + scene.mAnimations[a]->mName.C_Str() + "'";
        throw Error(assimp.path().string() + ": no animation named '" + options.animation +
                    "' (the file has " + (names.empty() ? "none" : names) + ")");
    }

    std::vector<FlatNode> nodes;
    flatten(scene.mRootNode, -1, nodes);
    double tps = kDefaultTicksPerSecond, t0 = 0, t1 = 0;
    if (anim) {
        tps = anim->mTicksPerSecond > 0 ? anim->mTicksPerSecond : kDefaultTicksPerSecond;
        std::map<std::string, const aiNodeAnim*> channels;
        for (unsigned c = 0; c < anim->mNumChannels; ++c)
            channels[anim->mChannels[c]->mNodeName.C_Str()] = anim->mChannels[c];
        bool first = true;
        for (FlatNode& n : nodes) {
            auto it = channels.find(n.node->mName.C_Str());
            if (it == channels.end()) continue;
            n.channel = it->second;
            const aiNodeAnim* ch = n.channel;
            auto span = [&](double a, double b) {
                t0 = first ? a : std::min(t0, a);
                t1 = first ? b : std::max(t1, b);
                first = false;
            };
            if (ch->mNumPositionKeys) span(ch->mPositionKeys[0].mTime, ch->mPositionKeys[ch->mNumPositionKeys - 1].mTime);
            if (ch->mNumRotationKeys) span(ch->mRotationKeys[0].mTime, ch->mRotationKeys[ch->mNumRotationKeys - 1].mTime);
            if (ch->mNumScalingKeys) span(ch->mScalingKeys[0].mTime, ch->mScalingKeys[ch->mNumScalingKeys - 1].mTime);
        }
    }

    Clip clip;
    clip.skeleton = rig.skeleton;
    clip.rate = options.rate > 0 ? options.rate : frame_rate(scene, anim, tps, assimp.path().string(), options.warnings);
    clip.first_frame = 1;
    const int frames = anim ? static_cast<int>(std::floor((t1 - t0) / tps * clip.rate + 0.5)) + 1 : 1;
    // At the keys' own rate, sample exactly at the keys (the rate is rounded: 120.0005 -> 120).
    const bool at_keys = options.rate <= 0 && frames > 1;
    clip.resize(frames);

    std::map<const aiNode*, int> flat_index;
    for (std::size_t i = 0; i < nodes.size(); ++i) flat_index[nodes[i].node] = static_cast<int>(i);
    const Eigen::Affine3d& h = assimp.to_huecap();
    const Eigen::Affine3d h_inv = h.inverse();
    const int nj = clip.joint_count();
    std::vector<Eigen::Affine3d> world(nodes.size());
    std::vector<Eigen::Quaterniond> q(nj);  // world rotation relative to the rest
    std::vector<Eigen::Vector3d> p(nj);
    std::vector<bool> moves(nj, false);
    for (int f = 0; f < frames; ++f) {
        const double ticks = at_keys ? t0 + f * (t1 - t0) / (frames - 1) : t0 + f / clip.rate * tps;
        for (std::size_t i = 0; i < nodes.size(); ++i) {
            const FlatNode& n = nodes[i];
            Eigen::Affine3d local;
            if (n.channel) {
                const aiNodeAnim* ch = n.channel;
                local = Eigen::Translation3d(sample(ch->mPositionKeys, ch->mNumPositionKeys, ticks, n.t)) *
                        sample(ch->mRotationKeys, ch->mNumRotationKeys, ticks, n.r) *
                        Eigen::Scaling(sample(ch->mScalingKeys, ch->mNumScalingKeys, ticks, n.s));
            } else {
                local = local_transform(*n.node);
            }
            world[i] = n.parent < 0 ? local : world[n.parent] * local;
        }
        // Float keys far from the origin (a take 30 m away) carry noise of a few micrometres.
        const double still = 1e-5 + 1e-6 * (h * world[flat_index.at(rig.nodes[0])] * h_inv).translation().norm();
        for (int j = 0; j < nj; ++j) {
            const Eigen::Affine3d w = h * world[flat_index.at(rig.nodes[j])] * h_inv;
            p[j] = w.translation();
            q[j] = Eigen::Quaterniond(w.rotation() * rig.rest[j].linear().transpose()).normalized();
            const int parent = clip.skeleton.joints[j].parent;
            Eigen::Quaterniond local = parent == kNoParent ? q[j] : q[parent].conjugate() * q[j];
            if (f > 0) local = same_hemisphere(local, clip.rotation(f - 1, j));
            clip.rotation(f, j) = local.normalized();
            if (parent == kNoParent) {
                clip.translation(f, j) = p[j];
            } else {
                clip.translation(f, j) = q[parent].conjugate() * (p[j] - p[parent]);
                if ((clip.translation(f, j) - clip.skeleton.joints[j].offset).norm() > still) moves[j] = true;
            }
        }
    }
    // Joints whose translation is animated get position channels so that BVH keeps it.
    for (int j = 1; j < nj; ++j)
        if (moves[j]) clip.skeleton.joints[j].channels = default_channels(true);
    return clip;
}

Clip import_animation(const std::filesystem::path& path, const AnimationImportOptions& options) {
    const AssimpScene scene(path);
    const NodeSkeleton rig = build_node_skeleton(scene);
    return sample_animation(scene, rig, options);
}

}  // namespace huecap
