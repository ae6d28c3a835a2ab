#pragma once
// huecap is one front (bin/huecap) and a few programs that carry the heavy libraries
// (install_layout.hpp). Code linked into the front without a part it needs (the assimp readers,
// say) throws ProgramHandoff before it has done anything visible; the front then runs the same
// command line in the program that carries that part (src/cli/main.cpp).
#include <exception>
#include <string>

namespace huecap {

class ProgramHandoff : public std::exception {
public:
    // `program`: the file name of the huecap program to run instead ("huecap-import").
    ProgramHandoff(std::string program, std::string reason)
        : program_(std::move(program)), reason_(std::move(reason)) {}
    const std::string& program() const { return program_; }
    // Said when the program cannot be found: "reading FBX, Collada, glTF... files".
    const char* what() const noexcept override { return reason_.c_str(); }

private:
    std::string program_;
    std::string reason_;
};

}  // namespace huecap
