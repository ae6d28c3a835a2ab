#include "ffmpeg_decoder.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <mutex>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libswscale/swscale.h>
}

#include "huecap/error.hpp"

namespace huecap {

namespace {

// ffmpeg's messages never reach the terminal: the last error-level one of this thread is kept
// for the Error a failure throws.
thread_local std::string last_ffmpeg_message;

void keep_errors(void* context, int level, const char* format, va_list args) {
    if (level > AV_LOG_ERROR) return;
    char line[512];
    int prefix = 0;  // no "[h264 @ 0x...]"
    av_log_format_line2(context, level, format, args, line, sizeof line, &prefix);
    std::string text(line);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    if (!text.empty()) last_ffmpeg_message = text;
}

void quiet_ffmpeg() {
    static std::once_flag once;
    std::call_once(once, [] { av_log_set_callback(keep_errors); });
}

std::string ffmpeg_error_text(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    return text;
}

}  // namespace

void FfmpegDecoder::fail(const std::string& what, int code) const {
    std::string message = "cannot decode " + file_.string() + ": " + what;
    if (code < 0) message += " (" + ffmpeg_error_text(code) + ")";
    if (!last_ffmpeg_message.empty()) message += "; ffmpeg says: " + last_ffmpeg_message;
    throw Error(message);
}

FfmpegDecoder::FfmpegDecoder(const std::filesystem::path& file, int threads) : file_(file) {
    quiet_ffmpeg();
    last_ffmpeg_message.clear();
    // A constructor that throws does not run the destructor: free what was opened on the way out.
    try {
        int rc = avformat_open_input(&format_, file.c_str(), nullptr, nullptr);
        if (rc < 0) fail("not a video ffmpeg reads", rc);
        // MP4, MKV, AVI and MOV headers say all a decoder needs; raw streams are probed.
        AVStream* probe_stream = nullptr;
        for (unsigned s = 0; s < format_->nb_streams; ++s)
            if (format_->streams[s]->codecpar->codec_type == AVMEDIA_TYPE_VIDEO) probe_stream = format_->streams[s];
        if (!probe_stream || probe_stream->codecpar->width <= 0 || probe_stream->codecpar->format < 0) {
            rc = avformat_find_stream_info(format_, nullptr);
            if (rc < 0) fail("cannot read its streams", rc);
        }
        const AVCodec* codec = nullptr;
        stream_ = av_find_best_stream(format_, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
        if (stream_ < 0 || !codec) fail("no video stream ffmpeg can decode", stream_ < 0 ? stream_ : 0);
        AVStream* stream = format_->streams[stream_];
        for (unsigned s = 0; s < format_->nb_streams; ++s)
            if (static_cast<int>(s) != stream_) format_->streams[s]->discard = AVDISCARD_ALL;  // no audio read
        codec_ = avcodec_alloc_context3(codec);
        if (!codec_) fail("out of memory", 0);
        rc = avcodec_parameters_to_context(codec_, stream->codecpar);
        if (rc < 0) fail("bad codec parameters", rc);
        codec_->thread_count = threads;
        rc = avcodec_open2(codec_, codec, nullptr);
        if (rc < 0) fail("cannot open its " + std::string(codec->name) + " decoder", rc);
        width_ = codec_->width;
        height_ = codec_->height;
        if (width_ <= 0 || height_ <= 0) fail("unknown frame size", 0);
        const AVRational rate = stream->avg_frame_rate.num > 0 ? stream->avg_frame_rate : stream->r_frame_rate;
        const double f = rate.num > 0 && rate.den > 0 ? av_q2d(rate) : 0.0;
        fps_ = f > 0 && f < 10000 ? f : 0.0;
        if (stream->nb_frames > 0) {
            frame_count_ = static_cast<int>(stream->nb_frames);
        } else if (format_->duration > 0 && fps_ > 0) {
            frame_count_ = static_cast<int>(std::floor(format_->duration / double(AV_TIME_BASE) * fps_ + 0.5));
        }
        packet_ = av_packet_alloc();
        frame_ = av_frame_alloc();
        if (!packet_ || !frame_) fail("out of memory", 0);
    } catch (...) {
        release();
        throw;
    }
}

FfmpegDecoder::~FfmpegDecoder() { release(); }

void FfmpegDecoder::release() {
    sws_freeContext(convert_);
    convert_ = nullptr;
    av_frame_free(&frame_);
    av_packet_free(&packet_);
    avcodec_free_context(&codec_);
    avformat_close_input(&format_);
}

bool FfmpegDecoder::next_frame() {
    for (;;) {
        int rc = avcodec_receive_frame(codec_, frame_);
        if (rc == 0) return true;
        if (rc == AVERROR_EOF) return false;
        if (rc != AVERROR(EAGAIN)) fail("a frame could not be decoded", rc);
        if (flushed_) return false;
        // The decoder wants more: the next packet of our stream, or the flush at the end.
        for (;;) {
            rc = av_read_frame(format_, packet_);
            if (rc == AVERROR_EOF) {
                flushed_ = true;
                rc = avcodec_send_packet(codec_, nullptr);
                if (rc < 0 && rc != AVERROR_EOF) fail("the decoder failed at the end of the video", rc);
                break;
            }
            if (rc < 0) fail("the file could not be read", rc);
            if (packet_->stream_index != stream_) {
                av_packet_unref(packet_);
                continue;
            }
            rc = avcodec_send_packet(codec_, packet_);
            av_packet_unref(packet_);
            if (rc < 0 && rc != AVERROR(EAGAIN)) fail("a frame could not be decoded", rc);
            break;
        }
    }
}

bool FfmpegDecoder::read(CameraFrame& frame) {
    if (ended_) return false;
    last_ffmpeg_message.clear();
    if (!next_frame()) {
        ended_ = true;
        return false;
    }
    const bool even = width_ % 2 == 0 && height_ % 2 == 0;
    const auto format = static_cast<AVPixelFormat>(frame_->format);
    const std::size_t luma = static_cast<std::size_t>(width_) * height_;
    if (even && format == AV_PIX_FMT_YUV420P && frame_->width == width_ && frame_->height == height_) {
        // The decoder's planes as they are, no copy: the frame keeps the decoder's buffers
        // (reference counted) until it is done with them.
        const Yuv420Planes in{frame_->data[0], frame_->data[1], frame_->data[2], frame_->linesize[0],
                              frame_->linesize[1], width_, height_};
        AVFrame* kept = av_frame_alloc();
        if (!kept) fail("out of memory", 0);
        av_frame_move_ref(kept, frame_);
        frame.borrow_planes(in, std::shared_ptr<const void>(kept, [](const void* f) {
            AVFrame* owned = static_cast<AVFrame*>(const_cast<void*>(f));
            av_frame_free(&owned);
        }));
        return true;
    } else {
        // Any other 4:2:0 flavour (full range, another subsampling, more bits) is brought to
        // video-range yuv420p; odd sizes go to BGR with full-resolution colour.
        if (!convert_ || convert_from_ != frame_->format) {
            sws_freeContext(convert_);
            const int flags = even ? SWS_BICUBIC : SWS_BICUBIC | SWS_FULL_CHR_H_INT | SWS_ACCURATE_RND;
            convert_ = sws_getContext(frame_->width, frame_->height, format, width_, height_,
                                      even ? AV_PIX_FMT_YUV420P : AV_PIX_FMT_BGR24, flags, nullptr, nullptr, nullptr);
            convert_from_ = frame_->format;
            if (!convert_) fail("frames in pixel format " + std::to_string(frame_->format) + " cannot be converted", 0);
        }
        if (even) {
            frame.make_planar(width_, height_);
            std::uint8_t* planes = frame.yuv.data();
            std::uint8_t* out[4] = {planes, planes + luma, planes + luma + luma / 4, nullptr};
            const int strides[4] = {width_, width_ / 2, width_ / 2, 0};
            sws_scale(convert_, frame_->data, frame_->linesize, 0, frame_->height, out, strides);
        } else {
            cv::Mat& image = frame.bgr;
            frame.planar = false;
            image.create(height_, width_, CV_8UC3);
            std::uint8_t* out[4] = {image.data, nullptr, nullptr, nullptr};
            const int strides[4] = {static_cast<int>(image.step[0]), 0, 0, 0};
            sws_scale(convert_, frame_->data, frame_->linesize, 0, frame_->height, out, strides);
        }
    }
    av_frame_unref(frame_);
    return true;
}

}  // namespace huecap
