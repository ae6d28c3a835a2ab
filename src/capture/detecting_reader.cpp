#include "detecting_reader.hpp"

namespace huecap {

DetectingReader::DetectingReader(FrameSource& source, const MarkerDetector& detector, int depth)
    : source_(source), detector_(detector),
      // A frame goes back for reuse unless someone else still holds its image.
      ahead_([this](DetectedFrame& frame) { return produce(frame); }, depth,
             [](const DetectedFrame& frame) { return image_held_alone(frame.image); }) {}

bool DetectingReader::produce(DetectedFrame& frame) {
    if (!source_.read(frame.image)) return false;
    frame.name = source_.last_frame_name();
    detector_.detect(frame.image, frame.blobs);
    return true;
}

}  // namespace huecap
