// rig.json: reading and writing the versioned rig file.
#include <climits>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "huecap/stereo/rig.hpp"

namespace huecap {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "huecap-rig";

json matrix_json(const Eigen::MatrixXd& m) {
    json rows = json::array();
    for (int r = 0; r < m.rows(); ++r) {
        json row = json::array();
        for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
        rows.push_back(row);
    }
    return rows;
}

json vector_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// Reads with the key path in every message, so a user can find what to fix.
class Reader {
public:
    explicit Reader(std::string source) : source_(std::move(source)) {}

    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        throw ParseError(source_, key.empty() ? "" : "key '" + key + "'", what);
    }

    const json& member(const json& obj, const std::string& parent, const char* name) const {
        const std::string key = parent.empty() ? name : parent + "." + name;
        if (!obj.is_object()) fail(parent, "expected an object");
        const auto it = obj.find(name);
        if (it == obj.end()) fail(key, "missing");
        return *it;
    }

    double number(const json& obj, const std::string& parent, const char* name) const {
        const json& v = member(obj, parent, name);
        if (!v.is_number()) fail(join(parent, name), "expected a number");
        const double d = v.get<double>();
        if (!std::isfinite(d)) fail(join(parent, name), "expected a finite number");
        return d;
    }

    int integer(const json& obj, const std::string& parent, const char* name) const {
        const json& v = member(obj, parent, name);
        if (!v.is_number_integer()) fail(join(parent, name), "expected an integer");
        // get<int>() would wrap 4294967297 round to 1.
        const bool fits = v.is_number_unsigned() ? v.get<std::uint64_t>() <= INT_MAX
                                                 : v.get<std::int64_t>() >= INT_MIN && v.get<std::int64_t>() <= INT_MAX;
        if (!fits) fail(join(parent, name), "expected an integer, found " + v.dump() + ", out of range");
        return v.get<int>();
    }

    // An image size: positive, and small enough for the rectification maps (four floats per
    // pixel and camera) to fit in memory; 8K video is 33 megapixels.
    cv::Size image_size(const json& obj, const std::string& parent) const {
        constexpr int kMaxSide = 16384;
        constexpr long long kMaxPixels = 1LL << 26;
        const int width = integer(obj, parent, "width"), height = integer(obj, parent, "height");
        if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide ||
            static_cast<long long>(width) * height > kMaxPixels)
            fail(join(parent, "width"), "expected an image size from 1x1 to " + std::to_string(kMaxSide) + " pixels a side and " +
                                            std::to_string(kMaxPixels >> 20) + " megapixels, found " +
                                            std::to_string(width) + "x" + std::to_string(height));
        return {width, height};
    }

    std::vector<double> numbers(const json& v, const std::string& key) const {
        if (!v.is_array()) fail(key, "expected an array of numbers");
        std::vector<double> out;
        for (const json& x : v) {
            if (!x.is_number()) fail(key, "expected an array of numbers");
            out.push_back(x.get<double>());
        }
        return out;
    }

    Eigen::MatrixXd matrix(const json& obj, const std::string& parent, const char* name, int rows, int cols) const {
        const std::string key = join(parent, name);
        const json& v = member(obj, parent, name);
        if (!v.is_array() || static_cast<int>(v.size()) != rows)
            fail(key, "expected " + std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers");
        Eigen::MatrixXd m(rows, cols);
        for (int r = 0; r < rows; ++r) {
            const std::vector<double> row = numbers(v[static_cast<std::size_t>(r)], key);
            if (static_cast<int>(row.size()) != cols)
                fail(key, "expected " + std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers");
            for (int c = 0; c < cols; ++c) m(r, c) = row[static_cast<std::size_t>(c)];
        }
        if (!m.allFinite()) fail(key, "expected finite numbers");
        return m;
    }

    Eigen::Vector3d vec3(const json& obj, const std::string& parent, const char* name) const {
        const std::string key = join(parent, name);
        const std::vector<double> v = numbers(member(obj, parent, name), key);
        if (v.size() != 3) fail(key, "expected 3 numbers");
        const Eigen::Vector3d out(v[0], v[1], v[2]);
        if (!out.allFinite()) fail(key, "expected finite numbers");
        return out;
    }

    static std::string join(const std::string& parent, const char* name) {
        return parent.empty() ? std::string(name) : parent + "." + name;
    }

private:
    std::string source_;
};

CameraIntrinsics read_camera(const Reader& rd, const json& obj, const std::string& key) {
    CameraIntrinsics cam;
    cam.K = rd.matrix(obj, key, "K", 3, 3);
    cam.distortion = rd.numbers(rd.member(obj, key, "distortion"), key + ".distortion");
    return cam;
}

json camera_json(const CameraIntrinsics& cam) {
    return json{{"K", matrix_json(cam.K)}, {"distortion", cam.distortion}};
}

}  // namespace

