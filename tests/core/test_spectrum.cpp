// The velocity-error spectrum (Fig. 5): amplitude and frequency of synthetic sines, DC and band
// handling, the peak's prominence over noise, and the peak trend against ω_d.
#include <QtTest>
#include <cmath>
#include <random>

#include "identification/spectrum.h"
#include "test_support.h"

using namespace ps;

namespace {

std::vector<double> sine(std::size_t n, double frequencyHz, double amplitude, double offset = 0.0,
                         double phase = 0.3) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] =
        offset +
        amplitude * std::sin(2 * kPi * frequencyHz * static_cast<double>(i) * kSampleTimeS + phase);
  return x;
}

PointSpectrum withPeak(double omegaDegS, double frequencyHz, double prominence) {
  PointSpectrum s;
  s.omegaTargetDegS = omegaDegS;
  s.peak.found = true;
  s.peak.frequencyHz = frequencyHz;
  s.peak.prominence = prominence;
  return s;
}

}  // namespace

class TestSpectrum : public QObject {
  Q_OBJECT

 private slots:
  void frequencyAxisInHz() {
    const AmplitudeSpectrum s = amplitudeSpectrum(sine(1000, 1.0, 1.0));
    QCOMPARE(s.frequencyHz.size(), std::size_t{501});
    QCOMPARE(s.amplitude.size(), std::size_t{501});
    PS_NEAR(s.frequencyHz[1], 0.1, 1e-12);       // 1/(N·T_s) = 1/(1000 · 0.01 s)
    PS_NEAR(s.frequencyHz.back(), 50.0, 1e-12);  // Nyquist
  }

  void sineOnABinHasItsAmplitude_data() {
    QTest::addColumn<double>("frequencyHz");
    QTest::addColumn<double>("amplitude");
    QTest::newRow("0.8 Hz, 0.005") << 0.8 << 0.005;
    QTest::newRow("2.3 Hz, 1.5") << 2.3 << 1.5;
    QTest::newRow("17 Hz, 0.2") << 17.0 << 0.2;
  }
  void sineOnABinHasItsAmplitude() {
    QFETCH(double, frequencyHz);
    QFETCH(double, amplitude);
    const AmplitudeSpectrum s = amplitudeSpectrum(sine(2000, frequencyHz, amplitude));
    const SpectralPeak p = dominantPeak(s, 0.0, 50.0);
    QVERIFY(p.found);
    PS_NEAR(p.frequencyHz, frequencyHz, 1e-9);
    PS_NEAR(p.amplitude, amplitude, 1e-6 * amplitude);
  }

  void sineBetweenBinsIsInterpolated_data() {
    QTest::addColumn<double>("binOffset");
    QTest::newRow("quarter bin") << 0.25;
    QTest::newRow("half bin") << 0.5;
    QTest::newRow("three quarters") << 0.75;
  }
  void sineBetweenBinsIsInterpolated() {
    QFETCH(double, binOffset);
    const double df = 1.0 / (1500 * kSampleTimeS);
    const double f = (12.0 + binOffset) * df;
    const SpectralPeak p = dominantPeak(amplitudeSpectrum(sine(1500, f, 0.01)), 0.0, 50.0);
    QVERIFY(p.found);
    PS_NEAR(p.frequencyHz, f, 0.05 * df);     // the log-parabola vertex, Hann window
    PS_NEAR(p.amplitude, 0.01, 0.01 * 0.01);  // scalloping (up to 15 %) corrected to 1 %
  }

  void dcIsNotAPeak() {
    // A large offset and a small sine: the mean is removed and bin 0 is never reported.
    const SpectralPeak p = dominantPeak(amplitudeSpectrum(sine(1000, 0.5, 0.001, 3.0)), 0.0, 50.0);
    QVERIFY(p.found);
    QVERIFY(p.bin > 0);
    PS_NEAR(p.frequencyHz, 0.5, 1e-9);
  }

  void onlyTheBandIsSearched() {
    std::vector<double> x = sine(1000, 12.0, 1.0);
    const std::vector<double> slow = sine(1000, 0.7, 0.1);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += slow[i];
    const SpectralPeak p = dominantPeak(amplitudeSpectrum(x), 0.0, 5.0);
    QVERIFY(p.found);
    PS_NEAR(p.frequencyHz, 0.7, 1e-9);
  }

