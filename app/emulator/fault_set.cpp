#include "emulator/fault_set.h"

#include <algorithm>
#include <array>
#include <utility>

namespace ps::emu {
namespace {

constexpr std::array<std::pair<Fault, std::string_view>, 12> kNames = {{
    {Fault::kEncoderSilence, "encoder-silence"},
    {Fault::kEncoderGarbage, "encoder-garbage"},
    {Fault::kEncoderPartial, "encoder-partial"},
    {Fault::kEncoderBadCrc, "encoder-bad-crc"},
    {Fault::kEncoderFrozen, "encoder-frozen"},
    {Fault::kEncoderDisconnected, "encoder-disconnected"},
    {Fault::kDriveSilence, "drive-silence"},
    {Fault::kDriveGarbage, "drive-garbage"},
    {Fault::kDrivePartial, "drive-partial"},
    {Fault::kDriveQueryError, "drive-query-error"},
    {Fault::kDriveLatchedFault, "drive-latched-fault"},
    {Fault::kHangup, "hangup"},
}};

}  // namespace

std::string_view faultName(Fault fault) {
  for (const auto& [f, name] : kNames)
    if (f == fault) return name;
  return "unknown";
}

std::optional<Fault> faultFromName(std::string_view name) {
  for (const auto& [f, n] : kNames)
    if (n == name) return f;
  return std::nullopt;
}

std::string faultNameList() {
  std::string list;
  for (const auto& entry : kNames) {
    if (!list.empty()) list += ", ";
    list += entry.second;
  }
  return list;
}

bool FaultSet::has(Fault fault) const {
  return std::find(m_active.begin(), m_active.end(), fault) != m_active.end();
}

void FaultSet::insert(Fault fault) {
  remove(fault);
  m_active.push_back(fault);
}

void FaultSet::remove(Fault fault) { std::erase(m_active, fault); }

void FaultSet::clear() { m_active.clear(); }

std::optional<Fault> FaultSet::latest() const {
  if (m_active.empty()) return std::nullopt;
  return m_active.back();
}

}  // namespace ps::emu
