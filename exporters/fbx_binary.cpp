#include "fbx_binary.hpp"

#include <zlib.h>

#include <cstring>

#include "huecap/error.hpp"

namespace huecap::export_detail {

namespace {

constexpr std::uint32_t kVersion = 7400;
constexpr std::size_t kNullRecordBytes = 13;  // three uint32 and a zero name length
constexpr std::size_t kLargestPlainArray = 128;  // bytes; larger arrays are compressed

template <typename T>
void append_le(std::string& out, T value) {
    // huecap builds for little-endian machines only (x86-64, arm64), as FBX stores its numbers.
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

template <typename T>
void patch_le(std::string& out, std::size_t at, T value) {
    std::memcpy(&out[at], &value, sizeof(T));
}

}  // namespace

FbxNode& FbxNode::add_bool(bool v) {
    properties_ += 'C';
    properties_ += static_cast<char>(v ? 1 : 0);
    ++property_count_;
    return *this;
}

FbxNode& FbxNode::add_int32(std::int32_t v) {
    properties_ += 'I';
    append_le(properties_, v);
    ++property_count_;
    return *this;
}

FbxNode& FbxNode::add_int64(std::int64_t v) {
    properties_ += 'L';
    append_le(properties_, v);
    ++property_count_;
    return *this;
}

FbxNode& FbxNode::add_double(double v) {
    properties_ += 'D';
    append_le(properties_, v);
    ++property_count_;
    return *this;
}

FbxNode& FbxNode::add_string(const std::string& v) {
    properties_ += 'S';
    append_le(properties_, static_cast<std::uint32_t>(v.size()));
    properties_ += v;
    ++property_count_;
    return *this;
}

FbxNode& FbxNode::add_raw(const std::string& v) {
    properties_ += 'R';
    append_le(properties_, static_cast<std::uint32_t>(v.size()));
    properties_ += v;
    ++property_count_;
    return *this;
}

void FbxNode::add_array(char type, const void* data, std::size_t count, std::size_t element_size) {
    const std::size_t bytes = count * element_size;
    if (count > 0xffffffffu || bytes > 0xffffffffu) throw Error("FBX array of " + std::to_string(count) + " values is too large");
    properties_ += type;
    append_le(properties_, static_cast<std::uint32_t>(count));
    if (bytes <= kLargestPlainArray) {
        append_le(properties_, std::uint32_t{0});
        append_le(properties_, static_cast<std::uint32_t>(bytes));
        properties_.append(static_cast<const char*>(data), bytes);
    } else {
        uLongf packed = compressBound(static_cast<uLong>(bytes));
        std::string buffer(packed, '\0');
        // Level 1, as Autodesk's converter and Blender use: most of the size for a fraction of the time.
        if (compress2(reinterpret_cast<Bytef*>(buffer.data()), &packed, static_cast<const Bytef*>(data),
                      static_cast<uLong>(bytes), 1) != Z_OK)
            throw Error("zlib could not compress an FBX array of " + std::to_string(bytes) + " bytes");
        append_le(properties_, std::uint32_t{1});
        append_le(properties_, static_cast<std::uint32_t>(packed));
        properties_.append(buffer.data(), packed);
    }
    ++property_count_;
}

FbxNode& FbxNode::add_int32_array(const std::vector<std::int32_t>& v) {
    add_array('i', v.data(), v.size(), sizeof(std::int32_t));
    return *this;
}
FbxNode& FbxNode::add_int64_array(const std::vector<std::int64_t>& v) {
    add_array('l', v.data(), v.size(), sizeof(std::int64_t));
    return *this;
}
FbxNode& FbxNode::add_float_array(const std::vector<float>& v) {
    add_array('f', v.data(), v.size(), sizeof(float));
    return *this;
}
FbxNode& FbxNode::add_double_array(const std::vector<double>& v) {
    add_array('d', v.data(), v.size(), sizeof(double));
    return *this;
}

FbxNode& FbxNode::add_child(const std::string& name) {
    children_.emplace_back(name);
    return children_.back();
}

void FbxNode::serialise(std::string& out, bool is_last) const {
    if (name_.size() > 255) throw Error("FBX record name '" + name_ + "' is longer than 255 bytes");
    const std::size_t start = out.size();
    append_le(out, std::uint32_t{0});  // end offset, patched below
    append_le(out, property_count_);
    append_le(out, static_cast<std::uint32_t>(properties_.size()));
    out += static_cast<char>(name_.size());
    out += name_;
    out += properties_;
    if (!children_.empty()) {
        for (std::size_t i = 0; i < children_.size(); ++i) children_[i].serialise(out, i + 1 == children_.size());
        out.append(kNullRecordBytes, '\0');
    } else if ((property_count_ == 0 || name_ == "AnimationStack" || name_ == "AnimationLayer") && !is_last) {
        // Where Autodesk's converter closes an empty nested list too (readers accept both).
        out.append(kNullRecordBytes, '\0');
    }
    if (out.size() > 0xffffffffu) throw Error("the FBX file would pass 4 GB, which version 7400 cannot address");
    patch_le(out, start, static_cast<std::uint32_t>(out.size()));
}

std::string serialise_fbx(const std::vector<FbxNode>& top_level) {
    std::string out("Kaydara FBX Binary  \x00\x1a\x00", 23);
    append_le(out, kVersion);
    for (std::size_t i = 0; i < top_level.size(); ++i) top_level[i].serialise(out, i + 1 == top_level.size());
    out.append(kNullRecordBytes, '\0');
    // Footer: an id that matches FileId and CreationTime, padding to 16 bytes, the version,
    // 120 zero bytes and a fixed closing magic.
    out += std::string("\xfa\xbc\xab\x09\xd0\xc8\xd4\x66\xb1\x76\xfb\x83\x1c\xf7\x26\x7e", 16);
    out.append(4, '\0');
    std::size_t pad = ((out.size() + 15) & ~std::size_t{15}) - out.size();
    out.append(pad == 0 ? 16 : pad, '\0');
    append_le(out, kVersion);
    out.append(120, '\0');
    out += std::string("\xf8\x5a\x8c\x6a\xde\xf5\xd9\x7e\xec\xe9\x0c\xe3\x75\x8f\x29\x0b", 16);
    return out;
}

std::string fbx_name_class(const std::string& name, const std::string& cls) {
    return name + std::string("\x00\x01", 2) + cls;
}

std::string fbx_file_id() {
    return std::string("\x28\xb3\x2a\xeb\xb6\x24\xcc\xc2\xbf\xc8\xb0\x2a\xa9\x2b\xfc\xf1", 16);
}

std::string fbx_creation_time() { return "1970-01-01 10:00:00:000"; }

}  // namespace huecap::export_detail
