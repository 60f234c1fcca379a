#include "devices/serial_byte_port.h"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace ps {

namespace {

using Clock = std::chrono::steady_clock;

int remainingMs(Clock::time_point deadline) {
  const double ms = std::chrono::duration<double, std::milli>(deadline - Clock::now()).count();
  return ms <= 0.0 ? 0 : static_cast<int>(std::ceil(ms));
}

}  // namespace

SerialBytePort::~SerialBytePort() { close(); }

std::string SerialBytePort::open(const std::string& device, const std::string& path, int baudRate) {
  close();
  auto port = std::make_unique<QSerialPort>();
  port->setPortName(QString::fromStdString(path));
  if (!port->open(QIODevice::ReadWrite))
    return device + ": cannot open " + path + ": " + port->errorString().toStdString();
  const bool configured = port->setBaudRate(baudRate) && port->setDataBits(QSerialPort::Data8) &&
                          port->setParity(QSerialPort::NoParity) &&
                          port->setStopBits(QSerialPort::OneStop) &&
                          port->setFlowControl(QSerialPort::NoFlowControl);
  if (!configured) {
    std::string why = device + ": cannot set " + std::to_string(baudRate) + " 8N1 on " + path +
                      ": " + port->errorString().toStdString();
    port->close();
    return why;
  }
  port->clear();
  m_fd = static_cast<int>(port->handle());
  m_port = std::move(port);
  return {};
}

void SerialBytePort::close() {
  m_fd = -1;
  if (m_port) m_port->close();
  m_port.reset();
}

bool SerialBytePort::isOpen() const { return m_port && m_port->isOpen(); }

std::string SerialBytePort::write(std::string_view bytes, int timeoutMs) {
  if (m_fd < 0) return "the port is not open";
  const Clock::time_point deadline = Clock::now() + std::chrono::milliseconds(timeoutMs);
  while (!bytes.empty()) {
    const ssize_t n = ::write(m_fd, bytes.data(), bytes.size());
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      const int waitMs = remainingMs(deadline);
      if (waitMs == 0) return "output blocked for " + std::to_string(timeoutMs) + " ms";
      pollfd pfd{m_fd, POLLOUT, 0};
      (void)::poll(&pfd, 1, waitMs);
      continue;
    }
    return n == 0 ? "output full" : std::strerror(errno);
  }
  return {};
}

bool SerialBytePort::waitForReadyRead(int timeoutMs) {
  if (!isOpen()) return false;
  // Without an event loop nothing moves the kernel's bytes into QSerialPort but this wait.
  return m_port->bytesAvailable() > 0 || m_port->waitForReadyRead(timeoutMs);
}

std::string SerialBytePort::readAll() {
  if (!isOpen()) return {};
  const QByteArray data = m_port->readAll();
  return {data.constData(), static_cast<std::size_t>(data.size())};
}

std::string SerialBytePort::failure() {
  if (!m_port) return {};
  const QSerialPort::SerialPortError error = m_port->error();
  if (error == QSerialPort::NoError) return {};
  if (error == QSerialPort::TimeoutError) {
    m_port->clearError();
    return {};
  }
  const std::string text = m_port->errorString().toStdString();
  return text.empty() ? "error " + std::to_string(int(error)) : text;
}

void SerialBytePort::clearFailure() {
  if (m_port) m_port->clearError();
}

}  // namespace ps
