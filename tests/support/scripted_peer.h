#pragma once
// A scripted device in-process, behind the BytePort seam (devices/byte_port.h): no pty, no
// thread. What a device writes is cut into requests (at `terminator`, ';' for the drive, or one
// byte each with terminator 0, the encoder's '4') and answered by the handler at once; the
// answer's chunks become readable in order, each delayMs after the one before, as a peer that
// sleeps and then writes would send them. port() hands a device one connection to the peer.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "devices/byte_port.h"
#include "peer_scripts.h"

namespace ps::test {

class ScriptedPeer {
 public:
  using Handler = PeerHandler;

  explicit ScriptedPeer(char terminator) : m_state(std::make_shared<State>()) {
    m_state->terminator = terminator;
  }

  // What the device's settings name as the port; fault texts quote it.
  [[nodiscard]] const std::string& path() const { return m_path; }
  void setHandler(Handler handler) {
    const std::lock_guard lock(m_state->mutex);
    m_state->handler = std::move(handler);
  }
  // The requests so far, in order.
  [[nodiscard]] std::vector<std::string> log() const {
    const std::lock_guard lock(m_state->mutex);
    return m_state->log;
  }
  [[nodiscard]] std::unique_ptr<BytePort> port() const { return std::make_unique<Port>(m_state); }

 private:
  using Clock = std::chrono::steady_clock;
  // Chunks written one after another are read one after another, as through a pty: a reply
  // cut into pieces reaches the device in pieces.
  static constexpr Clock::duration kChunkGap = std::chrono::microseconds(100);

  struct Pending {
    std::string bytes;
    Clock::time_point due;
  };
  struct State {
    std::mutex mutex;
    std::condition_variable arrived;
    char terminator = 0;
    Handler handler;
    std::vector<std::string> log;
    std::string request;          // bytes since the last terminator
    std::deque<Pending> pending;  // the answers not read yet, due times ascending
    Clock::time_point lastDue;    // the last chunk's: the next cannot come before it

    void receive(std::string_view bytes) {
      for (const char byte : bytes) {
        request += byte;
        if (terminator != 0 && byte != terminator) continue;
        log.push_back(std::exchange(request, {}));
        if (handler) answer(handler(log.back()));
      }
      arrived.notify_all();
    }
    void answer(const std::vector<Chunk>& chunks) {
      Clock::time_point due = std::max(Clock::now(), lastDue);
      for (std::size_t i = 0; i < chunks.size(); ++i) {
        due +=
            std::chrono::milliseconds(chunks[i].delayMs) + (i > 0 ? kChunkGap : Clock::duration{});
        if (!chunks[i].bytes.empty()) pending.push_back({chunks[i].bytes, due});
      }
      lastDue = due;
    }
    [[nodiscard]] bool readable() const {
      return !pending.empty() && pending.front().due <= Clock::now();
    }
  };

  class Port final : public BytePort {
   public:
    explicit Port(std::shared_ptr<State> state) : m_state(std::move(state)) {}
    std::string open(const std::string&, const std::string&, int) override {
      const std::lock_guard lock(m_state->mutex);
      m_state->pending.clear();  // as SerialBytePort clears what the port buffered
      m_open = true;
      return {};
    }
    void close() override { m_open = false; }
    [[nodiscard]] bool isOpen() const override { return m_open; }
    std::string write(std::string_view bytes, int) override {
      if (!m_open) return "the port is not open";
      const std::lock_guard lock(m_state->mutex);
      m_state->receive(bytes);
      return {};
    }
    bool waitForReadyRead(int timeoutMs) override {
      std::unique_lock lock(m_state->mutex);
      const Clock::time_point deadline = Clock::now() + std::chrono::milliseconds(timeoutMs);
      while (!m_state->readable() && Clock::now() < deadline) {
        const Clock::time_point next =
            m_state->pending.empty() ? deadline : std::min(deadline, m_state->pending.front().due);
        m_state->arrived.wait_until(lock, next);
      }
      return m_state->readable();
    }
    std::string readAll() override {
      const std::lock_guard lock(m_state->mutex);
      std::string bytes;
      while (m_state->readable()) {
        bytes += m_state->pending.front().bytes;
        m_state->pending.pop_front();
      }
      return bytes;
    }
    std::string failure() override { return {}; }
    void clearFailure() override {}

   private:
    std::shared_ptr<State> m_state;
    std::atomic<bool> m_open{false};  // write() may come from another thread
  };

  std::shared_ptr<State> m_state;
  std::string m_path = "scripted-peer";
};

}  // namespace ps::test
