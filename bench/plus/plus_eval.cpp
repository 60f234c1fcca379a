// positioner-plus-eval: the switching PID+ (ours, "switching-plus") against the paper's law
// ("switching", robust sets (20)) on the same runs, split by payload, start distance and side,
// judged by the shaft's count estimated from the readings (docs/architecture.md, "Settled on the
// shaft's count"):
//   estimate = round(mean of the last 50 measured readings (0.5 s) / Δθ) (fewer at the start);
//   settled  = the estimate stays within ±1 count of the target from the settling time to the end,
//              for at least the last 1 s; settling time = last exit + T_s;
//   settled_true = the same test on the true count round(θ_true/Δθ); on_target = estimate at the
//   end equals the target count.
// The lead implements the same metric in core/experiment/metrics on main; this is our own copy,
// kept here so the evaluation does not depend on that change.
//
// Plant: the `paper-rig` preset and the payload calibration points, copied by hand from
// resources/presets.json (core has no JSON reader; devices/presets.cpp reads the same values into
// PaperSetup::payloads for the CLI's --payload). Table III gains, Table II encoder (EncoderParams
// defaults), θ_d = 0, 150 s.
//
//   positioner-plus-eval [--set heldout|tuning] [--seeds N] [--threads N] [--markdown]
// heldout (default): the spread's starts (spreadStartsDeg, farSpreadStartsDeg) with seeds 1..N
// (N = 5). tuning: the starts and seeds the law was developed on (never used for acceptance):
// ±0.003, ±0.006, ±0.012, ±0.025, ±0.04°, far ±0.3, ±0.8, ±1.5, ±3°, seeds 101..100+N (N = 20).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "experiment/paper_scenarios.h"
#include "experiment/runner.h"
#include "experiment/spread.h"
#include "model/payload.h"
#include "version/version.h"

namespace {

using namespace ps;

PlantParams paperRigPlant() {
  PlantParams p;  // resources/presets.json, plants."paper-rig"
  p.inertiaAPerDegS2 = 0.286;
  p.friction.coulombA = 0.2709;
  p.friction.staticA = 0.3222;
  p.friction.viscousAPerDegS = 0.0702;
  p.friction.stribeckVelocityDegS = 0.1112;
  p.friction.stribeckExponent = 3.1972;
  p.friction.dwellStaticForwardA = 0.42;
  p.friction.dwellStaticBackwardA = 0.38;
  p.friction.dwellTimeConstantS = 1.0;
  p.velocityLimitDegS = 1.0313;
  p.vibration = {true, 0.02, 1.125};
  p.frictionVariation = {true, 0.03, 30.0};
  p.substepsPerSample = 10;
  return p;
}

PaperSetup paperRigSetup() {
  PaperSetup setup;
  setup.plant = paperRigPlant();
  setup.encoder = EncoderParams{};  // Table II noise
  setup.payloads = {{100.0, 0.2386, 1.25}, {200.0, 0.2686, 1.0}, {411.85, 0.4186, 1.0}};
  return setup;
}

struct Judged {
  bool settled = false;
  bool settledTrue = false;
  bool onTarget = false;
  double settlingS = 0.0;
};

// The estimate-based criterion above, on one run's log.
Judged judge(const std::vector<Sample>& log, double setpointDeg) {
  constexpr int kWindow = 50;
  constexpr long kFinalStay = 100;  // 1 s at T_s
  const long target = std::lround(setpointDeg / kCountDeg);
  double sum = 0.0;
  long lastOutEstimate = -1, lastOutTrue = -1, estimate = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    sum += log[k].thetaMeasDeg;
    if (k >= kWindow) sum -= log[k - kWindow].thetaMeasDeg;
    const double n = static_cast<double>(std::min<std::size_t>(k + 1, kWindow));
    estimate = std::lround(sum / n / kCountDeg);
    const long trueCount = std::lround(log[k].thetaTrueDeg / kCountDeg);
    if (std::abs(estimate - target) > 1) lastOutEstimate = static_cast<long>(k);
    if (std::abs(trueCount - target) > 1) lastOutTrue = static_cast<long>(k);
  }
  const long n = static_cast<long>(log.size());
  Judged j;
  j.settled = n - (lastOutEstimate + 1) >= kFinalStay;
  j.settledTrue = n - (lastOutTrue + 1) >= kFinalStay;
  j.onTarget = estimate == target;
  j.settlingS = static_cast<double>(lastOutEstimate + 1) * kSampleTimeS;
  return j;
}

