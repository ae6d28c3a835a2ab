#pragma once
// Reading back what the glTF writer wrote, independently of it: tinygltf parses the file, and
// these helpers decode accessors and evaluate the node hierarchy at an animation key.
#include <tiny_gltf.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sstream>

#include "huecap/atomic_file.hpp"
#include "support/test_support.hpp"

namespace huecap::test {

inline tinygltf::Model parse_gltf_bytes(const std::string& bytes, bool binary) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    const bool ok =
        binary ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                             reinterpret_cast<const unsigned char*>(bytes.data()),
                                             static_cast<unsigned>(bytes.size()))
               : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                            static_cast<unsigned>(bytes.size()), "");
    EXPECT_TRUE(ok) << err;
    EXPECT_TRUE(warn.empty()) << warn;
    return model;
}

inline tinygltf::Model parse_gltf_file(const std::filesystem::path& path) {
    return parse_gltf_bytes(read_file(path), path.extension() == ".glb");
}

inline int component_size(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        default: return 4;
    }
}

// All components of an accessor as doubles (tightly packed or strided views).
inline std::vector<double> accessor_values(const tinygltf::Model& model, int index) {
    const tinygltf::Accessor& a = model.accessors.at(index);
    const tinygltf::BufferView& v = model.bufferViews.at(a.bufferView);
    const auto& data = model.buffers.at(v.buffer).data;
    const int n = tinygltf::GetNumComponentsInType(a.type);
    const int size = component_size(a.componentType);
    const std::size_t stride = v.byteStride ? v.byteStride : static_cast<std::size_t>(n * size);
    std::vector<double> out;
    out.reserve(a.count * n);
    for (std::size_t i = 0; i < a.count; ++i)
        for (int c = 0; c < n; ++c) {
            const std::size_t at = v.byteOffset + a.byteOffset + i * stride + c * size;
            EXPECT_LE(at + size, data.size());
            if (at + size > data.size()) return out;
            const unsigned char* p = data.data() + at;
            switch (a.componentType) {
                case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); out.push_back(f); break; }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: out.push_back(*p); break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t s; std::memcpy(&s, p, 2); out.push_back(s); break; }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t u; std::memcpy(&u, p, 4); out.push_back(u); break; }
                default: ADD_FAILURE() << "unexpected component type " << a.componentType; return out;
            }
        }
    return out;
}

// A node's static local transform (TRS or matrix).
inline Eigen::Affine3d node_local(const tinygltf::Node& node) {
    Eigen::Affine3d m = Eigen::Affine3d::Identity();
    if (node.matrix.size() == 16) {
        for (int i = 0; i < 16; ++i) m.matrix()(i % 4, i / 4) = node.matrix[i];
        return m;
    }
    if (node.translation.size() == 3)
        m.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4)
        m.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
    if (node.scale.size() == 3) m.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
    return m;
}

inline std::vector<int> node_parents(const tinygltf::Model& model) {
    std::vector<int> parent(model.nodes.size(), -1);
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
        for (int c : model.nodes[i].children) parent.at(c) = static_cast<int>(i);
    return parent;
}

// World transforms of every node with the animation's values at key `key` (nullptr: rest).
inline std::vector<Eigen::Affine3d> node_world(const tinygltf::Model& model, const tinygltf::Animation* animation,
                                               int key) {
    const std::size_t n = model.nodes.size();
    std::vector<Eigen::Vector3d> t(n), s(n, Eigen::Vector3d::Ones());
    std::vector<Eigen::Quaterniond> r(n, Eigen::Quaterniond::Identity());
    for (std::size_t i = 0; i < n; ++i) {
        const auto& node = model.nodes[i];
        t[i] = node.translation.size() == 3 ? Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2])
                                            : Eigen::Vector3d::Zero();
        if (node.rotation.size() == 4)
            r[i] = Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        if (node.scale.size() == 3) s[i] = Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]);
    }
    if (animation)
        for (const auto& channel : animation->channels) {
            const auto values = accessor_values(model, animation->samplers.at(channel.sampler).output);
            const int i = channel.target_node;
            if (channel.target_path == "translation")
                t[i] = Eigen::Vector3d(values.at(3 * key), values.at(3 * key + 1), values.at(3 * key + 2));
            else if (channel.target_path == "rotation")
                r[i] = Eigen::Quaterniond(values.at(4 * key + 3), values.at(4 * key), values.at(4 * key + 1),
                                          values.at(4 * key + 2));
            else if (channel.target_path == "scale")
                s[i] = Eigen::Vector3d(values.at(3 * key), values.at(3 * key + 1), values.at(3 * key + 2));
        }
    const auto parent = node_parents(model);
    std::vector<Eigen::Affine3d> world(n);
    std::vector<bool> done(n, false);
    // Parents may come after children in general glTF: resolve by walking up.
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<int> chain;
        for (int k = static_cast<int>(i); k >= 0 && !done[k]; k = parent[k]) chain.push_back(k);
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
            const int k = *it;
            Eigen::Affine3d local = Eigen::Affine3d::Identity();
            if (model.nodes[k].matrix.size() == 16)
                local = node_local(model.nodes[k]);
            else {
                local.translate(t[k]);
                local.rotate(r[k].normalized());
                local.scale(s[k]);
            }
            world[k] = parent[k] >= 0 ? world[parent[k]] * local : local;
            done[k] = true;
        }
    }
    return world;
}

inline int find_node(const tinygltf::Model& model, const std::string& name) {
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
        if (model.nodes[i].name == name) return static_cast<int>(i);
    return -1;
}

struct ValidatorReport {
    int errors = -1, warnings = -1, infos = -1;
    std::vector<std::string> messages;  // "CODE at POINTER: message"
};

// The Khronos validator (scripts/validate_gltf.mjs) on each file, by file name.
inline std::map<std::string, ValidatorReport> run_validator(const std::vector<std::filesystem::path>& files) {
    std::string cmd = "node " + shell_quote((scripts_dir() / "validate_gltf.mjs").string());
    for (const auto& f : files) cmd += " " + shell_quote(f.string());
    const auto result = run_command(cmd);
    std::map<std::string, ValidatorReport> out;
    std::istringstream lines(result.output);
    std::string line;
    while (std::getline(lines, line)) {
        if (line.empty() || line.front() != '{') continue;
        const auto j = nlohmann::json::parse(line, nullptr, false);
        if (j.is_discarded() || !j.contains("numErrors")) continue;
        ValidatorReport r{j["numErrors"], j["numWarnings"], j["numInfos"], {}};
        for (const auto& m : j["messages"])
            r.messages.push_back(m["code"].get<std::string>() + " at " + (m["pointer"].is_string() ? m["pointer"].get<std::string>() : "") +
                                 ": " + m["message"].get<std::string>());
        out[std::filesystem::path(j["file"].get<std::string>()).filename().string()] = r;
    }
    EXPECT_EQ(out.size(), files.size()) << "validator output:\n" << result.output;
    return out;
}

inline std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& m : v) s += "  " + m + "\n";
    return s;
}

}  // namespace huecap::test
