// The one data-folder lookup. HUECAP_SOURCE_DIR and HUECAP_CONFIGURED_DATA_DIR are defined for
// this file only (CMakeLists.txt), so no other object depends on where the source tree is.
#include "huecap/data_folder.hpp"

#include <cstdlib>
#include <system_error>

#include "huecap/install_layout.hpp"

namespace huecap {
namespace fs = std::filesystem;

fs::path skeletons_dir() {
    if (const char* env = std::getenv("HUECAP_SKELETONS"); env && *env) return fs::path(env);
    if (const fs::path prefix = install_prefix(); !prefix.empty()) {
        fs::path installed = prefix / "share" / "huecap" / "skeletons";
        std::error_code ec;
        if (fs::is_directory(installed, ec)) return installed;
    }
    // A build tree's programs read the source tree; a program of the user's own, linked against
    // the installed library, the prefix it was installed to once the source tree is gone.
    const fs::path source = fs::path(HUECAP_SOURCE_DIR) / "skeletons";
    const fs::path configured = fs::path(HUECAP_CONFIGURED_DATA_DIR) / "skeletons";
    std::error_code ec;
    if (!fs::is_directory(source, ec) && fs::is_directory(configured, ec)) return configured;
    return source;
}

}  // namespace huecap