std::string rig_to_json(const StereoRig& rig) {
    json j;
    j["format"] = kFormat;
    j["version"] = kRigFileVersion;
    if (rig.model() == StereoRig::Model::parallel) {
        const ParallelRigModel& m = rig.parallel_model();
        j["model"] = "parallel";
        j["parallel"] = {{"baseline_mm", m.baseline_mm},           {"focal_mm", m.focal_mm},
                         {"sensor_width_mm", m.sensor_width_mm},   {"sensor_height_mm", m.sensor_height_mm},
                         {"width", m.width},                        {"height", m.height}};
    } else {
        const CalibratedRigModel& m = rig.calibration();
        j["model"] = "calibrated";
        json c = {{"width", m.width},
                  {"height", m.height},
                  {"left", camera_json(m.left)},
                  {"right", camera_json(m.right)},
                  {"R", matrix_json(m.R)},
                  {"T_m", vector_json(m.T)}};
        if (std::isfinite(m.rms_px)) c["rms_px"] = m.rms_px;
        j["calibrated"] = c;
    }
    j["pose"] = {{"rotation", matrix_json(rig.pose.rotation)},
                 {"translation_m", vector_json(rig.pose.translation)}};
    // For people reading the file; ignored on load (recomputed from the model).
    j["derived"] = {{"baseline_m", rig.baseline_m()},
                    {"focal_px", rig.focal_px()},
                    {"disparity_sign", rig.disparity_sign()}};
    return j.dump(2) + "\n";
}

StereoRig rig_from_json(const std::string& text, const std::string& source_name) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        throw ParseError(source_name, at_byte(static_cast<long long>(e.byte)),
                         std::string("not valid JSON: ") + e.what());
    } catch (const json::exception& e) {  // a number beyond double range (1e400)
        throw ParseError(source_name, "", std::string("not valid JSON: ") + e.what());
    }
    const Reader rd(source_name);
    if (!j.is_object()) rd.fail("", "expected a JSON object (a huecap rig file)");
    const json& format = rd.member(j, "", "format");
    if (!format.is_string() || format.get<std::string>() != kFormat)
        rd.fail("format", std::string("expected \"") + kFormat + "\" (is this a huecap rig file?)");
    const int version = rd.integer(j, "", "version");
    if (version != kRigFileVersion)
        rd.fail("version", "version " + std::to_string(version) + " is not supported; this huecap reads version " +
                               std::to_string(kRigFileVersion));

    RigPose pose;
    if (j.contains("pose")) {
        const json& p = j["pose"];
        pose.rotation = rd.matrix(p, "pose", "rotation", 3, 3);
        pose.translation = rd.vec3(p, "pose", "translation_m");
    }
    const json& model = rd.member(j, "", "model");
    if (!model.is_string()) rd.fail("model", "expected \"parallel\" or \"calibrated\"");
    const std::string kind = model.get<std::string>();
    try {
        if (kind == "parallel") {
            const json& p = rd.member(j, "", "parallel");
            ParallelRigModel m;
            m.baseline_mm = rd.number(p, "parallel", "baseline_mm");
            m.focal_mm = rd.number(p, "parallel", "focal_mm");
            m.sensor_width_mm = rd.number(p, "parallel", "sensor_width_mm");
            m.sensor_height_mm = rd.number(p, "parallel", "sensor_height_mm");
            const cv::Size size = rd.image_size(p, "parallel");
            m.width = size.width;
            m.height = size.height;
            return StereoRig::parallel(m, pose);
        }
        if (kind == "calibrated") {
            const json& c = rd.member(j, "", "calibrated");
            CalibratedRigModel m;
            const cv::Size size = rd.image_size(c, "calibrated");
            m.width = size.width;
            m.height = size.height;
            m.left = read_camera(rd, rd.member(c, "calibrated", "left"), "calibrated.left");
            m.right = read_camera(rd, rd.member(c, "calibrated", "right"), "calibrated.right");
            m.R = rd.matrix(c, "calibrated", "R", 3, 3);
            m.T = rd.vec3(c, "calibrated", "T_m");
            if (c.contains("rms_px")) m.rms_px = rd.number(c, "calibrated", "rms_px");
            return StereoRig::calibrated(m, pose);
        }
    } catch (const ParseError&) {
        throw;
    } catch (const Error& e) {
        throw ParseError(source_name, "", e.what());
    } catch (const cv::Exception& e) {  // OpenCV's rectification refusing what the file holds
        throw ParseError(source_name, "calibrated", std::string("OpenCV cannot rectify this calibration: ") + e.what());
    }
    rd.fail("model", "expected \"parallel\" or \"calibrated\", found \"" + kind + "\"");
}

StereoRig load_rig(const std::filesystem::path& path) {
    return rig_from_json(read_file(path), path.string());
}

void save_rig(const StereoRig& rig, const std::filesystem::path& path) {
    write_file_atomically(path, rig_to_json(rig));
}

}  // namespace huecap
