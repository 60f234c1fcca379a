#pragma once
// The preset catalog of resources/presets.json (plants, payloads, Table III gains, Table IV
// tunings), read with Qt's JSON classes and checked before anything uses it.
#include <QString>
#include <map>
#include <string>
#include <vector>

#include "experiment/paper_scenarios.h"

namespace ps {

struct PlantPreset {
  std::string description;
  PlantParams plant;
  EncoderParams encoder;
};

struct PresetCatalog {
  std::map<std::string, PlantPreset> plants;
  std::vector<PayloadCalibrationPoint> payloads;
  std::vector<std::string> payloadNames;
  PidGains gains;
  CascadeGains cascade;
  std::map<int, ResetParams> resetTunings;

  // The paper's setup on a plant preset; the preset must exist.
  [[nodiscard]] PaperSetup paperSetup(const std::string& plantPreset = "paper-rig") const;
};

struct PresetLoadResult {
  PresetCatalog catalog;
  QString error;  // empty on success
};

// The catalog compiled into the binaries (":/presets/presets.json").
[[nodiscard]] PresetLoadResult loadBuiltinPresets();
[[nodiscard]] PresetLoadResult loadPresetsFromJson(const QByteArray& json);

}  // namespace ps
