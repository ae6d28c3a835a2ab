#include "huecap/exporters/bvh_writer.hpp"

#include <cmath>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/rotation.hpp"
#include "text_number.hpp"

namespace huecap {

using export_detail::append_number;

LengthUnit parse_length_unit(const std::string& text) {
    if (text == "m") return LengthUnit::Metre;
    if (text == "cm") return LengthUnit::Centimetre;
    if (text == "mm") return LengthUnit::Millimetre;
    throw Error("unknown length unit '" + text + "' (expected m, cm or mm)");
}

double metres_to(LengthUnit unit) {
    switch (unit) {
        case LengthUnit::Metre: return 1.0;
        case LengthUnit::Centimetre: return 100.0;
        case LengthUnit::Millimetre: return 1000.0;
    }
    return 1.0;
}

namespace {

// The channels written for a joint: its own list when it is complete (three rotations and
// none or all three positions, in any interleaving), otherwise positions X Y Z (when needed)
// then the three rotations in the joint's rotation order. The root always gets positions, and
// so does a joint whose translation moves (else the motion would be lost).
std::vector<Channel> channels_to_write(const Clip& clip, int joint) {
    const Joint& j = clip.skeleton.joints[joint];
    const bool positions = translation_moves(clip, joint);
    int rotations = 0, translations = 0;
    for (Channel c : j.channels) (is_rotation(c) ? rotations : translations) += 1;
    if (rotations == 3 && translations == (positions ? 3 : 0)) return j.channels;
    return default_channels(positions, j.rotation_order());
}

void append_vector(std::string& out, const Eigen::Vector3d& v, double scale) {
    for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_number(out, v[k] * scale);
    }
}

}  // namespace

std::string bvh_to_string(const Clip& clip, const BvhWriteOptions& options) {
    clip.validate();
    // A BVH file states its rate (Frame Time) even when it holds no frames.
    if (!(clip.rate > 0) || !std::isfinite(clip.rate)) throw Error("clip has no positive frame rate to write as Frame Time");
    const Skeleton& skel = clip.skeleton;
    const double scale = metres_to(options.units);
    const int joints = skel.joint_count();
    std::vector<std::vector<Channel>> layout(joints);
    for (int j = 0; j < joints; ++j) layout[j] = channels_to_write(clip, j);

    std::string out;
    out.reserve(4096 + static_cast<std::size_t>(clip.frame_count()) * joints * 40);
    out += "HIERARCHY\n";
    std::vector<int> open;  // joints whose brace is open, innermost last
    auto indent = [&](std::size_t depth) { out.append(depth, '\t'); };
    auto close_until = [&](int parent) {
        while (!open.empty() && open.back() != parent) {
            const int j = open.back();
            open.pop_back();
            if (skel.joints[j].end_site) {
                indent(open.size() + 1);
                out += "End Site\n";
                indent(open.size() + 1);
                out += "{\n";
                indent(open.size() + 2);
                out += "OFFSET";
                append_vector(out, *skel.joints[j].end_site, scale);
                out += '\n';
                indent(open.size() + 1);
                out += "}\n";
            }
            indent(open.size());
            out += "}\n";
        }
    };
    for (int j = 0; j < joints; ++j) {
        const Joint& joint = skel.joints[j];
        close_until(joint.parent);
        indent(open.size());
        out += joint.parent == kNoParent ? "ROOT " : "JOINT ";
        out += joint.name;
        out += '\n';
        indent(open.size());
        out += "{\n";
        indent(open.size() + 1);
        out += "OFFSET";
        append_vector(out, joint.offset, scale);
        out += '\n';
        indent(open.size() + 1);
        out += "CHANNELS ";
        out += std::to_string(layout[j].size());
        for (Channel c : layout[j]) {
            out += ' ';
            out += channel_name(c);
        }
        out += '\n';
        open.push_back(j);
    }
    close_until(kNoParent);

    out += "MOTION\nFrames: ";
    out += std::to_string(clip.frame_count());
    out += "\nFrame Time: ";
    append_number(out, 1.0 / clip.rate);
    out += '\n';

    std::vector<Eigen::Vector3d> previous(joints);
    for (int f = 0; f < clip.frame_count(); ++f) {
        bool first_value = true;
        for (int j = 0; j < joints; ++j) {
            RotationOrder order = kOrderZXY;
            int r = 0;
            for (Channel c : layout[j])
                if (is_rotation(c)) order[r++] = channel_axis(c);
            Eigen::Vector3d angles = quaternion_to_euler(order, clip.rotation(f, j));
            if (f > 0) angles = nearest_equivalent_euler(angles, previous[j]);
            previous[j] = angles;
            const Eigen::Vector3d& t = clip.translation(f, j);
            r = 0;
            for (Channel c : layout[j]) {
                if (!first_value) out += ' ';
                first_value = false;
                append_number(out, is_rotation(c) ? angles[r++] : t[static_cast<int>(channel_axis(c))] * scale);
            }
        }
        out += '\n';
    }
    return out;
}

void write_bvh(const Clip& clip, const std::filesystem::path& path, const BvhWriteOptions& options) {
    write_file_atomically(path, bvh_to_string(clip, options));
}

}  // namespace huecap
