#include "identification/identification.h"

namespace ps {

SweepAnalysis analyzeSweep(std::span<const SweepPoint> points, const FrictionFitOptions& fitOptions,
                           const SpectrumOptions& spectrumOptions) {
  SweepAnalysis a;
  const std::vector<FrictionObservation> observations = frictionObservations(points);
  a.fit = fitFriction(observations, fitOptions);
  a.spectra = velocityErrorSpectra(points, spectrumOptions);
  a.trend = peakTrend(a.spectra, spectrumOptions.minProminence);
  return a;
}

}  // namespace ps
