// The assimp readers as the huecap front links them: without assimp, so that `huecap info`,
// `convert` and `solve` on huecap's own formats never load it. Any question about a file that is
// not one of huecap's own formats hands the whole command over to huecap-import
// (program_handoff.hpp), which carries the same subcommands with the real readers
// (assimp_scene.cpp, animation.cpp, character.cpp). The first such question comes before
// anything visible happens: reading the input (src/cli/input_options.cpp) or parsing --onto
// (src/cli/onto_options.cpp).
#include "huecap/import/animation.hpp"
#include "huecap/import/assimp_formats.hpp"
#include "huecap/import/assimp_scene.hpp"
#include "huecap/import/character.hpp"
#include "huecap/program_handoff.hpp"

namespace huecap {

namespace {

[[noreturn]] void hand_over(const std::filesystem::path& path) {
    throw ProgramHandoff("huecap-import", "reading " + path.string() + " (FBX, Collada, glTF, X, MD5... through assimp)");
}

}  // namespace

bool is_assimp_file(const std::filesystem::path& path) {
    if (assimp_format_by_extension(path) == AssimpFormat::no) return false;
    hand_over(path);
}

Clip import_animation(const std::filesystem::path& path, const AnimationImportOptions&) { hand_over(path); }

Character import_character(const std::filesystem::path& path) { hand_over(path); }

}  // namespace huecap
