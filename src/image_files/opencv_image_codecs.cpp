// The module huecap-image-codecs.so (image_files.hpp): OpenCV's image codecs behind two C
// functions, so that the programs load imgcodecs and its libraries only when they use them.
// Built as a module of its own, never into a huecap library.
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

namespace {

void report(const char* what, char* error, std::size_t error_size) {
    if (error && error_size) std::snprintf(error, error_size, "%s", what);
}

}  // namespace

extern "C" {

// 1 when `out` holds the image, else 0 with the reason in `error` (empty: not decodable).
__attribute__((visibility("default"))) int huecap_image_codecs_read(const char* file, int grey, cv::Mat* out,
                                                                     char* error, std::size_t error_size) {
    try {
        *out = cv::imread(file, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_UNCHANGED);
        report("", error, error_size);
        return out->empty() ? 0 : 1;
    } catch (const cv::Exception& e) {
        report(e.what(), error, error_size);
        return 0;
    }
}

// 1 when written, else 0 with the reason in `error` (empty: the codec refused).
__attribute__((visibility("default"))) int huecap_image_codecs_write(const char* file, const cv::Mat* image,
                                                                      char* error, std::size_t error_size) {
    try {
        report("", error, error_size);
        return cv::imwrite(file, *image) ? 1 : 0;
    } catch (const cv::Exception& e) {
        report(e.what(), error, error_size);
        return 0;
    }
}

}  // extern "C"
