// The one data-folder lookup. HUECAP_SOURCE_DIR is defined for this file only (CMakeLists.txt),
// so no other object depends on where the source tree is.
#include "huecap/data_folder.hpp"

#include <cstdlib>
#include <system_error>

namespace huecap {
namespace fs = std::filesystem;

static fs::path running_executable() {
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe;
}

fs::path skeletons_dir() {
    if (const char* env = std::getenv("HUECAP_SKELETONS"); env && *env) return fs::path(env);
    const fs::path exe = running_executable();
    if (!exe.empty() && exe.parent_path().filename() == "bin") {
        fs::path installed = exe.parent_path().parent_path() / "share" / "huecap" / "skeletons";
        std::error_code ec;
        if (fs::is_directory(installed, ec)) return installed;
    }
    return fs::path(HUECAP_SOURCE_DIR) / "skeletons";
}

}  // namespace huecap
