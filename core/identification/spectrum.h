#pragma once
// Spectrum of the velocity error ω_d − ω of each velocity point (the paper's Fig. 5): Hann
// window, one-sided amplitude, frequency in Hz; the dominant peak per point (DC excluded) and
// the peak frequency's trend against ω_d, which exposes a disturbance locked to the angle
// (gearbox ripple: f = |ω_d| / wavelength).
#include <span>
#include <vector>

#include "identification/velocity_sweep.h"

namespace ps {

struct AmplitudeSpectrum {
  std::vector<double> frequencyHz;  // k / (N·T_s), k = 0 … N/2
  std::vector<double> amplitude;    // a sine of amplitude A reads A at its bin (signal units)
};

// The mean is removed before the Hann window; amplitudes are corrected for the window's
// coherent gain. Fewer than 4 samples give an empty spectrum.
[[nodiscard]] AmplitudeSpectrum amplitudeSpectrum(std::span<const double> signal,
                                                  double sampleTimeS = kSampleTimeS);

struct SpectralPeak {
  bool found = false;
  double frequencyHz = 0.0;  // refined between bins (quadratic fit of the log amplitude)
  double amplitude = 0.0;
  std::size_t bin = 0;
  // Amplitude over the local noise floor (median from f/2 to 2f): noise alone rarely gives 4.
  double prominence = 0.0;
};

// The local maximum with minHz ≤ f ≤ maxHz that stands highest over its local noise floor,
// never the DC bin. The largest amplitude alone would pick noise: the finite-difference
// velocity's quantization noise rises with frequency.
[[nodiscard]] SpectralPeak dominantPeak(const AmplitudeSpectrum& spectrum, double minHz,
                                        double maxHz);

struct SpectrumOptions {
  // The band searched for the peak. The ripple of a harmonic drive at 2 cycles per wave-generator
  // turn sits at |ω|/1.125° ≤ 0.92 Hz inside the velocity limit; up to 5 Hz stays clear of the
  // finite-difference velocity's quantization noise, which rises towards the Nyquist frequency.
  double minHz = 0.0;
  double maxHz = 5.0;
  double minProminence = 5.0;  // a peak below it is noise: left out of the trend
};

struct PointSpectrum {
  double omegaTargetDegS = 0.0;
  AmplitudeSpectrum spectrum;
  SpectralPeak peak;
};

// One spectrum per point, of ω_d − ω over its measurement window.
[[nodiscard]] std::vector<PointSpectrum> velocityErrorSpectra(std::span<const SweepPoint> points,
                                                              const SpectrumOptions& options = {});

// Least-squares line f_peak = slope·|ω_d| + intercept over the points whose peak stands out
// (prominence ≥ minProminence).
struct PeakTrend {
  bool ok = false;              // at least 3 peaks
  double slopeHzPerDegS = 0.0;  // cycles per degree: 1 / the disturbance's wavelength
  double interceptHz = 0.0;
  double r2 = 0.0;
  int points = 0;    // in the line
  int outliers = 0;  // prominent peaks left out, more than two bins off the first line
};

[[nodiscard]] PeakTrend peakTrend(std::span<const PointSpectrum> spectra,
                                  double minProminence = SpectrumOptions{}.minProminence);

}  // namespace ps
