#pragma once
// The whole analysis of a finished sweep: the friction fit of its points and the spectrum of
// each point's velocity error with the peak trend.
#include <vector>

#include "identification/friction_fit.h"
#include "identification/spectrum.h"
#include "identification/velocity_sweep.h"

namespace ps {

struct SweepAnalysis {
  FrictionFitResult fit;
  std::vector<PointSpectrum> spectra;
  PeakTrend trend;
};

[[nodiscard]] SweepAnalysis analyzeSweep(std::span<const SweepPoint> points,
                                         const FrictionFitOptions& fitOptions = {},
                                         const SpectrumOptions& spectrumOptions = {});

}  // namespace ps
