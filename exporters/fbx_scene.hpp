#pragma once
// The object graph of an FBX scene as huecap's FBX writer builds it: the Objects and Connections
// records, ids, and the count of each object type for the Definitions record. fbx_writer.cpp
// adds the skeleton and animation, fbx_character.cpp a skinned character.
#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "fbx_binary.hpp"

namespace huecap::export_detail {

inline constexpr double kCentimetresPerMetre = 100.0;
inline constexpr int kFbxModelVersion = 232;

enum FbxObjectType {
    kModel,
    kNodeAttribute,
    kGeometry,
    kMaterial,
    kTexture,
    kVideo,
    kDeformer,
    kPose,
    kAnimationStack,
    kAnimationLayer,
    kCurveNode,
    kCurve,
    kGlobalSettings,
    kObjectTypeCount
};
// Names of the types in the Definitions record, in the order of FbxObjectType.
inline const std::array<const char*, kObjectTypeCount> kFbxObjectTypes{
    "Model", "NodeAttribute", "Geometry", "Material", "Texture", "Video", "Deformer", "Pose", "AnimationStack", "AnimationLayer",
    "AnimationCurveNode", "AnimationCurve", "GlobalSettings"};

struct FbxScene {
    std::int64_t next_id = 1000000;
    FbxNode objects{"Objects"};
    FbxNode connections{"Connections"};
    std::array<int, kObjectTypeCount> counts{};

    std::int64_t id() { return next_id++; }
    // A new object record of `type`, counted for the Definitions.
    FbxNode& add_object(FbxObjectType type) {
        ++counts[type];
        return objects.add_child(kFbxObjectTypes[type]);
    }
    void connect(std::int64_t child, std::int64_t parent) {
        connections.add_child("C").add_string("OO").add_int64(child).add_int64(parent);
    }
    void connect_property(std::int64_t child, std::int64_t parent, const std::string& property_name) {
        connections.add_child("C").add_string("OP").add_int64(child).add_int64(parent).add_string(property_name);
    }
};

// One Properties70 "P" record: name, type, label, flags; the caller appends the values.
inline FbxNode& fbx_property(FbxNode& props, const std::string& name, const std::string& type, const std::string& label,
                             const std::string& flags = "") {
    return props.add_child("P").add_string(name).add_string(type).add_string(label).add_string(flags);
}

inline void fbx_vector_property(FbxNode& props, const std::string& name, const Eigen::Vector3d& v,
                                const std::string& flags) {
    fbx_property(props, name, name, "", flags).add_double(v.x()).add_double(v.y()).add_double(v.z());
}

}  // namespace huecap::export_detail
