#pragma once
// The real BytePort: a serial device through QSerialPort, read on the owner's thread. Writes go
// through ::write on the port's descriptor instead, because QSerialPort is not thread safe and
// the drive's watchdog writes from its own thread (docs/serial-rig.md, The watchdog, and thread
// safety).
#include <QSerialPort>
#include <memory>
#include <string>
#include <string_view>

#include "devices/byte_port.h"

namespace ps {

class SerialBytePort final : public BytePort {
 public:
  SerialBytePort() = default;
  ~SerialBytePort() override;

  [[nodiscard]] std::string open(const std::string& device, const std::string& path,
                                 int baudRate) override;
  void close() override;
  [[nodiscard]] bool isOpen() const override;

  [[nodiscard]] std::string write(std::string_view bytes, int timeoutMs) override;
  bool waitForReadyRead(int timeoutMs) override;
  [[nodiscard]] std::string readAll() override;

  [[nodiscard]] std::string failure() override;
  void clearFailure() override;

 private:
  std::unique_ptr<QSerialPort> m_port;
  int m_fd = -1;  // the port's descriptor while open, for write()
};

}  // namespace ps
