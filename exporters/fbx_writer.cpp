#include "huecap/exporters/fbx_writer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <set>

#include "fbx_binary.hpp"
#include "fbx_character.hpp"
#include "fbx_scene.hpp"
#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/rotation.hpp"

namespace huecap {

using export_detail::FbxNode;
using export_detail::fbx_name_class;
using namespace export_detail;

namespace {

// Linear keys with FBX's default tangent flags, as Autodesk's tools and Blender write them.
constexpr std::int32_t kLinearKeyFlags = (1 << 2) | (1 << 8) | (1 << 13) | (1 << 14);
const std::string kTakeName = "Take";

std::int64_t fbx_time(int frame, double rate) {
    return static_cast<std::int64_t>(std::llround(frame / rate * static_cast<double>(export_detail::kFbxTicksPerSecond)));
}

// The rotation of every frame of one joint as Euler degrees about X, Y and Z in the joint's own
// order, each frame the equivalent nearest the previous one.
std::vector<Eigen::Vector3d> euler_track(const Clip& clip, int joint, const RotationOrder& order) {
    std::vector<Eigen::Vector3d> out(clip.frame_count());
    Eigen::Vector3d previous = Eigen::Vector3d::Zero();
    for (int f = 0; f < clip.frame_count(); ++f) {
        Eigen::Vector3d angles = quaternion_to_euler(order, clip.rotation(f, joint).normalized());
        if (f > 0) angles = nearest_equivalent_euler(angles, previous);
        previous = angles;
        for (int k = 0; k < 3; ++k) out[f][static_cast<int>(order[k])] = angles[k];
    }
    return out;
}

// A LimbNode model and its node attribute; returns the model's id. `order`: the order its
// rotation curves compose in (nullopt for a joint without them: End Sites).
std::int64_t add_limb(FbxScene& s, const std::string& name, const Eigen::Vector3d& rest_cm, std::int64_t parent,
                      bool translation_animated, bool rotation_animated, const std::optional<RotationOrder>& order) {
    const std::int64_t attribute = s.id(), model = s.id();
    FbxNode& attr = s.add_object(kNodeAttribute);
    attr.add_int64(attribute).add_string(fbx_name_class(name, "NodeAttribute")).add_string("LimbNode");
    fbx_property(attr.add_child("Properties70"), "Size", "double", "Number").add_double(1.0);
    attr.add_child("TypeFlags").add_string("Skeleton");

    FbxNode& m = s.add_object(kModel);
    m.add_int64(model).add_string(fbx_name_class(name, "Model")).add_string("LimbNode");
    m.add_child("Version").add_int32(kFbxModelVersion);
    FbxNode& props = m.add_child("Properties70");
    fbx_vector_property(props, "Lcl Translation", rest_cm, translation_animated ? "A+" : "A");
    fbx_vector_property(props, "Lcl Rotation", Eigen::Vector3d::Zero(), rotation_animated ? "A+" : "A");
    fbx_vector_property(props, "Lcl Scaling", Eigen::Vector3d::Ones(), "A");
    fbx_property(props, "DefaultAttributeIndex", "int", "Integer").add_int32(0);
    fbx_property(props, "InheritType", "enum", "").add_int32(1);  // eInheritRSrs: scale does not shear children
    if (order) {
        // Blender's importer reads RotationOrder only when RotationActive is set.
        fbx_property(props, "RotationActive", "bool", "").add_int32(1);
        fbx_property(props, "RotationOrder", "enum", "").add_int32(fbx_rotation_order(*order));
    }
    m.add_child("MultiLayer").add_int32(0);
    m.add_child("MultiTake").add_int32(0);
    m.add_child("Shading").add_bool(true);
    m.add_child("Culling").add_string("CullingOff");

    s.connect(attribute, model);
    s.connect(model, parent);
    return model;
}

// One curve node ("T" or "R") on a model's property, with an X, Y and Z curve keyed every frame.
// `key_times`: the KeyTime record every curve shares, compressed once per file (it was half of
// the bytes zlib compressed).
void add_curves(FbxScene& s, std::int64_t layer, std::int64_t model, const std::string& node_name,
                const std::string& model_property, const std::vector<Eigen::Vector3d>& values,
                const FbxNode& key_times) {
    const std::int64_t node_id = s.id();
    FbxNode& node = s.add_object(kCurveNode);
    node.add_int64(node_id).add_string(fbx_name_class(node_name, "AnimCurveNode")).add_string("");
    FbxNode& props = node.add_child("Properties70");
    static const char* const kAxes[3] = {"X", "Y", "Z"};
    for (int k = 0; k < 3; ++k) fbx_property(props, std::string("d|") + kAxes[k], "Number", "", "A").add_double(values[0][k]);
    s.connect(node_id, layer);
    s.connect_property(node_id, model, model_property);

    for (int k = 0; k < 3; ++k) {
        const std::int64_t curve_id = s.id();
        std::vector<float> keys(values.size());
        for (std::size_t f = 0; f < values.size(); ++f) keys[f] = static_cast<float>(values[f][k]);
        FbxNode& curve = s.add_object(kCurve);
        curve.add_int64(curve_id).add_string(fbx_name_class("", "AnimCurve")).add_string("");
        curve.add_child("Default").add_double(values[0][k]);
        curve.add_child("KeyVer").add_int32(4008);
        curve.add_child("KeyTime") = key_times;
        curve.add_child("KeyValueFloat").add_float_array(keys);
        curve.add_child("KeyAttrFlags").add_int32_array({kLinearKeyFlags});
        curve.add_child("KeyAttrDataFloat").add_float_array({0.0f, 0.0f, 0.0f, 0.0f});
        curve.add_child("KeyAttrRefCount").add_int32_array({static_cast<std::int32_t>(values.size())});
        s.connect_property(curve_id, node_id, std::string("d|") + kAxes[k]);
    }
}

FbxNode header_extension() {
    FbxNode h("FBXHeaderExtension");
    h.add_child("FBXHeaderVersion").add_int32(1003);
    h.add_child("FBXVersion").add_int32(7400);
    h.add_child("EncryptionType").add_int32(0);
    // Fixed, so that the same take always gives the same bytes (and the footer's id matches).
    FbxNode& stamp = h.add_child("CreationTimeStamp");
    stamp.add_child("Version").add_int32(1000);
    for (const auto& [field, value] : {std::pair{"Year", 1970}, {"Month", 1}, {"Day", 1}, {"Hour", 10},
                                       {"Minute", 0}, {"Second", 0}, {"Millisecond", 0}})
        stamp.add_child(field).add_int32(value);
    h.add_child("Creator").add_string("huecap");
    FbxNode& info = h.add_child("SceneInfo");
    info.add_string(fbx_name_class("GlobalInfo", "SceneInfo")).add_string("UserData");
    info.add_child("Type").add_string("UserData");
    info.add_child("Version").add_int32(100);
    FbxNode& meta = info.add_child("MetaData");
    meta.add_child("Version").add_int32(100);
    for (const char* field : {"Title", "Subject", "Author", "Keywords", "Revision", "Comment"})
        meta.add_child(field).add_string("");
    FbxNode& props = info.add_child("Properties70");
    fbx_property(props, "Original|ApplicationVendor", "KString", "").add_string("huecap");
    fbx_property(props, "Original|ApplicationName", "KString", "").add_string("huecap");
    return h;
}

FbxNode global_settings(const Clip& clip) {
    FbxNode g("GlobalSettings");
    g.add_child("Version").add_int32(1000);
    FbxNode& props = g.add_child("Properties70");
    // Y up, +Z front, +X side: huecap's own axes, so no conversion.
    for (const auto& [name, value] : {std::pair{"UpAxis", 1}, {"UpAxisSign", 1}, {"FrontAxis", 2}, {"FrontAxisSign", 1},
                                      {"CoordAxis", 0}, {"CoordAxisSign", 1}, {"OriginalUpAxis", 1},
                                      {"OriginalUpAxisSign", 1}})
        fbx_property(props, name, "int", "Integer").add_int32(value);
    fbx_property(props, "UnitScaleFactor", "double", "Number").add_double(1.0);  // centimetres
    fbx_property(props, "OriginalUnitScaleFactor", "double", "Number").add_double(1.0);
    fbx_property(props, "AmbientColor", "ColorRGB", "Color").add_double(0).add_double(0).add_double(0);
    fbx_property(props, "DefaultCamera", "KString", "").add_string("Producer Perspective");
    const double rate = fbx_frame_rate(clip.rate > 0 ? clip.rate : 30.0);
    fbx_property(props, "TimeMode", "enum", "").add_int32(fbx_time_mode(rate));
    fbx_property(props, "TimeSpanStart", "KTime", "Time").add_int64(0);
    fbx_property(props, "TimeSpanStop", "KTime", "Time").add_int64(fbx_time(std::max(clip.frame_count() - 1, 0), rate));
    fbx_property(props, "CustomFrameRate", "double", "Number").add_double(rate);
    return g;
}

FbxNode documents(std::int64_t id) {
    FbxNode d("Documents");
    d.add_child("Count").add_int32(1);
    FbxNode& doc = d.add_child("Document");
    doc.add_int64(id).add_string("Scene").add_string("Scene");
    FbxNode& props = doc.add_child("Properties70");
    fbx_property(props, "SourceObject", "object", "");
    fbx_property(props, "ActiveAnimStackName", "KString", "").add_string(kTakeName);
    doc.add_child("RootNode").add_int64(0);
    return d;
}

FbxNode definitions(const FbxScene& s) {
    FbxNode d("Definitions");
    d.add_child("Version").add_int32(100);
    int total = 0;
    for (int c : s.counts) total += c;
    d.add_child("Count").add_int32(total);
    for (std::size_t t = 0; t < kFbxObjectTypes.size(); ++t) {
        if (s.counts[t] == 0) continue;
        FbxNode& type = d.add_child("ObjectType");
        type.add_string(kFbxObjectTypes[t]);
        type.add_child("Count").add_int32(s.counts[t]);
    }
    return d;
}

FbxNode takes(const Clip& clip) {
    FbxNode t("Takes");
    t.add_child("Current").add_string(kTakeName);
    if (clip.frame_count() == 0) return t;
    const std::int64_t stop = fbx_time(clip.frame_count() - 1, fbx_frame_rate(clip.rate));
    FbxNode& take = t.add_child("Take");
    take.add_string(kTakeName);
    take.add_child("FileName").add_string(kTakeName + ".tak");
    take.add_child("LocalTime").add_int64(0).add_int64(stop);
    take.add_child("ReferenceTime").add_int64(0).add_int64(stop);
    return t;
}

}  // namespace

namespace {

// FBX's EMode values for the rates it names; the first match wins (29.97 is NTSC full frame).
const std::pair<double, int> kTimeModes[] = {
    {120.0, 1}, {100.0, 2}, {60.0, 3}, {50.0, 4}, {48.0, 5}, {30.0, 6}, {30.0 / 1.001, 9}, {25.0, 10},
    {24.0, 11}, {24.0 / 1.001, 13}, {96.0, 15}, {72.0, 16}, {60.0 / 1.001, 17}, {120.0 / 1.001, 18}};
constexpr int kCustomTimeMode = 14;
// BVH frame times carry about six digits (0.0333333 s is 30.00003 frames/s): that is still 30.
constexpr double kSameRate = 1e-5;

}  // namespace

int fbx_rotation_order(const RotationOrder& order) {
    // FBX names the axes in the order they apply to a vector (eEulerXYZ: R = Rz Ry Rx), huecap's
    // order in the order of the product (R = R(order[0]) R(order[1]) R(order[2])): reversed.
    static const std::pair<const char*, int> kOrders[] = {{"XYZ", 0}, {"XZY", 1}, {"YZX", 2},
                                                          {"YXZ", 3}, {"ZXY", 4}, {"ZYX", 5}};
    const std::string applied{axis_letter(order[2]), axis_letter(order[1]), axis_letter(order[0])};
    for (const auto& [name, value] : kOrders)
        if (applied == name) return value;
    throw Error("rotation order " + order_name(order) + " repeats an axis: FBX has no such Euler order");
}

int fbx_time_mode(double rate) {
    for (const auto& [r, mode] : kTimeModes)
        if (std::abs(rate - r) <= kSameRate * r) return mode;
    return kCustomTimeMode;
}

double fbx_frame_rate(double rate) {
    for (const auto& [r, mode] : kTimeModes)
        if (std::abs(rate - r) <= kSameRate * r) return r;
    return rate;
}

std::string fbx_to_bytes(const Clip& clip, const FbxWriteOptions& options) {
    clip.validate();
    const Skeleton& skel = clip.skeleton;
    const int frames = clip.frame_count();
    const double rate = frames > 0 ? fbx_frame_rate(clip.rate) : 0.0;
    FbxScene s;
    const std::int64_t document = s.id();

    std::int64_t stack = 0, layer = 0;
    if (frames > 0) {
        stack = s.id();
        layer = s.id();
        const std::int64_t stop = fbx_time(frames - 1, rate);
        FbxNode& st = s.add_object(kAnimationStack);
        st.add_int64(stack).add_string(fbx_name_class(kTakeName, "AnimStack")).add_string("");
        FbxNode& props = st.add_child("Properties70");
        for (const char* name : {"LocalStart", "ReferenceStart"}) fbx_property(props, name, "KTime", "Time").add_int64(0);
        for (const char* name : {"LocalStop", "ReferenceStop"}) fbx_property(props, name, "KTime", "Time").add_int64(stop);
        FbxNode& la = s.add_object(kAnimationLayer);
        la.add_int64(layer).add_string(fbx_name_class(kTakeName, "AnimLayer")).add_string("");
        s.connect(layer, stack);
    }

    std::vector<std::int64_t> times(frames);
    for (int f = 0; f < frames; ++f) times[f] = fbx_time(f, rate);
    FbxNode key_times("KeyTime");
    key_times.add_int64_array(times);

    std::set<std::string> names;
    for (const Joint& j : skel.joints) names.insert(j.name);
    std::vector<std::int64_t> model(skel.joint_count());
    for (int j = 0; j < skel.joint_count(); ++j) {
        const Joint& joint = skel.joints[j];
        const bool moves = frames > 0 && translation_moves(clip, j);
        const RotationOrder order = joint.rotation_order();
        model[j] = add_limb(s, joint.name, kCentimetresPerMetre * joint.offset,
                            joint.parent == kNoParent ? 0 : model[joint.parent], moves, frames > 0, order);
        if (frames > 0) {
            add_curves(s, layer, model[j], "R", "Lcl Rotation", euler_track(clip, j, order), key_times);
            if (moves) {
                std::vector<Eigen::Vector3d> t(frames);
                for (int f = 0; f < frames; ++f) t[f] = kCentimetresPerMetre * clip.translation(f, j);
                add_curves(s, layer, model[j], "T", "Lcl Translation", t, key_times);
            }
        }
        if (options.end_sites && joint.end_site) {
            std::string name = joint.name + "_End";
            for (int k = 1; names.count(name); ++k) name = joint.name + "_End" + std::to_string(k);
            names.insert(name);
            add_limb(s, name, kCentimetresPerMetre * *joint.end_site, model[j], false, false, std::nullopt);
        }
    }
    if (options.character) add_fbx_character(s, *options.character, skel, model);
    s.counts[kGlobalSettings] = 1;

    std::vector<FbxNode> top;
    top.push_back(header_extension());
    top.emplace_back("FileId").add_raw(export_detail::fbx_file_id());
    top.emplace_back("CreationTime").add_string(export_detail::fbx_creation_time());
    top.emplace_back("Creator").add_string("huecap");
    top.push_back(global_settings(clip));
    top.push_back(documents(document));
    top.emplace_back("References");
    top.push_back(definitions(s));
    top.push_back(std::move(s.objects));
    top.push_back(std::move(s.connections));
    top.push_back(takes(clip));
    return export_detail::serialise_fbx(top);
}

void write_fbx(const Clip& clip, const std::filesystem::path& path, const FbxWriteOptions& options) {
    write_file_atomically(path, fbx_to_bytes(clip, options));
}

}  // namespace huecap
