#include "huecap/exporters/body_mesh.hpp"

#include <algorithm>
#include <cmath>

#include "huecap/error.hpp"

namespace huecap {

namespace {

struct Bone {
    int joint;  // the joint the shape moves with
    Eigen::Vector3d from, to;
};

// Largest extent of the rest pose (joints and End Sites): the height of a standing body.
double rest_size(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& rest) {
    Eigen::Vector3d lo = rest[0], hi = rest[0];
    for (int j = 0; j < skeleton.joint_count(); ++j) {
        lo = lo.cwiseMin(rest[j]);
        hi = hi.cwiseMax(rest[j]);
        if (const auto& end = skeleton.joints[j].end_site) {
            lo = lo.cwiseMin(rest[j] + *end);
            hi = hi.cwiseMax(rest[j] + *end);
        }
    }
    return (hi - lo).maxCoeff();
}

std::vector<Bone> bones_of(const Skeleton& skeleton, const std::vector<Eigen::Vector3d>& rest,
                           double min_length) {
    std::vector<Bone> bones;
    for (int j = 0; j < skeleton.joint_count(); ++j) {
        std::vector<Eigen::Vector3d> ends;
        for (int c : skeleton.children(j)) ends.push_back(rest[c]);
        if (const auto& end = skeleton.joints[j].end_site) ends.push_back(rest[j] + *end);
        for (const auto& e : ends)
            if ((e - rest[j]).norm() >= min_length) bones.push_back({j, rest[j], e});
    }
    return bones;
}

class MeshBuilder {
public:
    explicit MeshBuilder(BodyMesh& mesh) : mesh_(mesh) {}

    std::uint32_t vertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, int joint) {
        mesh_.positions.push_back(p.cast<float>());
        mesh_.normals.push_back(n.normalized().cast<float>());
        mesh_.joints.push_back({static_cast<std::uint16_t>(joint), 0, 0, 0});
        mesh_.weights.push_back(Eigen::Vector4f(1, 0, 0, 0));
        return static_cast<std::uint32_t>(mesh_.positions.size() - 1);
    }
    void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
    }

private:
    BodyMesh& mesh_;
};

// Bone frame: d along the bone, (u, v, d) right-handed.
struct Frame {
    Eigen::Vector3d u, v, d;
    double length;
};
Frame frame_of(const Bone& bone) {
    Frame f;
    const Eigen::Vector3d axis = bone.to - bone.from;
    f.length = axis.norm();
    f.d = axis / f.length;
    f.u = f.d.unitOrthogonal();
    f.v = f.d.cross(f.u);
    return f;
}

// A segment swept by a sphere: hemispherical caps centred on the two joints.
void add_capsule(MeshBuilder& out, const Bone& bone, double r, int segments, int cap_rings) {
    const Frame f = frame_of(bone);
    const int rings = 2 * cap_rings;  // bottom to top; ring cap_rings - 1 and cap_rings are the equators
    const std::uint32_t south = out.vertex(bone.from - r * f.d, -f.d, bone.joint);
    std::vector<std::uint32_t> ring_start(rings);
    for (int k = 0; k < rings; ++k) {
        const bool lower = k < cap_rings;
        const double phi = lower ? -M_PI / 2 + (k + 1) * (M_PI / 2) / cap_rings
                                 : (k - cap_rings) * (M_PI / 2) / cap_rings;
        const Eigen::Vector3d& centre = lower ? bone.from : bone.to;
        for (int s = 0; s < segments; ++s) {
            const double theta = 2 * M_PI * s / segments;
            const Eigen::Vector3d n =
                std::cos(phi) * (std::cos(theta) * f.u + std::sin(theta) * f.v) + std::sin(phi) * f.d;
            const std::uint32_t i = out.vertex(centre + r * n, n, bone.joint);
            if (s == 0) ring_start[k] = i;
        }
    }
    const std::uint32_t north = out.vertex(bone.to + r * f.d, f.d, bone.joint);
    auto at = [&](int k, int s) { return ring_start[k] + static_cast<std::uint32_t>(s % segments); };
    for (int s = 0; s < segments; ++s) {
        out.triangle(south, at(0, s + 1), at(0, s));
        for (int k = 0; k + 1 < rings; ++k) {
            out.triangle(at(k, s), at(k, s + 1), at(k + 1, s));
            out.triangle(at(k, s + 1), at(k + 1, s + 1), at(k + 1, s));
        }
        out.triangle(north, at(rings - 1, s), at(rings - 1, s + 1));
    }
}