  void sineStandsOutOfNoise() {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 0.01);
    std::vector<double> pure(4000), mixed = sine(4000, 0.9, 0.01);
    for (std::size_t i = 0; i < pure.size(); ++i) {
      pure[i] = noise(rng);
      mixed[i] += pure[i];
    }
    const SpectralPeak noiseOnly = dominantPeak(amplitudeSpectrum(pure), 0.0, 5.0);
    const SpectralPeak signal = dominantPeak(amplitudeSpectrum(mixed), 0.0, 5.0);
    QVERIFY(noiseOnly.found && signal.found);
    QVERIFY2(noiseOnly.prominence < SpectrumOptions{}.minProminence,
             qPrintable(QString::number(noiseOnly.prominence)));
    QVERIFY2(signal.prominence > 3 * SpectrumOptions{}.minProminence,
             qPrintable(QString::number(signal.prominence)));
    PS_NEAR(signal.frequencyHz, 0.9, 0.01);
  }

  void tooShortGivesNothing() {
    QVERIFY(amplitudeSpectrum(std::vector<double>{1.0, 2.0, 3.0}).amplitude.empty());
    QVERIFY(!dominantPeak(AmplitudeSpectrum{}, 0.0, 5.0).found);
  }

  void velocityErrorOfAPoint() {
    // ω_meas = ω_d + ripple: the spectrum of ω_d − ω shows the ripple's line.
    SweepPoint p;
    p.omegaTargetDegS = 0.5;
    p.windowStart = 100;
    const std::vector<double> ripple = sine(1100, 0.444, 0.003);
    for (std::size_t i = 0; i < ripple.size(); ++i)
      p.samples.push_back(
          {static_cast<double>(i) * kSampleTimeS, 0.0, p.omegaTargetDegS + ripple[i], 0.0});
    const std::vector<PointSpectrum> spectra = velocityErrorSpectra(std::span(&p, 1));
    QCOMPARE(spectra.size(), std::size_t{1});
    QVERIFY(spectra[0].peak.found);
    PS_NEAR(spectra[0].peak.frequencyHz, 0.444, 0.005);
    PS_NEAR(spectra[0].peak.amplitude, 0.003, 0.0002);
  }

  void trendIsTheRippleWavelength() {
    // f = |ω_d| / λ with λ = 1.125° (2 cycles per wave-generator turn of the 160:1 drive).
    std::vector<PointSpectrum> spectra;
    for (double w : {0.3, -0.3, 0.5, -0.5, 0.9, -0.9})
      spectra.push_back(withPeak(w, std::abs(w) / 1.125, 20.0));
    spectra.push_back(withPeak(0.02, 4.7, 2.0));  // a noise peak: below the prominence, left out
    const PeakTrend t = peakTrend(spectra);
    QVERIFY(t.ok);
    QCOMPARE(t.points, 6);
    PS_NEAR(t.slopeHzPerDegS, 1.0 / 1.125, 1e-12);
    PS_NEAR(t.interceptHz, 0.0, 1e-12);
    PS_NEAR(t.r2, 1.0, 1e-12);
  }

  void trendDropsAStrayPeak() {
    std::vector<PointSpectrum> spectra;
    for (double w : {0.25, -0.25, 0.3, -0.3, 0.5, -0.5, 0.65, -0.65, 0.8, -0.8, 0.9, -0.9})
      spectra.push_back(withPeak(w, std::abs(w) / 1.125, 20.0));
    spectra.push_back(withPeak(0.06, 0.264, 5.5));  // prominent, but nowhere near the line
    for (PointSpectrum& s : spectra) s.spectrum.frequencyHz = {0.0, 0.02};  // 50 s windows
    const PeakTrend t = peakTrend(spectra);
    QVERIFY(t.ok);
    QCOMPARE(t.outliers, 1);
    QCOMPARE(t.points, 12);
    PS_NEAR(t.slopeHzPerDegS, 1.0 / 1.125, 1e-12);
  }

  void trendNeedsThreePeaksAtTwoSpeeds() {
    QVERIFY(!peakTrend(std::vector{withPeak(0.3, 0.27, 20), withPeak(0.5, 0.44, 20)}).ok);
    QVERIFY(!peakTrend(std::vector{withPeak(0.5, 0.44, 20), withPeak(-0.5, 0.45, 20),
                                   withPeak(0.5, 0.44, 20)})
                 .ok);
  }
};

QTEST_APPLESS_MAIN(TestSpectrum)
#include "test_spectrum.moc"
