#pragma once
// The serial rig's fault policy under load (docs/serial-rig.md, "Faults"):
//  - soak: the live session over the emulator with the default SerialSettings for M minutes of
//    moves and jogs while `loadThreads` busy threads keep the cores loaded; every fault is a
//    false trip (nothing was injected): counted, printed, cleared, and the soak goes on;
//  - faults: each fault the emulator can inject, during a move: the time from the injection to
//    the rig's latched fault and to the emulated drive reporting TC=0 / MO=0.
namespace ps::bench {

// loosest: the widest bounds the settings accept, to measure the tails the defaults must exceed.
int runSoak(double minutes, int loadThreads, bool loosest);
int runFaultLatencies(int loadThreads);
// Only the host-stall probe (devices/host_stall_monitor.h) for `seconds`: what the machine itself
// loses.
int runHostStalls(double seconds, int loadThreads);

}  // namespace ps::bench
