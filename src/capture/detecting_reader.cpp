#include "detecting_reader.hpp"

#include "huecap/detect/blob_measure.hpp"
#include "huecap/stereo/yuv420_colour_tiles.hpp"

namespace huecap {

DetectingReader::DetectingReader(FrameSource& source, const MarkerDetector& detector, int depth)
    : source_(source), detector_(detector),
      // A frame goes back for reuse unless someone else still holds its image.
      ahead_([this](DetectedFrame& frame) { return produce(frame); }, depth,
             [](const DetectedFrame& frame) { return image_reusable(frame.frame.bgr); }) {}

bool DetectingReader::produce(DetectedFrame& f) {
    if (!source_.read_frame(f.frame)) return false;
    if (f.frame.planar && detector_.options().centres == CentreMethod::components) {
        // Measuring a blob reads BGR as far as its window reaches (its background ring).
        const MarkerClassLut::ChromaBound& bound = detector_.lut().marker_chroma_bound();
        yuv420_colour_tiles(f.frame.planes(), bound.shift, bound.offset, colour_, scratch_);
        colour_.around(f.frame.width, f.frame.height, blob_window_margin(detector_.options().fringe_px), CameraFrame::kConvertTile, around_);
        f.frame.convert(around_, scratch_);
        detector_.detect(f.frame.bgr, colour_, f.blobs);
    } else {
        detector_.detect(f.frame.whole_bgr(scratch_), f.blobs);
    }
    return true;
}

}  // namespace huecap
