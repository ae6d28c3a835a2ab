#pragma once
// The binary FBX container (version 7400), as Autodesk's converter and Blender write it: a
// header, a tree of node records (name, typed properties, nested records, a 13-byte null record
// closing each nested list) with absolute end offsets, and the fixed footer. Arrays larger than
// 128 bytes are zlib-compressed. This file knows the container only; fbx_writer.cpp fills it.
#include <cstdint>
#include <string>
#include <vector>

namespace huecap::export_detail {

class FbxNode {
public:
    explicit FbxNode(std::string name) : name_(std::move(name)) {}

    // Properties, in order; each returns *this so a record reads as one line.
    FbxNode& add_bool(bool v);                 // 'C'
    FbxNode& add_int32(std::int32_t v);        // 'I'
    FbxNode& add_int64(std::int64_t v);        // 'L'
    FbxNode& add_double(double v);             // 'D'
    FbxNode& add_string(const std::string& v); // 'S' (may hold the "\x00\x01" name/class separator)
    FbxNode& add_raw(const std::string& v);    // 'R'
    FbxNode& add_int32_array(const std::vector<std::int32_t>& v);  // 'i'
    FbxNode& add_int64_array(const std::vector<std::int64_t>& v);  // 'l'
    FbxNode& add_float_array(const std::vector<float>& v);         // 'f'
    FbxNode& add_double_array(const std::vector<double>& v);       // 'd'

    // A nested record; the reference stays valid until the next add_child on this node.
    FbxNode& add_child(const std::string& name);
    const std::string& name() const { return name_; }
    const std::vector<FbxNode>& children() const { return children_; }

    // Appends this record (and its nested ones) at byte offset out.size() of the file.
    void serialise(std::string& out, bool is_last) const;

private:
    void add_array(char type, const void* data, std::size_t count, std::size_t element_size);

    std::string name_;
    std::uint32_t property_count_ = 0;
    std::string properties_;  // encoded: type byte + payload, each
    std::vector<FbxNode> children_;
};

// The whole file: header, the top-level records, the closing null record and the footer.
std::string serialise_fbx(const std::vector<FbxNode>& top_level);

// "name\x00\x01class", the way FBX stores an object's name with its class.
std::string fbx_name_class(const std::string& name, const std::string& cls);

// FBX time: 46186158000 ticks per second.
inline constexpr std::int64_t kFbxTicksPerSecond = 46186158000LL;

// The fixed values the file's footer is checked against (FileId, CreationTime).
std::string fbx_file_id();
std::string fbx_creation_time();

}  // namespace huecap::export_detail
