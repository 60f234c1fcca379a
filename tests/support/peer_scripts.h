#pragma once
// What a scripted peer answers, shared by the in-process peer (scripted_peer.h) and the pty peer
// of test_serial_pty: a handler gets each request (a drive command up to ';', or the encoder's
// poll byte) and returns the chunks to send back, each after its delay.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "devices/serial_settings.h"

namespace ps::test {

// Port settings for a device under test on a peer (in-process or pty), with short timeouts.
template <class Peer>
DrivePortSettings driveSettings(const Peer& peer) {
  DrivePortSettings s;
  s.path = peer.path();
  s.setupTimeoutMs = 300;
  return s;
}

template <class Peer>
EncoderPortSettings encoderSettings(const Peer& peer, int replyTimeoutMs = 50) {
  EncoderPortSettings s;
  s.path = peer.path();
  s.replyTimeoutMs = replyTimeoutMs;
  return s;
}

struct Chunk {
  std::string bytes;
  int delayMs = 0;  // before writing these bytes
};

using PeerHandler = std::function<std::vector<Chunk>(const std::string& request)>;

// A well-behaved drive with echo: values for the queries, empty for assignments.
inline std::string driveValue(const std::string& command, bool motorOn) {
  if (command == "VR;") return "peer drive 1.0";
  if (command == "IQ;") return "0.25";
  if (command == "SR;") return motorOn ? "16" : "0";
  if (command == "MF;" || command == "EC;") return "0";
  return {};
}

inline PeerHandler goodDrive() {
  auto motorOn = std::make_shared<bool>(false);
  return [motorOn](const std::string& command) -> std::vector<Chunk> {
    if (command == "MO=1;") *motorOn = true;
    if (command == "MO=0;") *motorOn = false;
    return {{command + driveValue(command, *motorOn) + ";"}};
  };
}

// A good drive, except for the commands `special` answers (nullopt: the good answer).
inline PeerHandler driveWith(
    std::function<std::optional<std::vector<Chunk>>(const std::string&)> special) {
  auto good = goodDrive();
  return [good, special](const std::string& command) {
    if (auto answer = special(command)) return *answer;
    return good(command);
  };
}

}  // namespace ps::test
