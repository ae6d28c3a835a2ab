#include "huecap/render/frame_output.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"

namespace huecap::render {

namespace fs = std::filesystem;

namespace {
std::string quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string read_log(const fs::path& log) {
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    return text.size() > 600 ? text.substr(text.size() - 600) : text;
}
}  // namespace

VideoFileWriter::VideoFileWriter(const fs::path& path, int width, int height, const VideoOptions& options)
    : path_(path), width_(width), height_(height) {
    if (width <= 0 || height <= 0 || width % 2 || height % 2)
        throw Error(path.string() + ": H.264 video in yuv420p needs an even width and height, not " +
                    std::to_string(width) + "x" + std::to_string(height));
    if (!(options.fps > 0)) throw Error(path.string() + ": the video frame rate must be positive");
    if (options.crf < 0 || options.crf > 51) throw Error(path.string() + ": crf must be 0..51");
    const std::string tag = ".partial-" + std::to_string(::getpid()) + "-" +
                            std::to_string(reinterpret_cast<std::uintptr_t>(this) % 100000);
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    temp_ = dir / ("." + path.stem().string() + tag + ".mp4");
    log_ = dir / ("." + path.stem().string() + tag + ".log");
    std::ostringstream fps;
    fps.precision(10);
    fps << options.fps;
    const std::string command =
        "ffmpeg -nostdin -y -loglevel error -f rawvideo -pix_fmt bgr24 -s " + std::to_string(width) +
        "x" + std::to_string(height) + " -r " + fps.str() + " -i - -an -c:v libx264 -preset " +
        quote(options.preset) + " -crf " + std::to_string(options.crf) +
        " -pix_fmt yuv420p -movflags +faststart -f mp4 " + quote(temp_.string()) + " 2> " +
        quote(log_.string());
    pipe_ = ::popen(command.c_str(), "w");
    if (!pipe_) throw Error(path.string() + ": cannot start ffmpeg: " + std::strerror(errno));
}

VideoFileWriter::~VideoFileWriter() {
    if (pipe_) ::pclose(pipe_);
    std::error_code ec;
    fs::remove(temp_, ec);
    fs::remove(log_, ec);
}

void VideoFileWriter::write(const cv::Mat& frame) {
    if (!pipe_) throw Error(path_.string() + ": video already closed");
    if (frame.cols != width_ || frame.rows != height_ || frame.type() != CV_8UC3)
        throw Error(path_.string() + ": frame " + std::to_string(frames_) + " is " +
                    std::to_string(frame.cols) + "x" + std::to_string(frame.rows) + ", expected " +
                    std::to_string(width_) + "x" + std::to_string(height_) + " BGR");
    const cv::Mat packed = frame.isContinuous() ? frame : frame.clone();
    const std::size_t bytes = packed.total() * packed.elemSize();
    if (std::fwrite(packed.data, 1, bytes, pipe_) != bytes) {
        ::pclose(pipe_);
        pipe_ = nullptr;
        throw Error(path_.string() + ": ffmpeg stopped taking frames: " + read_log(log_));
    }
    ++frames_;
}

void VideoFileWriter::close() {
    if (!pipe_) throw Error(path_.string() + ": video already closed");
    const int status = ::pclose(pipe_);
    pipe_ = nullptr;
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        const std::string log = read_log(log_);
        throw Error(path_.string() + ": ffmpeg failed" +
                    (WIFEXITED(status) && WEXITSTATUS(status) == 127 ? " (is ffmpeg installed?)" : "") +
                    (log.empty() ? "" : ": " + log));
    }
    if (frames_ == 0) throw Error(path_.string() + ": no frames to encode");
    std::error_code ec;
    fs::rename(temp_, path_, ec);
    if (ec) throw Error("cannot move " + temp_.string() + " to " + path_.string() + ": " + ec.message());
}

std::string numbered_name(const std::string& stem, long number, int digits, const std::string& extension) {
    std::string n = std::to_string(number);
    if (static_cast<int>(n.size()) < digits) n.insert(0, digits - n.size(), '0');
    return stem + n + extension;
}

void write_image(const cv::Mat& image, const fs::path& path) {
    std::vector<unsigned char> bytes;
    const std::string ext = path.extension().string();
    bool ok = false;
    try {
        ok = cv::imencode(ext.empty() ? ".png" : ext, image, bytes);
    } catch (const cv::Exception& e) {
        throw Error(path.string() + ": cannot encode image: " + e.what());
    }
    if (!ok) throw Error(path.string() + ": cannot encode image as " + ext);
    write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

cv::Mat contact_sheet(const std::vector<cv::Mat>& images, int columns, int cell_width) {
    if (images.empty() || columns < 1) throw Error("contact sheet: no images");
    const int cell_height = cell_width * images[0].rows / images[0].cols;
    const int rows = (static_cast<int>(images.size()) + columns - 1) / columns;
    cv::Mat sheet(rows * cell_height, columns * cell_width, CV_8UC3, cv::Scalar(255, 255, 255));
    for (std::size_t i = 0; i < images.size(); ++i) {
        cv::Mat cell;
        cv::resize(images[i], cell, cv::Size(cell_width, cell_height), 0, 0, cv::INTER_AREA);
        const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
        cell.copyTo(sheet(cv::Rect(c * cell_width, r * cell_height, cell_width, cell_height)));
    }
    return sheet;
}

}  // namespace huecap::render