// A box from joint to joint, 2r x 2r across, with flat faces.
void add_box(MeshBuilder& out, const Bone& bone, double r) {
    const Frame f = frame_of(bone);
    const Eigen::Vector3d centre = 0.5 * (bone.from + bone.to);
    const Eigen::Vector3d axes[3] = {f.u, f.v, f.d};
    const double half[3] = {r, r, 0.5 * f.length};
    for (int i = 0; i < 3; ++i) {
        for (double sign : {1.0, -1.0}) {
            // t1 x t2 = sign * axes[i], so the corners below run counter-clockwise from outside.
            int a = (i + 1) % 3, b = (i + 2) % 3;
            if (sign < 0) std::swap(a, b);
            const Eigen::Vector3d n = sign * axes[i];
            const Eigen::Vector3d c = centre + half[i] * n;
            const Eigen::Vector3d t1 = half[a] * axes[a], t2 = half[b] * axes[b];
            const std::uint32_t q0 = out.vertex(c - t1 - t2, n, bone.joint);
            const std::uint32_t q1 = out.vertex(c + t1 - t2, n, bone.joint);
            const std::uint32_t q2 = out.vertex(c + t1 + t2, n, bone.joint);
            const std::uint32_t q3 = out.vertex(c - t1 + t2, n, bone.joint);
            out.triangle(q0, q1, q2);
            out.triangle(q0, q2, q3);
        }
    }
}

}  // namespace

BodyMeshStyle parse_body_mesh_style(const std::string& text) {
    if (text == "capsule") return BodyMeshStyle::Capsule;
    if (text == "box") return BodyMeshStyle::Box;
    if (text == "none") return BodyMeshStyle::None;
    throw Error("unknown mesh style '" + text + "': expected capsule, box or none");
}

const char* body_mesh_style_name(BodyMeshStyle style) {
    switch (style) {
        case BodyMeshStyle::Capsule: return "capsule";
        case BodyMeshStyle::Box: return "box";
        case BodyMeshStyle::None: return "none";
    }
    return "none";
}

BodyMesh build_body_mesh(const Skeleton& skeleton, const BodyMeshOptions& options) {
    skeleton.validate();
    if (options.segments < 3 || options.cap_rings < 1)
        throw Error("body mesh needs at least 3 segments and 1 cap ring");
    if (skeleton.joint_count() > 65536) throw Error("body mesh supports at most 65536 joints");
    BodyMesh mesh;
    if (options.style == BodyMeshStyle::None) return mesh;
    const auto rest = skeleton.rest_positions();
    const double size = rest_size(skeleton, rest);
    if (!(size > 0)) return mesh;
    MeshBuilder out(mesh);
    for (const Bone& bone : bones_of(skeleton, rest, options.min_length_per_height * size)) {
        const double r = std::clamp(options.radius_per_length * (bone.to - bone.from).norm(),
                                    options.min_radius_per_height * size,
                                    options.max_radius_per_height * size);
        if (options.style == BodyMeshStyle::Capsule)
            add_capsule(out, bone, r, options.segments, options.cap_rings);
        else
            add_box(out, bone, r);
    }
    return mesh;
}

std::vector<Eigen::Isometry3d> rest_inverse_bind_matrices(const Skeleton& skeleton) {
    const auto rest = skeleton.rest_positions();
    std::vector<Eigen::Isometry3d> ibm(rest.size(), Eigen::Isometry3d::Identity());
    for (std::size_t j = 0; j < rest.size(); ++j) ibm[j].translation() = -rest[j];
    return ibm;
}

void pose_body_mesh(const BodyMesh& mesh, const std::vector<Eigen::Isometry3d>& joint_world,
                    const std::vector<Eigen::Isometry3d>& inverse_bind,
                    std::vector<Eigen::Vector3f>& positions, std::vector<Eigen::Vector3f>& normals) {
    if (joint_world.size() != inverse_bind.size())
        throw Error("pose_body_mesh: " + std::to_string(joint_world.size()) + " joint transforms but " +
                    std::to_string(inverse_bind.size()) + " inverse bind matrices");
    std::vector<Eigen::Matrix<double, 3, 4>> skin(joint_world.size());
    for (std::size_t j = 0; j < skin.size(); ++j) skin[j] = (joint_world[j] * inverse_bind[j]).matrix().topRows<3>();
    const int n = mesh.vertex_count();
    positions.resize(n);
    normals.resize(n);
    for (int i = 0; i < n; ++i) {
        Eigen::Matrix<double, 3, 4> m = Eigen::Matrix<double, 3, 4>::Zero();
        for (int k = 0; k < 4; ++k) {
            const double w = mesh.weights[i][k];
            if (w == 0) continue;
            const std::size_t j = mesh.joints[i][k];
            if (j >= skin.size())
                throw Error("pose_body_mesh: vertex " + std::to_string(i) + " uses joint " +
                            std::to_string(j) + " of " + std::to_string(skin.size()));
            m += w * skin[j];
        }
        positions[i] = (m.leftCols<3>() * mesh.positions[i].cast<double>() + m.col(3)).cast<float>();
        normals[i] = (m.leftCols<3>() * mesh.normals[i].cast<double>()).normalized().cast<float>();
    }
}

}  // namespace huecap
