#include "emulator/drive_interpreter.h"

#include <array>
#include <charconv>
#include <cmath>
#include <optional>

#include "devices/codecs/elmo_codec.h"
#include "units.h"

namespace ps::emu {
namespace {

constexpr std::array<std::string_view, 9> kKnown = {"MO", "UM", "TC", "IQ", "SR",
                                                    "MF", "EC", "VR", "EO"};
constexpr std::array<std::string_view, 5> kReadOnly = {"IQ", "SR", "MF", "EC", "VR"};

bool isUpper(char c) { return c >= 'A' && c <= 'Z'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

template <std::size_t N>
bool contains(const std::array<std::string_view, N>& list, std::string_view item) {
  for (std::string_view entry : list)
    if (entry == item) return true;
  return false;
}

// A decimal number and nothing else ("0.5", "-1", "+2e-1").
std::optional<double> parseValue(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

// "[12]" at the start of text: its length, or 0 when text is not a well-formed index.
std::size_t indexLength(std::string_view text) {
  const std::size_t close = text.find(']');
  if (close == std::string_view::npos || close < 2) return 0;
  for (std::size_t i = 1; i < close; ++i)
    if (!isDigit(text[i])) return 0;
  return close + 1;
}

}  // namespace

DriveInterpreter::DriveInterpreter(EmulatedShaft& shaft, const FaultSet& faults, bool echo)
    : m_shaft(shaft), m_faults(faults), m_echo(echo) {}

DriveAnswer DriveInterpreter::refuse(int errorCode) {
  m_errorCode = errorCode;
  return {false, {}};
}

DriveAnswer DriveInterpreter::execute(std::string_view body, double tS) {
  if (body.size() < 2 || !isUpper(body[0]) || !isUpper(body[1])) return refuse(kBadCommand);
  const std::string_view mnemonic = body.substr(0, 2);
  std::string_view rest = body.substr(2);
  if (!contains(kKnown, mnemonic)) return refuse(kBadCommand);
  if (!rest.empty() && rest.front() == '[') {
    // Well-formed, but none of the emulated commands takes an index.
    return refuse(indexLength(rest) > 0 ? kBadIndex : kBadCommand);
  }
  if (rest.empty()) return query(mnemonic);
  if (rest.front() != '=') return refuse(kBadCommand);
  const std::optional<double> value = parseValue(rest.substr(1));
  if (!value) return refuse(kBadCommand);
  if (contains(kReadOnly, mnemonic)) return refuse(kNoMeaning);
  return assign(mnemonic, *value, tS);
}

DriveAnswer DriveInterpreter::query(std::string_view mnemonic) {
  if (mnemonic == "MO") return {true, m_motorOn ? "1" : "0"};
  if (mnemonic == "UM") return {true, "1"};
  if (mnemonic == "TC") return {true, ElmoCodec::formatNumber(m_torqueA)};
  if (mnemonic == "IQ") return {true, ElmoCodec::formatNumber(currentA())};
  if (mnemonic == "SR") return {true, std::to_string(statusRegister())};
  if (mnemonic == "MF") return {true, std::to_string(m_motorFault)};
  if (mnemonic == "EC") return {true, std::to_string(m_errorCode)};
  if (mnemonic == "VR") return {true, std::string(kVersion)};
  if (mnemonic == "EO") return {true, m_echo ? "1" : "0"};
  return refuse(kBadCommand);
}

DriveAnswer DriveInterpreter::assign(std::string_view mnemonic, double value, double tS) {
  const bool binary = value == 0.0 || value == 1.0;
  if (mnemonic == "MO") return binary ? setMotor(value == 1.0, tS) : refuse(kOutOfRange);
  if (mnemonic == "UM") return value == 1.0 ? DriveAnswer{} : refuse(kOutOfRange);  // torque only
  if (mnemonic == "EO") {
    if (!binary) return refuse(kOutOfRange);
    m_echo = value == 1.0;
    return {};
  }
  if (mnemonic == "TC") {
    if (std::abs(value) > kCurrentLimitA) return refuse(kOutOfRange);
    if (!m_motorOn) return refuse(kMotorMustBeOn);
    m_torqueA = value;
    ++m_torqueCount;
    m_shaft.drive(tS, true, value);
    return {};
  }
  return refuse(kBadCommand);
}

DriveAnswer DriveInterpreter::setMotor(bool on, double tS) {
  if (!on) {
    m_motorOn = false;
    m_torqueA = 0.0;
    m_shaft.drive(tS, false, 0.0);
    return {};
  }
  if (m_motorFault != 0U && m_faults.has(Fault::kDriveLatchedFault)) return refuse(kCannotStart);
  m_motorFault = 0;  // MO=1 clears a latched fault whose cause is gone
  if (!m_motorOn) {
    m_motorOn = true;
    m_torqueA = 0.0;
    m_shaft.drive(tS, true, 0.0);
  }
  return {};
}

void DriveInterpreter::latchFault(double tS) {
  m_motorFault = kMfPeakCurrent;
  m_motorOn = false;
  m_torqueA = 0.0;
  m_shaft.drive(tS, false, 0.0);
}

std::uint32_t DriveInterpreter::statusRegister() const {
  std::uint32_t bits = m_motorOn ? kSrMotorOn : 0U;
  if (m_motorFault != 0U) bits |= kSrProblem | kSrFaultLatched;
  return bits;
}

}  // namespace ps::emu
