#pragma once
// positioner-bench's output: the human report or one JSON object.
#include <string>
#include <vector>

#include "runner_bench.h"

namespace ps::bench {

struct BenchReport {
  bool quick = false;
  int repeat = 0;
  PaperSetup setup;
  std::vector<std::string> forced;
  MemoryResult memory;
  std::vector<ControllerRow> controllers;
  FigureResult figures;

  [[nodiscard]] const ControllerRow& headline() const;  // the switching PID's row
  [[nodiscard]] bool singlePass() const;
};

void printJson(const BenchReport& report);
void printText(const BenchReport& report);

}  // namespace ps::bench
