#include "ffmpeg_decoder.hpp"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "huecap/error.hpp"

namespace huecap {

bool FfmpegDecoder::available() {
    static const bool found = std::system("ffmpeg -version > /dev/null 2>&1") == 0;
    return found;
}

FfmpegDecoder::FfmpegDecoder(const std::filesystem::path& file, int width, int height)
    : file_(file), width_(width), height_(height), planar_(width % 2 == 0 && height % 2 == 0) {
    if (width <= 0 || height <= 0) throw Error("cannot decode " + file.string() + ": unknown frame size");
    int fd[2];
    if (::pipe(fd) != 0) throw Error("cannot decode " + file.string() + ": no pipe");
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    // The file name goes to ffmpeg as one argument: no shell, no quoting.
    std::vector<std::string> args{"ffmpeg", "-nostdin", "-loglevel", "error", "-i", file.string(), "-map", "0:v:0"};
    if (planar_) {
        // Any other 4:2:0 flavour (full range, another subsampling) is brought to video-range yuv420p.
        args.insert(args.end(), {"-s", size, "-f", "rawvideo", "-pix_fmt", "yuv420p", "pipe:1"});
        planes_.resize(static_cast<std::size_t>(width) * height * 3 / 2);
    } else {
        args.insert(args.end(), {"-s", size, "-sws_flags", "bicubic+full_chroma_int+accurate_rnd", "-f", "rawvideo",
                                 "-pix_fmt", "bgr24", "pipe:1"});
    }
    child_ = ::fork();
    if (child_ < 0) {
        ::close(fd[0]);
        ::close(fd[1]);
        throw Error("cannot decode " + file.string() + ": cannot start ffmpeg");
    }
    if (child_ == 0) {
        ::dup2(fd[1], STDOUT_FILENO);
        ::close(fd[0]);
        ::close(fd[1]);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execvp("ffmpeg", argv.data());
        ::_exit(127);
    }
    ::close(fd[1]);
    pipe_ = ::fdopen(fd[0], "rb");
    if (!pipe_) {
        ::close(fd[0]);
        finish();
        throw Error("cannot decode " + file.string() + ": cannot read from ffmpeg");
    }
}

FfmpegDecoder::~FfmpegDecoder() {
    // Stopped early: end ffmpeg before closing its pipe, or it reports the broken pipe.
    if (child_ > 0) ::kill(child_, SIGTERM);
    if (pipe_) std::fclose(pipe_);
    pipe_ = nullptr;
    finish();
}

int FfmpegDecoder::finish() {
    int status = 0;
    if (child_ <= 0) return status;
    while (::waitpid(child_, &status, 0) < 0 && errno == EINTR) {
    }
    child_ = -1;
    return status;
}

bool FfmpegDecoder::read(cv::Mat& bgr) {
    if (!pipe_) return false;
    std::uint8_t* target = planes_.data();
    std::size_t bytes = planes_.size();
    if (!planar_) {
        bgr.create(height_, width_, CV_8UC3);
        target = bgr.data;
        bytes = static_cast<std::size_t>(width_) * height_ * 3;
    }
    const std::size_t got = std::fread(target, 1, bytes, pipe_);
    if (got == bytes) {
        if (planar_) {
            const std::size_t luma = static_cast<std::size_t>(width_) * height_;
            const Yuv420Planes in{planes_.data(), planes_.data() + luma, planes_.data() + luma + luma / 4,
                                  width_, width_ / 2, width_, height_};
            yuv420_to_bgr(in, bgr, scratch_);
        }
        return true;
    }
    std::fclose(pipe_);
    pipe_ = nullptr;
    const int status = finish();
    if (got != 0) throw Error(file_.string() + ": ffmpeg stopped in the middle of a frame");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw Error(file_.string() + ": ffmpeg could not decode the video (see its message above)");
    return false;
}

}  // namespace huecap
