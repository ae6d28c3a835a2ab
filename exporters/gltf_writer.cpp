#include "huecap/exporters/gltf_writer.hpp"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <set>
#include <streambuf>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/io/read.hpp"
#include "huecap/rotation.hpp"

namespace huecap {

namespace {

constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

// Appends typed arrays to the model's single buffer, one buffer view per block, each 4-byte
// aligned as accessors of float, uint32 and matrix data require.
class BufferBuilder {
public:
    // `expected_bytes`: a size to reserve, so that appending never reallocates and copies.
    BufferBuilder(tinygltf::Model& model, std::size_t expected_bytes) : model_(model) {
        model_.buffers.emplace_back();
        model_.buffers[0].data.reserve(expected_bytes);
    }

    // A buffer view over `bytes` (target 0 for animation and skin data, which must not have one).
    int add_view(const void* bytes, std::size_t size, int target, const std::string& name) {
        auto& data = model_.buffers[0].data;
        data.resize((data.size() + 3) & ~std::size_t{3}, 0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = data.size();
        view.byteLength = size;
        view.target = target;
        view.name = name;
        const auto* p = static_cast<const unsigned char*>(bytes);
        data.insert(data.end(), p, p + size);
        model_.bufferViews.push_back(std::move(view));
        return static_cast<int>(model_.bufferViews.size() - 1);
    }

    int add_accessor(int view, std::size_t byte_offset, int component_type, int type, std::size_t count) {
        tinygltf::Accessor a;
        a.bufferView = view;
        a.byteOffset = byte_offset;
        a.componentType = component_type;
        a.type = type;
        a.count = count;
        model_.accessors.push_back(std::move(a));
        return static_cast<int>(model_.accessors.size() - 1);
    }

    // min / max over the float data exactly as stored, as the validator compares them.
    void set_bounds(int accessor, const float* values, std::size_t count, int components) {
        std::vector<double> lo(components, 0), hi(components, 0);
        for (std::size_t i = 0; i < count; ++i)
            for (int c = 0; c < components; ++c) {
                const double v = values[i * components + c];
                lo[c] = i == 0 ? v : std::min(lo[c], v);
                hi[c] = i == 0 ? v : std::max(hi[c], v);
            }
        model_.accessors[accessor].minValues = lo;
        model_.accessors[accessor].maxValues = hi;
    }

private:
    tinygltf::Model& model_;
};

struct Float32Block {
    std::vector<float> values;
    std::size_t byte_offset() const { return values.size() * sizeof(float); }
};

std::string unique_name(const std::string& wanted, std::set<std::string>& taken) {
    std::string name = wanted;
    for (int n = 2; !taken.insert(name).second; ++n) name = wanted + "." + std::to_string(n);
    return name;
}

std::vector<double> vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

struct JointNodes {
    std::vector<int> nodes;                     // skin order: joints, then End Sites
    std::vector<Eigen::Vector3d> rest_world;    // per skin joint
    std::set<std::string> names;                // every node name so far
};

JointNodes add_joint_nodes(tinygltf::Model& model, const Skeleton& skeleton, bool end_sites) {
    JointNodes out;
    std::set<std::string>& taken = out.names;
    for (const Joint& j : skeleton.joints) taken.insert(j.name);
    const auto rest = skeleton.rest_positions();
    for (int j = 0; j < skeleton.joint_count(); ++j) {
        tinygltf::Node node;
        node.name = skeleton.joints[j].name;
        if (!skeleton.joints[j].offset.isZero(0)) node.translation = vec(skeleton.joints[j].offset);
        model.nodes.push_back(std::move(node));
        out.nodes.push_back(j);
        out.rest_world.push_back(rest[j]);
        if (j > 0) model.nodes[skeleton.joints[j].parent].children.push_back(j);
    }
    if (end_sites)
        for (int j = 0; j < skeleton.joint_count(); ++j) {
            const auto& end = skeleton.joints[j].end_site;
            if (!end) continue;
            tinygltf::Node node;
            node.name = unique_name(skeleton.joints[j].name + "_End", taken);
            if (!end->isZero(0)) node.translation = vec(*end);
            const int index = static_cast<int>(model.nodes.size());
            model.nodes.push_back(std::move(node));
            model.nodes[j].children.push_back(index);
            out.nodes.push_back(index);
            out.rest_world.push_back(rest[j] + *end);
        }
    return out;
}

// Inverse bind matrices: the rest pose's (rest rotations are identity, so a translation by minus
// the rest position), except for the joints a character mesh was bound to, whose bind pose is
// the character's.
std::vector<Eigen::Isometry3d> inverse_bind_matrices(const Skeleton& skeleton, const JointNodes& joints,
                                                     const CharacterMesh* character) {
    std::vector<Eigen::Isometry3d> out(joints.nodes.size(), Eigen::Isometry3d::Identity());
    for (std::size_t i = 0; i < out.size(); ++i) out[i].translation() = -joints.rest_world[i];  // End Sites
    const auto bind = skeleton_bind_world(skeleton, character);
    for (std::size_t j = 0; j < bind.size() && j < out.size(); ++j) out[j] = bind[j].inverse();
    return out;
}

int add_skin(tinygltf::Model& model, BufferBuilder& buffer, const JointNodes& joints,
             const std::vector<Eigen::Isometry3d>& inverse_bind) {
    std::vector<float> ibm;
    ibm.reserve(16 * inverse_bind.size());
    for (const auto& m : inverse_bind) {
        // Column-major, as glTF stores matrices; the last row is exactly 0 0 0 1.
        Eigen::Matrix4d matrix = m.matrix();
        matrix.row(3) << 0, 0, 0, 1;
        for (int i = 0; i < 16; ++i) ibm.push_back(static_cast<float>(matrix(i % 4, i / 4)));
    }
    const int view = buffer.add_view(ibm.data(), ibm.size() * sizeof(float), 0, "inverse bind matrices");
    tinygltf::Skin skin;
    skin.name = "skeleton";
    skin.joints = joints.nodes;
    skin.skeleton = 0;
    skin.inverseBindMatrices = buffer.add_accessor(view, 0, kFloat, TINYGLTF_TYPE_MAT4, joints.nodes.size());
    model.skins.push_back(std::move(skin));
    return static_cast<int>(model.skins.size() - 1);
}

void add_animation(tinygltf::Model& model, BufferBuilder& buffer, const Clip& clip) {
    const int frames = clip.frame_count();
    if (frames == 0) return;
    Float32Block block;
    block.values.reserve(static_cast<std::size_t>(frames) * (1 + 7 * clip.joint_count()));
    for (int f = 0; f < frames; ++f) {
        const float t = static_cast<float>(f / clip.rate);
        // Key times are float32 and must increase: at high rates, very long takes run out of digits.
        if (f > 0 && !(t > block.values.back()))
            throw Error("frame " + std::to_string(f) + " at " + std::to_string(clip.rate) +
                        " Hz: glTF's 32-bit key times no longer tell frames apart; split the take");
        block.values.push_back(t);
    }

    struct Track {
        int joint;
        bool rotation;
        std::size_t byte_offset;
    };
    std::vector<Track> tracks;
    for (int j = 0; j < clip.joint_count(); ++j) {
        if (translation_moves(clip, j)) {
            tracks.push_back({j, false, block.byte_offset()});
            for (int f = 0; f < frames; ++f)
                for (int c = 0; c < 3; ++c) block.values.push_back(static_cast<float>(clip.translation(f, j)[c]));
        }
        tracks.push_back({j, true, block.byte_offset()});
        Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();  // w >= 0 at the first key
        for (int f = 0; f < frames; ++f) {
            const Eigen::Quaterniond q = same_hemisphere(clip.rotation(f, j).normalized(), previous);
            previous = q;
            for (int c = 0; c < 4; ++c) block.values.push_back(static_cast<float>(q.coeffs()[c]));  // x y z w
        }
    }

    const int view = buffer.add_view(block.values.data(), block.byte_offset(), 0, "animation");
    const int times = buffer.add_accessor(view, 0, kFloat, TINYGLTF_TYPE_SCALAR, frames);
    buffer.set_bounds(times, block.values.data(), frames, 1);

    tinygltf::Animation animation;
    animation.name = "take";
    tinygltf::Value::Object extras;
    extras["frame_rate"] = tinygltf::Value(clip.rate);
    extras["first_frame"] = tinygltf::Value(clip.first_frame);
    animation.extras = tinygltf::Value(extras);
    for (const Track& t : tracks) {
        tinygltf::AnimationSampler sampler;
        sampler.input = times;
        sampler.output = buffer.add_accessor(view, t.byte_offset, kFloat,
                                             t.rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, frames);
        sampler.interpolation = "LINEAR";
        animation.samplers.push_back(std::move(sampler));
        tinygltf::AnimationChannel channel;
        channel.sampler = static_cast<int>(animation.samplers.size() - 1);
        channel.target_node = t.joint;
        channel.target_path = t.rotation ? "rotation" : "translation";
        animation.channels.push_back(std::move(channel));
    }
    model.animations.push_back(std::move(animation));
}

template <typename T>
int add_attribute(BufferBuilder& buffer, const std::vector<T>& data, int component_type, int type,
                  const std::string& name) {
    const int view = buffer.add_view(data.data(), data.size() * sizeof(T), TINYGLTF_TARGET_ARRAY_BUFFER, name);
    return buffer.add_accessor(view, 0, component_type, type, data.size());
}

template <typename Index>
int add_indices(BufferBuilder& buffer, const std::vector<std::uint32_t>& indices, int component_type) {
    const std::vector<Index> narrow(indices.begin(), indices.end());
    const int view = buffer.add_view(narrow.data(), narrow.size() * sizeof(Index),
                                     TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, "indices");
    return buffer.add_accessor(view, 0, component_type, TINYGLTF_TYPE_SCALAR, narrow.size());
}

struct MeshLook {
    std::string name = "body";
    std::string material = "body";
    Eigen::Vector4f base_colour{0.80f, 0.62f, 0.48f, 1.0f};
};

// A material per distinct name and colour.
int add_material(tinygltf::Model& model, const MeshLook& look) {
    std::vector<double> colour(4);
    for (int c = 0; c < 4; ++c) {
        const float v = look.base_colour[c];
        colour[c] = std::isfinite(v) ? std::clamp(static_cast<double>(v), 0.0, 1.0) : 1.0;
    }
    for (std::size_t i = 0; i < model.materials.size(); ++i)
        if (model.materials[i].name == look.material && model.materials[i].pbrMetallicRoughness.baseColorFactor == colour)
            return static_cast<int>(i);
    tinygltf::Material material;
    material.name = look.material;
    material.pbrMetallicRoughness.baseColorFactor = colour;
    material.pbrMetallicRoughness.metallicFactor = 0.0;
    material.pbrMetallicRoughness.roughnessFactor = 0.7;
    if (colour[3] < 1.0) material.alphaMode = "BLEND";
    model.materials.push_back(std::move(material));
    return static_cast<int>(model.materials.size() - 1);
}

// One skinned triangle list with its material.
tinygltf::Primitive add_primitive(tinygltf::Model& model, BufferBuilder& buffer, const BodyMesh& body,
                                  std::size_t skin_joints, const MeshLook& look) {

    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    const int position = add_attribute(buffer, body.positions, kFloat, TINYGLTF_TYPE_VEC3, "positions");
    buffer.set_bounds(position, body.positions[0].data(), body.positions.size(), 3);
    primitive.attributes["POSITION"] = position;
    primitive.attributes["NORMAL"] = add_attribute(buffer, body.normals, kFloat, TINYGLTF_TYPE_VEC3, "normals");
    if (skin_joints <= 256) {
        std::vector<std::array<std::uint8_t, 4>> joints(body.joints.size());
        for (std::size_t i = 0; i < joints.size(); ++i)
            for (int k = 0; k < 4; ++k) joints[i][k] = static_cast<std::uint8_t>(body.joints[i][k]);
        primitive.attributes["JOINTS_0"] =
            add_attribute(buffer, joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, "joints");
    } else {
        primitive.attributes["JOINTS_0"] =
            add_attribute(buffer, body.joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, "joints");
    }
    primitive.attributes["WEIGHTS_0"] = add_attribute(buffer, body.weights, kFloat, TINYGLTF_TYPE_VEC4, "weights");
    // 0xFFFF is the primitive restart value, so 16-bit indices serve up to 65535 vertices.
    primitive.indices = body.vertex_count() <= 0xFFFF
                            ? add_indices<std::uint16_t>(buffer, body.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)
                            : add_indices<std::uint32_t>(buffer, body.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);

    primitive.material = add_material(model, look);
    return primitive;
}

// A mesh of `primitives` and its node (at the scene root: a skinned mesh ignores its node's
// transforms). Returns the node.
int add_mesh_node(tinygltf::Model& model, const std::string& name, std::vector<tinygltf::Primitive> primitives,
                  int skin, std::set<std::string>& names) {
    tinygltf::Mesh mesh;
    mesh.name = name;
    mesh.primitives = std::move(primitives);
    model.meshes.push_back(std::move(mesh));

    tinygltf::Node node;
    node.name = unique_name(name.empty() ? "mesh" : name, names);
    node.mesh = static_cast<int>(model.meshes.size() - 1);
    node.skin = skin;
    model.nodes.push_back(std::move(node));
    return static_cast<int>(model.nodes.size() - 1);
}

// The buffer's size, give or take alignment padding: keys (time, translation and rotation per
// joint), inverse bind matrices and the body's vertices and indices.
std::size_t expected_buffer_bytes(const Clip& clip, const std::vector<BodyMesh>& meshes) {
    const std::size_t frames = clip.frame_count(), joints = clip.joint_count();
    std::size_t bytes = 4 * frames * (1 + 7 * joints) + 64 * 2 * joints + 64;
    for (const BodyMesh& m : meshes) bytes += m.positions.size() * (12 + 12 + 8 + 16) + 4 * m.indices.size() + 64;
    return bytes;
}

tinygltf::Model build_model(const Clip& clip, const GltfWriteOptions& options) {
    clip.validate();
    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "huecap";
    // The character's own mesh replaces the simple body; either is skinned to the same joints.
    const CharacterMesh* character = options.mesh ? options.character : nullptr;
    std::vector<BodyMesh> meshes;
    std::vector<MeshLook> looks;
    if (character) {
        for (const CharacterMeshPart& part : character->parts) {
            if (part.indices.empty()) continue;
            meshes.push_back(pack_character_part(*character, part, clip.skeleton));
            looks.push_back({part.name, part.material.empty() ? part.name : part.material, part.base_colour});
        }
    } else {
        BodyMeshOptions body_options;
        body_options.style = options.mesh ? options.mesh_style : BodyMeshStyle::None;
        BodyMesh body = build_body_mesh(clip.skeleton, body_options);  // empty for None
        if (!body.empty()) {
            meshes.push_back(std::move(body));
            looks.emplace_back();
        }
    }
    BufferBuilder buffer(model, expected_buffer_bytes(clip, meshes));

    JointNodes joints = add_joint_nodes(model, clip.skeleton, options.end_sites);
    const int skin = add_skin(model, buffer, joints, inverse_bind_matrices(clip.skeleton, joints, character));
    add_animation(model, buffer, clip);

    tinygltf::Scene scene;
    scene.name = "huecap";
    scene.nodes.push_back(0);
    // Consecutive parts of one name (a file's mesh split by material) become one mesh with a
    // primitive per material, as engines show one object with several material slots.
    for (std::size_t i = 0; i < meshes.size();) {
        std::vector<tinygltf::Primitive> primitives;
        std::size_t end = i;
        for (; end < meshes.size() && looks[end].name == looks[i].name; ++end)
            primitives.push_back(add_primitive(model, buffer, meshes[end], joints.nodes.size(), looks[end]));
        scene.nodes.push_back(add_mesh_node(model, looks[i].name, std::move(primitives), skin, joints.names));
        i = end;
    }
    model.scenes.push_back(std::move(scene));
    model.defaultScene = 0;
    return model;
}

bool binary_from_extension(const std::filesystem::path& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".glb") return true;
    if (ext == ".gltf") return false;
    throw Error("cannot tell glTF from GLB by the name " + path.string() + ": expected .gltf or .glb");
}

void write_model(const tinygltf::Model& model, std::ostream& out, bool binary, bool pretty) {
    // GLB lengths are 32-bit; leave room for the JSON chunk.
    if (binary && model.buffers[0].data.size() > 0xF0000000u)
        throw Error("the take needs " + std::to_string(model.buffers[0].data.size()) +
                    " bytes of buffer, more than a GLB holds (4 GiB): split it");
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model, out, pretty, binary)) throw Error("glTF serialisation failed");
}

