// Loads huecap-image-codecs.so (opencv_image_codecs.cpp) on first use. HUECAP_IMAGE_CODECS_BUILT
// and HUECAP_IMAGE_CODECS_INSTALLED (the module in the build tree and in the configured prefix)
// are defined for this file only (CMakeLists.txt).
#include "huecap/image_files.hpp"

#include <dlfcn.h>

#include <mutex>
#include <string>
#include <system_error>
#include <vector>

#include "huecap/error.hpp"
#include "huecap/install_layout.hpp"

namespace huecap {

namespace fs = std::filesystem;

namespace {

constexpr const char* kModule = "huecap-image-codecs.so";

using ReadFn = int (*)(const char*, int, cv::Mat*, char*, std::size_t);
using WriteFn = int (*)(const char*, const cv::Mat*, char*, std::size_t);

struct ImageCodecs {
    ReadFn read = nullptr;
    WriteFn write = nullptr;
    std::string problem;  // why they could not be loaded
};

// Where the module may be, in order: beside the running program (a build tree's programs, an
// installed libexec/huecap), the prefix the program runs from, the build tree, the configured prefix.
std::vector<fs::path> module_candidates() {
    std::vector<fs::path> places;
    if (const fs::path exe = running_executable(); !exe.empty()) places.push_back(exe.parent_path() / kModule);
    if (const fs::path prefix = install_prefix(); !prefix.empty()) places.push_back(prefix / "libexec" / "huecap" / kModule);
    places.emplace_back(HUECAP_IMAGE_CODECS_BUILT);
    places.emplace_back(HUECAP_IMAGE_CODECS_INSTALLED);
    return places;
}

const ImageCodecs& image_codecs() {
    static const ImageCodecs codecs = [] {
        ImageCodecs c;
        std::string looked;
        for (const fs::path& place : module_candidates()) {
            looked += (looked.empty() ? "" : ", ") + place.string();
            std::error_code ec;
            if (!fs::is_regular_file(place, ec)) continue;
            void* module = ::dlopen(place.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (!module) {
                const char* why = ::dlerror();
                c.problem = place.string() + " does not load: " + (why ? why : "unknown reason");
                return c;
            }
            c.read = reinterpret_cast<ReadFn>(::dlsym(module, "huecap_image_codecs_read"));
            c.write = reinterpret_cast<WriteFn>(::dlsym(module, "huecap_image_codecs_write"));
            if (!c.read || !c.write) c.problem = place.string() + " is not huecap's image module";
            return c;  // the module stays loaded for the rest of the process
        }
        c.problem = std::string("huecap's image module ") + kModule + " is missing (looked in " + looked +
                    "): reinstall huecap";
        return c;
    }();
    return codecs;
}

const ImageCodecs& loaded_codecs(const fs::path& file, const char* doing) {
    const ImageCodecs& c = image_codecs();
    if (!c.problem.empty()) throw Error(std::string("cannot ") + doing + " " + file.string() + ": " + c.problem);
    return c;
}

}  // namespace

cv::Mat read_image(const fs::path& file, ImageRead mode) {
    const ImageCodecs& codecs = loaded_codecs(file, "read");
    cv::Mat image;
    char error[512] = {};
    if (!codecs.read(file.c_str(), mode == ImageRead::grey ? 1 : 0, &image, error, sizeof error))
        throw Error("cannot decode image " + file.string() + (error[0] ? std::string(": ") + error : std::string()));
    return image;
}

void write_image(const fs::path& file, const cv::Mat& image) {
    const ImageCodecs& codecs = loaded_codecs(file, "write");
    char error[512] = {};
    if (!codecs.write(file.c_str(), &image, error, sizeof error))
        throw Error("cannot write " + file.string() + (error[0] ? std::string(": ") + error : std::string()));
}

}  // namespace huecap
