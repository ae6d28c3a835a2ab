// The C3D data section: per frame, four words (x, y, z, residual/camera word) for every point,
// then the analog samples, as 16-bit integers or 32-bit floats in the processor's format.
#include <cmath>

#include "c3d_codecs.hpp"

namespace huecap::c3d {

namespace {

// The residual word: < 0 means "no sample"; otherwise the low byte is the residual in
// units of |POINT:SCALE| and the high byte says which cameras saw the point.
struct Sample {
    double x, y, z;
    bool valid;
    int residual_word;
};

template <Processor P, bool Float>
Sample read_sample(const unsigned char* b, float scale) {
    Sample s{};
    if constexpr (Float) {
        s.x = codec::f32<P>(b);
        s.y = codec::f32<P>(b + 4);
        s.z = codec::f32<P>(b + 8);
        const float r = codec::f32<P>(b + 12);
        s.valid = r >= 0.0f;  // false for NaN too
        s.residual_word = s.valid ? (r < 32768.0f ? static_cast<int>(r) : 0x7fff) : -1;
    } else {
        s.x = codec::i16<P>(b) * static_cast<double>(scale);
        s.y = codec::i16<P>(b + 2) * static_cast<double>(scale);
        s.z = codec::i16<P>(b + 4) * static_cast<double>(scale);
        s.residual_word = codec::i16<P>(b + 6);
        s.valid = s.residual_word >= 0;
    }
    return s;
}

template <Processor P, bool Float>
void decode_all(const Bytes& bytes, const PointLayout& layout, const PointDecoding& decoding,
                MarkerSequence& out) {
    const double (&t)[3][3] = decoding.transform;
    const std::size_t markers = decoding.source_points.size();
    const std::size_t point_bytes = 4 * layout.word_size();
    const float residual_unit = std::fabs(layout.scale);
    for (std::size_t f = 0; f < layout.frame_count; ++f) {
        const unsigned char* frame = bytes.at(layout.data_start + f * layout.frame_bytes());
        for (std::size_t m = 0; m < markers; ++m) {
            const Sample s = read_sample<P, Float>(frame + decoding.source_points[m] * point_bytes, layout.scale);
            // Beyond float range (a huge POINT:SCALE) is as unusable as not finite.
            constexpr double kLimit = 1e30;
            if (!s.valid || !(std::fabs(s.x) < kLimit && std::fabs(s.y) < kLimit && std::fabs(s.z) < kLimit)) continue;
            if (decoding.zero_is_missing && s.x == 0 && s.y == 0 && s.z == 0) continue;
            const std::size_t i = f * markers + m;
            out.positions[i] = Eigen::Vector3f(static_cast<float>(t[0][0] * s.x + t[0][1] * s.y + t[0][2] * s.z),
                                               static_cast<float>(t[1][0] * s.x + t[1][1] * s.y + t[1][2] * s.z),
                                               static_cast<float>(t[2][0] * s.x + t[2][1] * s.y + t[2][2] * s.z));
            out.residuals[i] = static_cast<float>(s.residual_word & 0xff) * residual_unit;
        }
    }
}

template <Processor P>
void decode_for(const Bytes& bytes, const PointLayout& layout, const PointDecoding& decoding,
                MarkerSequence& out) {
    if (layout.is_float) decode_all<P, true>(bytes, layout, decoding, out);
    else decode_all<P, false>(bytes, layout, decoding, out);
}

}  // namespace

void decode_points(const Bytes& bytes, const PointLayout& layout, const PointDecoding& decoding,
                   MarkerSequence& out) {
    for (std::size_t point : decoding.source_points)
        if (point >= layout.point_count)
            bytes.fail(layout.data_start, "point " + std::to_string(point) + " requested from frames of " +
                                              std::to_string(layout.point_count) + " points");
    const std::size_t frame_bytes = layout.frame_bytes();
    if (layout.data_start > bytes.size())
        bytes.fail(layout.data_start, "the data section starts past the end of the file (" +
                                          std::to_string(bytes.size()) + " bytes)");
    if (frame_bytes > 0) {
        const std::size_t available = (bytes.size() - layout.data_start) / frame_bytes;
        if (layout.frame_count > available)
            bytes.fail(layout.data_start + available * frame_bytes,
                       "file ends inside frame " + std::to_string(available + 1) + " of " +
                           std::to_string(layout.frame_count) + " (" + std::to_string(frame_bytes) +
                           " bytes each from byte " + std::to_string(layout.data_start) + ")");
    }
    const std::size_t frames = frame_bytes > 0 ? layout.frame_count : 0;
    out.positions.assign(frames * decoding.source_points.size(), missing_position());
    out.residuals.assign(out.positions.size(), kMissing);
    if (frames == 0 || decoding.source_points.empty()) return;
    PointLayout l = layout;
    l.frame_count = frames;
    switch (layout.processor) {
        case Processor::intel: decode_for<Processor::intel>(bytes, l, decoding, out); break;
        case Processor::dec: decode_for<Processor::dec>(bytes, l, decoding, out); break;
        case Processor::mips: decode_for<Processor::mips>(bytes, l, decoding, out); break;
    }
}

}  // namespace huecap::c3d