// An output stream's target that appends to a string: unlike std::ostringstream it can be
// reserved, and needs no copy at the end (large fresh allocations cost page faults).
class StringSink : public std::streambuf {
public:
    explicit StringSink(std::string& out) : out_(out) {}

protected:
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        out_.append(s, static_cast<std::size_t>(n));
        return n;
    }
    int_type overflow(int_type c) override {
        if (!traits_type::eq_int_type(c, traits_type::eof())) out_.push_back(traits_type::to_char_type(c));
        return traits_type::not_eof(c);
    }

private:
    std::string& out_;
};

}  // namespace

std::string gltf_to_bytes(const Clip& clip, const GltfWriteOptions& options) {
    const tinygltf::Model model = build_model(clip, options);
    std::string bytes;
    // Room for the buffer (base64 in .gltf) and the JSON, so the string never grows; not much
    // more either: untouched reserved pages made glibc return and re-fault them on every call
    // (10x slower on the CMU walk).
    const bool binary = options.binary.value_or(true);
    const std::size_t data = model.buffers[0].data.size();
    bytes.reserve((binary ? data : data / 3 * 4 + 4) + 64 * 1024 + 256 * model.accessors.size());
    StringSink sink(bytes);
    std::ostream out(&sink);
    write_model(model, out, binary, options.pretty);
    return bytes;
}

void write_gltf(const Clip& clip, const std::filesystem::path& path, const GltfWriteOptions& options) {
    const bool binary = options.binary ? *options.binary : binary_from_extension(path);
    const tinygltf::Model model = build_model(clip, options);
    AtomicFile file(path);
    write_model(model, file.stream(), binary, options.pretty);
    file.commit();
}

void write_gltf(const Clip& clip, const std::filesystem::path& path) { write_gltf(clip, path, GltfWriteOptions{}); }

}  // namespace huecap
