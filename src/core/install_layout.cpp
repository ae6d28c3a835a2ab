#include "huecap/install_layout.hpp"

#include <system_error>
#include <unistd.h>

namespace huecap {
namespace fs = std::filesystem;

fs::path running_executable() {
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe;
}

fs::path install_prefix() {
    const fs::path dir = running_executable().parent_path();
    if (dir.filename() == "bin") return dir.parent_path();
    if (dir.filename() == "huecap" && dir.parent_path().filename() == "libexec") return dir.parent_path().parent_path();
    return {};
}

fs::path find_huecap_program(const std::string& name) {
    const auto runnable = [](const fs::path& p) {
        std::error_code ec;
        return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
    };
    const fs::path beside = running_executable().parent_path() / name;
    if (runnable(beside)) return beside;
    if (const fs::path prefix = install_prefix(); !prefix.empty()) {
        const fs::path installed = prefix / "libexec" / "huecap" / name;
        if (runnable(installed)) return installed;
    }
    return {};
}

}  // namespace huecap