std::vector<Judged> runAll(const std::vector<Scenario>& scenarios, unsigned threads) {
  std::vector<Judged> out;
  constexpr std::size_t kChunk = 64;  // a kept log is ~1 MB per 150 s run
  for (std::size_t begin = 0; begin < scenarios.size(); begin += kChunk) {
    const std::vector<Scenario> chunk(
        scenarios.begin() + static_cast<long>(begin),
        scenarios.begin() + static_cast<long>(std::min(begin + kChunk, scenarios.size())));
    const std::vector<RunResult> results = runScenarios(chunk, {true, nullptr}, threads);
    for (std::size_t i = 0; i < results.size(); ++i)
      out.push_back(judge(results[i].log, chunk[i].setpointDeg));
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Row {
  int runs = 0, settled = 0, settledTrue = 0, onTarget = 0;
  std::vector<double> times;
  void add(const Judged& j) {
    ++runs;
    settled += j.settled;
    settledTrue += j.settledTrue;
    onTarget += j.onTarget;
    if (j.settled) times.push_back(j.settlingS);
  }
  void add(const Row& r) {
    runs += r.runs;
    settled += r.settled;
    settledTrue += r.settledTrue;
    onTarget += r.onTarget;
    times.insert(times.end(), r.times.begin(), r.times.end());
  }
};

std::string percent(int k, int n) {
  char b[32];
  std::snprintf(b, sizeof b, "%d %%", n ? static_cast<int>(std::lround(100.0 * k / n)) : 0);
  return b;
}

std::string seconds(const std::vector<double>& t) {
  if (t.empty()) return "–";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", median(t));
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (ps::isVersionRequest(argc, argv)) return ps::printVersion("positioner-plus-eval");
  std::string set = "heldout";
  int seeds = -1;
  unsigned threads = 0;
  bool markdown = false;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--set") && a + 1 < argc) {
      set = argv[++a];
    } else if (!std::strcmp(argv[a], "--seeds") && a + 1 < argc) {
      seeds = std::atoi(argv[++a]);
    } else if (!std::strcmp(argv[a], "--threads") && a + 1 < argc) {
      threads = static_cast<unsigned>(std::atoi(argv[++a]));
    } else if (!std::strcmp(argv[a], "--markdown")) {
      markdown = true;
    } else {
      std::fprintf(stderr,
                   "usage: positioner-plus-eval [--set heldout|tuning] [--seeds N] "
                   "[--threads N] [--markdown]\n");
      return 2;
    }
  }
  if (set != "heldout" && set != "tuning") {
    std::fprintf(stderr, "--set must be heldout or tuning\n");
    return 2;
  }
  const bool heldOut = set == "heldout";
  if (seeds < 1) seeds = heldOut ? 5 : 20;
  const std::uint64_t firstSeed = heldOut ? 1 : 101;
  std::vector<double> near, far;
  if (heldOut) {
    for (double s : spreadStartsDeg())
      if (s > 0) near.push_back(s);
    for (double s : farSpreadStartsDeg())
      if (s > 0) far.push_back(s);
  } else {
    near = {0.003, 0.006, 0.012, 0.025, 0.04};
    far = {0.3, 0.8, 1.5, 3.0};
  }

  const PaperSetup setup = paperRigSetup();
  const ControllerKind kinds[] = {ControllerKind::kSwitching, ControllerKind::kSwitchingPlus};
  const double payloads[] = {kNominalPayloadNm, 200.0, 100.0};
  // rows[kind][payload][far][side]
  Row rows[2][3][2][2];
  for (int k = 0; k < 2; ++k) {
    std::vector<Scenario> all;
    for (double payload : payloads)
      for (int f = 0; f < 2; ++f)
        for (int side = 0; side < 2; ++side)
          for (double m : f ? far : near)
            for (int seed = 0; seed < seeds; ++seed) {
              Scenario s = makeScenario(setup, kinds[k], 0, payload, side == 0 ? m : -m);
              s.seed = firstSeed + static_cast<std::uint64_t>(seed);
              all.push_back(s);
            }
    const std::vector<Judged> judged = runAll(all, threads);
    std::size_t i = 0;
    for (int p = 0; p < 3; ++p)
      for (int f = 0; f < 2; ++f)
        for (int side = 0; side < 2; ++side)
          for (std::size_t n = 0; n < (f ? far : near).size() * static_cast<std::size_t>(seeds);
               ++n)
            rows[k][p][f][side].add(judged[i++]);
  }

  std::printf("%s set: near starts", heldOut ? "held-out" : "tuning");
  for (double s : near) std::printf(" ±%g", s);
  std::printf("°, far starts");
  for (double s : far) std::printf(" ±%g", s);
  std::printf("°; seeds %llu..%llu; 150 s, paper-rig, Table III gains\n",
              static_cast<unsigned long long>(firstSeed),
              static_cast<unsigned long long>(firstSeed + static_cast<std::uint64_t>(seeds) - 1));
  std::printf(
      "side +: starts above θ_d, first approach towards −θ (against the residual below "
      "411.85 Nm: the hard direction); side -: the other side\n\n");
  const char* sideName[] = {"+", markdown ? "−" : "-"};
  const char* distName[] = {"near", "far"};
  if (markdown) {
    std::printf(
        "| payload | starts | side | runs | settled: paper (20) / plus | settled_true: paper / "
        "plus | on_target: paper / plus | median settling [s]: paper / plus |\n"
        "|---|---|---|---|---|---|---|---|\n");
  } else {
    std::printf("%-8s %-5s %-4s %5s  %-15s %-15s %-15s %-15s\n", "payload", "start", "side", "runs",
                "settled p/+", "sett_true p/+", "on_target p/+", "median s p/+");
  }
  auto line = [&](const std::string& payload, const std::string& dist, const std::string& side,
                  const Row& a, const Row& b) {
    if (markdown) {
      std::printf("| %s | %s | %s | %d | %s / **%s** | %s / %s | %s / %s | %s / %s |\n",
                  payload.c_str(), dist.c_str(), side.c_str(), a.runs,
                  percent(a.settled, a.runs).c_str(), percent(b.settled, b.runs).c_str(),
                  percent(a.settledTrue, a.runs).c_str(), percent(b.settledTrue, b.runs).c_str(),
                  percent(a.onTarget, a.runs).c_str(), percent(b.onTarget, b.runs).c_str(),
                  seconds(a.times).c_str(), seconds(b.times).c_str());
    } else {
      auto pair = [](const std::string& x, const std::string& y) { return x + " / " + y; };
      std::printf("%-8s %-5s %-4s %5d  %-15s %-15s %-15s %-15s\n", payload.c_str(), dist.c_str(),
                  side.c_str(), a.runs,
                  pair(percent(a.settled, a.runs), percent(b.settled, b.runs)).c_str(),
                  pair(percent(a.settledTrue, a.runs), percent(b.settledTrue, b.runs)).c_str(),
                  pair(percent(a.onTarget, a.runs), percent(b.onTarget, b.runs)).c_str(),
                  pair(seconds(a.times), seconds(b.times)).c_str());
    }
  };
  for (int p = 0; p < 3; ++p) {
    char payload[32];
    std::snprintf(payload, sizeof payload, "%g Nm", payloads[p]);
    Row pooled[2];
    for (int f = 0; f < 2; ++f)
      for (int side = 0; side < 2; ++side) {
        line(payload, distName[f], sideName[side], rows[0][p][f][side], rows[1][p][f][side]);
        pooled[0].add(rows[0][p][f][side]);
        pooled[1].add(rows[1][p][f][side]);
      }
    line(payload, "all", "both", pooled[0], pooled[1]);
  }
  return 0;
}
