#pragma once
// A skeleton animation: per frame and joint a local translation and rotation. The exporters
// write it (BVH, glTF) and the solver produces it.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "huecap/skeleton.hpp"

namespace huecap {

struct Clip {
    Skeleton skeleton;
    double rate = 0.0;  // frames per second
    int first_frame = 1;
    // frame-major: frame * joint_count() + joint. The translation of a joint without position
    // channels is its rest offset; the root's is the root position in metres.
    std::vector<Eigen::Vector3d> translations;
    std::vector<Eigen::Quaterniond> rotations;  // unit quaternions, local to the parent

    int joint_count() const { return skeleton.joint_count(); }
    int frame_count() const {
        return joint_count() == 0 ? 0 : static_cast<int>(rotations.size() / joint_count());
    }
    double duration() const { return rate > 0 ? frame_count() / rate : 0.0; }

    Eigen::Vector3d& translation(int frame, int joint) { return translations[index(frame, joint)]; }
    const Eigen::Vector3d& translation(int frame, int joint) const {
        return translations[index(frame, joint)];
    }
    Eigen::Quaterniond& rotation(int frame, int joint) { return rotations[index(frame, joint)]; }
    const Eigen::Quaterniond& rotation(int frame, int joint) const {
        return rotations[index(frame, joint)];
    }

    // Allocates `frames` frames in the rest pose (offsets, identity rotations).
    void resize(int frames);

    // What every writer checks before it writes anything. Throws Error for an invalid skeleton
    // (Skeleton::validate), translations and rotations that are not frames x joints of each, a
    // clip with frames but no finite positive rate, and a non-finite translation or rotation or
    // a zero quaternion (naming the frame and joint: files cannot store missing values).
    void validate() const;

private:
    std::size_t index(int frame, int joint) const {
        return static_cast<std::size_t>(frame) * skeleton.joints.size() +
               static_cast<std::size_t>(joint);
    }
};

// Whether a joint's translation is animated: the root, a joint with position channels, and any
// joint whose translation leaves its rest offset at some frame. Writers key translation there.
bool translation_moves(const Clip& clip, int joint);
// Whether a translation differs from a rest offset by more than rounding.
bool leaves_rest(const Eigen::Vector3d& rest, const Eigen::Vector3d& translation);
// Whether the joint's translation leaves its rest offset in some frame (leaves_rest).
bool translation_leaves_rest(const Clip& clip, int joint);
// Names of the joints with position channels whose translation moves, in joint order (what
// `huecap info` lists; an imported joint gets position channels only when it translates).
std::vector<std::string> translating_joints(const Clip& clip);

// World transforms of every joint at one frame (out is resized to joint_count()).
void world_transforms(const Clip& clip, int frame, std::vector<Eigen::Isometry3d>& out);
// World positions of every joint at one frame.
std::vector<Eigen::Vector3d> world_positions(const Clip& clip, int frame);

}  // namespace huecap
