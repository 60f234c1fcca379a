#pragma once
// The results of positioner-cli study: a text table of the cells, one JSON document
//   {"command": "study", "plan": {…the plan file…}, "runs_done", "runs_total", "partial",
//    "cells": [{…rates, intervals, settling times, histogram…}], "runs": [{cell, θ0, seed, …}]}
// and two CSV files (study-cells.csv, study-runs.csv) with the same columns.
#include <QByteArray>
#include <QString>

#include "experiment/study.h"

namespace ps::cli {

[[nodiscard]] QString studyText(const StudyPlan& plan, const StudyResult& result);
[[nodiscard]] QByteArray studyJson(const StudyPlan& plan, const StudyResult& result);
// Writes both files into dir, each atomically; the reason when one cannot be written.
[[nodiscard]] QString writeStudyCsvs(const QString& dir, const StudyResult& result);

}  // namespace ps::cli
