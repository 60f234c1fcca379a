#include "emulator/pty_port.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace ps::emu {
namespace {

std::string systemError(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

}  // namespace

PtyPort::~PtyPort() { close(); }

std::string PtyPort::open() {
  close();
  const int master = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master < 0) return systemError("posix_openpt");
  std::array<char, 128> name{};
  if (grantpt(master) != 0 || unlockpt(master) != 0 ||
      ptsname_r(master, name.data(), name.size()) != 0) {
    const std::string why = systemError("grantpt/unlockpt/ptsname");
    ::close(master);
    return why;
  }
  const int slave = ::open(name.data(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave < 0) {
    const std::string why = systemError(name.data());
    ::close(master);
    return why;
  }
  termios tio{};
  if (tcgetattr(slave, &tio) != 0) {
    const std::string why = systemError("tcgetattr");
    ::close(slave);
    ::close(master);
    return why;
  }
  cfmakeraw(&tio);  // no echo, no line editing, no CR/LF translation: bytes as sent
  tio.c_cflag |= CLOCAL | CREAD;
  if (tcsetattr(slave, TCSANOW, &tio) != 0 ||
      fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK) != 0) {
    const std::string why = systemError("tcsetattr/fcntl");
    ::close(slave);
    ::close(master);
    return why;
  }
  m_master = master;
  m_slave = slave;
  m_path = name.data();
  return {};
}

void PtyPort::close() {
  if (m_master >= 0) ::close(m_master);
  if (m_slave >= 0) ::close(m_slave);
  m_master = -1;
  m_slave = -1;
}

std::string PtyPort::readAvailable(std::string* error) {
  std::string data;
  std::array<char, 512> buffer{};
  while (m_master >= 0) {
    const ssize_t n = ::read(m_master, buffer.data(), buffer.size());
    if (n > 0) {
      data.append(buffer.data(), static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    if (error) *error = n == 0 ? m_path + ": end of file" : systemError(m_path.c_str());
    close();
  }
  return data;
}

std::size_t PtyPort::write(std::string_view bytes) {
  while (m_master >= 0 && !bytes.empty()) {
    const ssize_t n = ::write(m_master, bytes.data(), bytes.size());
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;  // EAGAIN: the client's input queue is full; the rest is lost, as on a wire
  }
  return bytes.size();
}

}  // namespace ps::emu
