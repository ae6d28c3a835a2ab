#pragma once
// One view of a take read and detected on a thread of its own, a few frames ahead of the
// caller (read_ahead.hpp): the source decodes on its thread, each view's detector runs on this
// one, and the caller links and tracks, all at once; a frame changes hands with one queue
// operation, so a thread that the machine's load delays holds up the others only once its queue
// runs dry. At most `depth` frames wait; their images and blob lists are reused, so memory does
// not grow with the take. An error of the source or the detector is thrown by the next() that
// reaches it.
//
// A video frame is converted to BGR and scanned only in the tiles that may hold marker colour
// and within the blobs' background ring of them (yuv420_colour_tiles.hpp): the blobs are those of the whole frame,
// for a fraction of the work. The rest is converted only when asked (whole_bgr).
#include <vector>

#include "huecap/detect/marker_detector.hpp"
#include "huecap/read_ahead.hpp"
#include "huecap/stereo/frame_source.hpp"

namespace huecap {

struct DetectedFrame {
    CameraFrame frame;  // BGR at least where the detector read it
    std::vector<Blob> blobs;
};

class DetectingReader {
public:
    // Reads `source` to its end (a source limits its own frames: open_frame_source), detecting
    // each frame with a detector of its own made from `detector` (its class table and options).
    DetectingReader(FrameSource& source, const MarkerDetector& detector, int depth = 3);

    // The next frame into `frame` (whose previous contents go back for reuse); false at the end.
    bool next(DetectedFrame& frame) { return ahead_.next(frame); }

private:
    bool produce(DetectedFrame& frame);  // on the reader thread

    FrameSource& source_;
    MarkerDetector detector_;
    ImageTiles colour_, around_;  // tiles that may hold marker colour; the finer tiles to convert
    Yuv420Scratch scratch_;
    ReadAhead<DetectedFrame> ahead_;  // last: its thread uses the members above
};

}  // namespace huecap
