#pragma once
// Zero-phase low-pass filtering of marker trajectories: a second-order Butterworth filter run
// forwards and backwards (fourth order overall, no lag). The cutoff is corrected for the double
// pass (Winter, Biomechanics and Motor Control of Human Movement, 4th ed., 2.2.4.4) so that
// `cutoff_hz` is the -3 dB point of the whole filter. Each unbroken run of samples is filtered
// on its own (gaps stay gaps); the ends are padded by odd reflection to avoid start-up transients.
#include <vector>

#include "huecap/marker_sequence.hpp"

namespace huecap {

// Filters one run of samples in place. Runs shorter than 4 samples are left as they are.
// Throws Error unless 0 < cutoff_hz < rate_hz / 2.
void butterworth_zero_phase(std::vector<double>& samples, double cutoff_hz, double rate_hz);

// Every coordinate of every marker, run by run. Throws Error for a bad cutoff or rate.
void lowpass_markers(MarkerSequence& markers, double cutoff_hz);

}  // namespace huecap
