#pragma once
// The faults the emulator injects on demand (docs/emulator.md lists what each looks like on the
// wire), and the set of those active now.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ps::emu {

enum class Fault {
  kEncoderSilence,       // no reply to '4'
  kEncoderGarbage,       // a line of non-hex junk
  kEncoderPartial,       // half a frame, no line end
  kEncoderBadCrc,        // a frame with a wrong CRC
  kEncoderFrozen,        // valid frames whose position never changes
  kEncoderDisconnected,  // "Encoder BiSS timeout error": the interface without its encoder head
  kDriveSilence,         // commands heard and executed, nothing sent back
  kDriveGarbage,         // commands executed, random bytes instead of echo and reply
  kDrivePartial,         // echo and value without the reply's terminator
  kDriveQueryError,      // '?' to every command (EC 21), except EC and the MO=0 safe stop
  kDriveLatchedFault,    // the drive latches an over-current fault: motor off, MO=1 refused
  kHangup,               // both master ends closed until "reopen"
};

[[nodiscard]] std::string_view faultName(Fault fault);
[[nodiscard]] std::optional<Fault> faultFromName(std::string_view name);
[[nodiscard]] std::string faultNameList();  // "encoder-silence, encoder-garbage, …"

class FaultSet {
 public:
  [[nodiscard]] bool has(Fault fault) const;
  void insert(Fault fault);  // becomes the latest even when already active
  void remove(Fault fault);
  void clear();
  [[nodiscard]] bool empty() const { return m_active.empty(); }
  // In the order they were injected, the latest last.
  [[nodiscard]] const std::vector<Fault>& active() const { return m_active; }
  [[nodiscard]] std::optional<Fault> latest() const;

 private:
  std::vector<Fault> m_active;
};

}  // namespace ps::emu
