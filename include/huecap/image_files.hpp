#pragma once
// Reading and writing image files (PNG, JPEG, BMP, TIFF, PPM, WebP) through OpenCV's image
// codecs, loaded the first time an image is read or written. Those codecs bring about 120
// shared libraries with them (GDAL, libtiff, OpenEXR, ...), about 0.14 s of processor time to
// load: a capture from video, which reads no image file, never loads them. They sit in a module
// of huecap's own, huecap-image-codecs.so, found beside the running program, in
// <prefix>/libexec/huecap, in the build tree or in the prefix huecap was configured for.
#include <filesystem>
#include <opencv2/core/mat.hpp>

namespace huecap {

enum class ImageRead {
    unchanged,  // as stored: 8 or 16 bits, 1, 3 or 4 channels (BGR order)
    grey,       // 8-bit, one channel
};

// The image in `file`. Throws Error naming the file when it cannot be read or decoded, or
// when the image module cannot be loaded (naming where it was looked for).
cv::Mat read_image(const std::filesystem::path& file, ImageRead mode = ImageRead::unchanged);

// Writes `image` in the format of the file's extension. Throws Error naming the file.
void write_image(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace huecap
