#include "identification/spectrum.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <unsupported/Eigen/FFT>

namespace ps {

AmplitudeSpectrum amplitudeSpectrum(std::span<const double> signal, double sampleTimeS) {
  AmplitudeSpectrum out;
  const std::size_t n = signal.size();
  if (n < 4) return out;
  double mean = 0.0;
  for (double v : signal) mean += v;
  mean /= static_cast<double>(n);
  // Periodic Hann window; its coherent gain Σw is N/2.
  std::vector<double> windowed(n);
  double gain = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w =
        0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(n)));
    windowed[i] = w * (signal[i] - mean);
    gain += w;
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> bins;
  fft.fwd(bins, windowed);
  const std::size_t half = n / 2;
  out.frequencyHz.resize(half + 1);
  out.amplitude.resize(half + 1);
  const double df = 1.0 / (static_cast<double>(n) * sampleTimeS);
  for (std::size_t k = 0; k <= half; ++k) {
    const bool edge = k == 0 || (n % 2 == 0 && k == half);
    out.frequencyHz[k] = static_cast<double>(k) * df;
    out.amplitude[k] = (edge ? 1.0 : 2.0) * std::abs(bins[k]) / gain;
  }
  return out;
}

namespace {

double median(std::vector<double>& values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The noise floor around bin k: the median amplitude from k/2 to 2k, the peak's own main lobe
// (±2 bins for Hann) left out; the median of the whole band when that octave is too narrow.
double noiseFloor(const AmplitudeSpectrum& s, std::size_t k, std::vector<double>& band) {
  std::vector<double> around;
  const std::size_t last = std::min(s.amplitude.size() - 1, 2 * k);
  for (std::size_t j = std::max<std::size_t>(1, k / 2); j <= last; ++j)
    if (j + 2 < k || j > k + 2) around.push_back(s.amplitude[j]);
  return around.size() >= 4 ? median(around) : median(band);
}

}  // namespace

SpectralPeak dominantPeak(const AmplitudeSpectrum& s, double minHz, double maxHz) {
  SpectralPeak peak;
  const std::size_t n = s.amplitude.size();
  std::vector<double> band;
  for (std::size_t k = 1; k < n; ++k)
    if (s.frequencyHz[k] >= minHz && s.frequencyHz[k] <= maxHz) band.push_back(s.amplitude[k]);
  if (band.size() < 3) return peak;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double f = s.frequencyHz[k];
    const double a = s.amplitude[k];
    if (f < minHz || f > maxHz || a < s.amplitude[k - 1] || a < s.amplitude[k + 1]) continue;
    const double floor = noiseFloor(s, k, band);
    const double prominence = floor > 0 ? a / floor : INFINITY;
    if (peak.found && prominence <= peak.prominence) continue;
    peak = {true, f, a, k, prominence};
  }
  if (!peak.found) return peak;
  // Between bins: the vertex of a parabola through the log amplitudes of the three bins.
  const double lo = std::log(std::max(s.amplitude[peak.bin - 1], 1e-300));
  const double mid = std::log(std::max(s.amplitude[peak.bin], 1e-300));
  const double hi = std::log(std::max(s.amplitude[peak.bin + 1], 1e-300));
  const double curvature = lo - 2.0 * mid + hi;
  if (curvature < 0.0) {
    const double offset = std::clamp(0.5 * (lo - hi) / curvature, -0.5, 0.5);
    const double df = s.frequencyHz[1] - s.frequencyHz[0];
    peak.frequencyHz += offset * df;
    // Undo the Hann window's scalloping at that offset: |W(d)| = sinc(d)/(1 − d²).
    const double x = kPi * offset;
    const double response = offset == 0.0 ? 1.0 : std::sin(x) / x / (1.0 - offset * offset);
    peak.amplitude /= response;
  }
  return peak;
}

std::vector<PointSpectrum> velocityErrorSpectra(std::span<const SweepPoint> points,
                                                const SpectrumOptions& options) {
  std::vector<PointSpectrum> out;
  out.reserve(points.size());
  for (const SweepPoint& p : points) {
    std::vector<double> error;
    error.reserve(p.window().size());
    for (const SweepSample& s : p.window()) error.push_back(p.omegaTargetDegS - s.omegaMeasDegS);
    PointSpectrum ps{p.omegaTargetDegS, amplitudeSpectrum(error), {}};
    ps.peak = dominantPeak(ps.spectrum, options.minHz, options.maxHz);
    out.push_back(std::move(ps));
  }
  return out;
}

namespace {

struct TrendPoint {
  double speed, frequencyHz, binHz;
};

PeakTrend lineFit(const std::vector<TrendPoint>& pts) {
  PeakTrend t;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (const TrendPoint& p : pts) {
    sx += p.speed;
    sy += p.frequencyHz;
    sxx += p.speed * p.speed;
    sxy += p.speed * p.frequencyHz;
    syy += p.frequencyHz * p.frequencyHz;
  }
  t.points = static_cast<int>(pts.size());
  if (t.points < 3) return t;
  const double n = t.points;
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
  if (vx <= 1e-12 * sxx) return t;  // one speed only: no trend
  t.slopeHzPerDegS = cxy / vx;
  t.interceptHz = (sy - t.slopeHzPerDegS * sx) / n;
  t.r2 = vy > 0 ? cxy * cxy / (vx * vy) : 1.0;
  t.ok = true;
  return t;
}

}  // namespace

PeakTrend peakTrend(std::span<const PointSpectrum> spectra, double minProminence) {
  std::vector<TrendPoint> pts;
  for (const PointSpectrum& s : spectra)
    if (s.peak.found && s.peak.prominence >= minProminence)
      pts.push_back({std::abs(s.omegaTargetDegS), s.peak.frequencyHz,
                     s.spectrum.frequencyHz.size() > 1 ? s.spectrum.frequencyHz[1] : 0.0});
  PeakTrend t = lineFit(pts);
  if (!t.ok) return t;
  // One robust pass: a stray noise peak more than two bins and three robust deviations off the
  // line is dropped, and the line refitted.
  std::vector<double> deviations;
  for (const TrendPoint& p : pts)
    deviations.push_back(std::abs(p.frequencyHz - t.slopeHzPerDegS * p.speed - t.interceptHz));
  std::vector<double> sorted = deviations;
  const double robustSigma = 1.4826 * median(sorted);
  std::vector<TrendPoint> kept;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (deviations[i] <= std::max(2.0 * pts[i].binHz, 3.0 * robustSigma)) kept.push_back(pts[i]);
  if (kept.size() == pts.size()) return t;
  PeakTrend refit = lineFit(kept);
  if (!refit.ok) return t;
  refit.outliers = static_cast<int>(pts.size() - kept.size());
  return refit;
}

}  // namespace ps
