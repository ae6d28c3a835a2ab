#include "huecap/stereo/frame_source.hpp"

#include <algorithm>
#include <cctype>
#include <glob.h>
#include <opencv2/imgproc.hpp>

#include "ffmpeg_decoder.hpp"
#include "prefetched_frames.hpp"
#include "huecap/error.hpp"
#include "huecap/image_files.hpp"

namespace huecap {

namespace fs = std::filesystem;

namespace {

bool is_image(const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
           ext == ".tiff" || ext == ".ppm" || ext == ".pgm" || ext == ".webp";
}

// Natural order: runs of digits compare as numbers.
bool natural_less(const std::string& a, const std::string& b) {
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
            std::size_t ie = i, je = j;
            while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
            while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
            const std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
            const std::string ta = na.substr(std::min(na.find_first_not_of('0'), na.size()));
            const std::string tb = nb.substr(std::min(nb.find_first_not_of('0'), nb.size()));
            if (ta.size() != tb.size()) return ta.size() < tb.size();
            if (ta != tb) return ta < tb;
            i = ie;
            j = je;
        } else {
            if (a[i] != b[j]) return a[i] < b[j];
            ++i;
            ++j;
        }
    }
    return a.size() - i < b.size() - j;
}

bool has_wildcard(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

void to_bgr(cv::Mat& image) {
    if (image.depth() != CV_8U) {
        cv::Mat eight;
        image.convertTo(eight, CV_8U, image.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
        image = eight;
    }
    if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
    else if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
}

class ImageSequence : public FrameSource {
public:
    explicit ImageSequence(std::vector<fs::path> files) : files_(std::move(files)) {}
    bool read(cv::Mat& bgr) override {
        if (next_ >= files_.size()) return false;
        const fs::path& file = files_[next_++];
        bgr = read_image(file);
        to_bgr(bgr);
        return true;
    }
    int frame_count() const override { return static_cast<int>(files_.size()); }
    double fps() const override { return 0.0; }
    std::string last_frame_name() const override {
        return next_ == 0 ? std::string() : files_[next_ - 1].filename().string();
    }

private:
    std::vector<fs::path> files_;
    std::size_t next_ = 0;
};

class VideoSource : public FrameSource {
public:
    // One decoder thread: the two views decode side by side, each on its reader thread, next to
    // the detection of the frame before, which keeps two cores busy without frame threading's
    // extra copies and latency.
    explicit VideoSource(const fs::path& file) : file_(file), decoder_(file, 1) {}
    bool read(cv::Mat& bgr) override {
        if (!read_frame(frame_)) return false;
        if (frame_.planar) yuv420_to_bgr(frame_.planes(), bgr, scratch_);
        else frame_.bgr.copyTo(bgr);  // frame_'s image is decoded into again
        return true;
    }
    bool read_frame(CameraFrame& frame) override {
        if (!decoder_.read(frame)) return false;
        ++frames_read_;
        frame.name = last_frame_name();
        return true;
    }
    int frame_count() const override { return decoder_.frame_count(); }
    double fps() const override { return decoder_.fps(); }
    std::string last_frame_name() const override {
        return file_.filename().string() + " frame " + std::to_string(frames_read_ - 1);
    }

private:
    fs::path file_;
    FfmpegDecoder decoder_;
    int frames_read_ = 0;
    CameraFrame frame_;  // read(): the frame before its conversion to BGR
    Yuv420Scratch scratch_;
};

}  // namespace

std::vector<fs::path> list_images(const std::string& spec) {
    std::vector<fs::path> files;
    std::error_code ec;
    if (fs::is_directory(spec, ec)) {
        for (const auto& entry : fs::directory_iterator(spec, ec))
            if (entry.is_regular_file() && is_image(entry.path())) files.push_back(entry.path());
        if (files.empty()) throw Error("no images (png, jpg, bmp, tif, ppm) in folder " + spec);
    } else if (has_wildcard(spec)) {
        glob_t g{};
        const int rc = ::glob(spec.c_str(), 0, nullptr, &g);
        for (std::size_t i = 0; rc == 0 && i < g.gl_pathc; ++i)
            if (is_image(g.gl_pathv[i]) && fs::is_regular_file(g.gl_pathv[i], ec)) files.emplace_back(g.gl_pathv[i]);
        ::globfree(&g);
        if (files.empty()) throw Error("no images match " + spec);
    } else if (fs::is_regular_file(spec, ec) && is_image(spec)) {
        files.emplace_back(spec);
    } else {
        throw Error("no images at " + spec + " (expected a folder, a glob such as 'dir/left*.png' or an image)");
    }
    std::sort(files.begin(), files.end(),
              [](const fs::path& a, const fs::path& b) { return natural_less(a.string(), b.string()); });
    return files;
}

std::unique_ptr<FrameSource> open_frame_source(const std::string& spec, int max_frames) {
    std::error_code ec;
    // Frames are decoded ahead on a thread of their own, overlapping with the caller's work.
    if (!has_wildcard(spec) && fs::is_regular_file(spec, ec) && !is_image(spec))
        return std::make_unique<PrefetchedFrames>(std::make_unique<VideoSource>(spec), 3, max_frames);
    if (!has_wildcard(spec) && !fs::exists(spec, ec))
        throw Error("no such file or folder: " + spec);
    return std::make_unique<PrefetchedFrames>(std::make_unique<ImageSequence>(list_images(spec)), 3, max_frames);
}

bool FrameSource::read_frame(CameraFrame& frame) {
    frame.planar = false;
    if (!read(frame.bgr)) return false;
    frame.name = last_frame_name();
    return true;
}

bool image_reusable(const cv::Mat& image) { return image.empty() || (image.u && image.u->refcount == 1); }

}  // namespace huecap
