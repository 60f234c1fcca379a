#pragma once
// The byte stream ElmoDrive and E201Encoder talk through: what they need of a serial port, and
// no more. SerialBytePort (serial_byte_port.h) is the real one over QSerialPort, every device's
// default; tests give a device an in-process scripted peer instead (tests/support).
//
// Synchronous, without an event loop: a device waits for bytes with waitForReadyRead() under its
// own deadlines. Used on one thread, except write(): the drive's watchdog writes from its own
// thread, so write() may run on another thread than the reads; the device makes sure it never
// runs concurrently with itself, open() or close().
#include <string>
#include <string_view>

namespace ps {

class BytePort {
 public:
  BytePort() = default;
  virtual ~BytePort() = default;
  BytePort(const BytePort&) = delete;
  BytePort& operator=(const BytePort&) = delete;

  // Opens `path` read-write at baudRate, 8N1, no flow control, with nothing buffered. Empty on
  // success; otherwise why, naming the device and the path ("drive: cannot open /dev/pts/3: …").
  [[nodiscard]] virtual std::string open(const std::string& device, const std::string& path,
                                         int baudRate) = 0;
  virtual void close() = 0;
  [[nodiscard]] virtual bool isOpen() const = 0;

  // Writes all of `bytes`, waiting at most timeoutMs while the output is full. Empty on success;
  // otherwise why ("output blocked for 100 ms", or the system's reason).
  [[nodiscard]] virtual std::string write(std::string_view bytes, int timeoutMs) = 0;
  // True when received bytes wait to be read, after waiting at most timeoutMs for some.
  virtual bool waitForReadyRead(int timeoutMs) = 0;
  [[nodiscard]] virtual std::string readAll() = 0;

  // Empty while the port is healthy (or closed); otherwise what failed (a hang-up, an unplugged
  // adapter). A wait that timed out is not a failure.
  [[nodiscard]] virtual std::string failure() = 0;
  virtual void clearFailure() = 0;
};

}  // namespace ps
