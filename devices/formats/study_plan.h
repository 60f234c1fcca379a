#pragma once
// Study plan files (docs/studies.md): a ps::StudyPlan as one JSON object with
// "format": "positioner-study-plan" and "version": 1, read strictly with JsonReader: an unknown
// or missing key, a bad value or a plan validatePlan refuses is an error naming its key path.
// A controller's gains and reset tuning default to the catalog's Table III and IV.
#include <QByteArray>
#include <QString>
#include <optional>

#include "devices/formats/presets.h"
#include "experiment/study.h"

namespace ps {

inline constexpr const char* kStudyPlanFormat = "positioner-study-plan";
inline constexpr int kStudyPlanVersion = 1;

struct StudyPlanLoad {
  std::optional<StudyPlan> plan;
  QString error;  // "starts.count: must be at least 2"; empty on success
};

[[nodiscard]] QByteArray studyPlanToJson(const StudyPlan& plan);
[[nodiscard]] StudyPlanLoad studyPlanFromJson(const QByteArray& json, const PresetCatalog& catalog);
// The file at path; its errors are prefixed with the path.
[[nodiscard]] StudyPlanLoad loadStudyPlanFile(const QString& path, const PresetCatalog& catalog);

}  // namespace ps
