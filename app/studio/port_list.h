#pragma once
// The Devices dock's pick lists of serial ports: the stable names the udev rule of
// docs/serial-usage.md gives the adapters (/dev/positioner-drive, /dev/positioner-encoder) first,
// when they exist, with the tty each points to, then the ports QSerialPortInfo found.
#include <QList>
#include <QString>

namespace ps {

enum class PortRole { kNone, kDrive, kEncoder };

struct FoundPort {
  QString location;     // "/dev/ttyUSB0"
  QString description;  // "FT232R USB UART", or ""
};

struct PortChoice {
  QString location;  // what goes into the path field
  QString label;     // "/dev/positioner-drive → /dev/ttyUSB0", "/dev/ttyACM0 — STM32 …"
  PortRole role = PortRole::kNone;  // a stable name: the device it names
};

inline constexpr char kDriveLinkName[] = "positioner-drive";
inline constexpr char kEncoderLinkName[] = "positioner-encoder";

// The stable names present in devDir ("/dev"; a dangling link is left out), then `found` in its
// order.
[[nodiscard]] QList<PortChoice> portChoices(const QList<FoundPort>& found,
                                            const QString& devDir = QStringLiteral("/dev"));

}  // namespace ps
