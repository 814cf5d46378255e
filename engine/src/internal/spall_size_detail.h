// The spall-size estimator on the diagnosis's own prewhitened spectrum and band (spall_size.h).
#pragma once

#include "internal/band_envelope.h"
#include "srblab/engine/bearing.h"
#include "srblab/engine/diagnosis.h"
#include "srblab/engine/spall_size.h"

namespace srblab::engine::internal {

// From the band [lo, hi) of x (as the diagnosis demodulated it) and the diagnosis's clear
// families; tracked: the record was order tracked (its speed varies).
SpallSizeEstimate EstimateSpallSize(const HalfSpectrum& x, int lo, int hi, const Diagnosis& d,
                                    const BearingGeometry& g, bool tracked);

}  // namespace srblab::engine::internal
