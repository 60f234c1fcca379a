#pragma once
// The application's name and version for every binary (docs/architecture.md, "Installation,
// packaging and versions"): the CMake project version, and the git commit the build was made
// from when the source is a git checkout (generated before each build by cmake/git_commit.cmake,
// so it does not go stale). Plain C++: core and the benches without Qt use it too.
#include <string>
#include <string_view>

namespace ps {

inline constexpr char kAppName[] = "Positioner Studio";

// "0.1.0": PROJECT_VERSION of the top CMakeLists.txt.
[[nodiscard]] const char* projectVersion();
// `git describe --always --dirty` of the checkout ("3d7b324", "3d7b324-dirty"); "" when the
// build was not made from a git checkout.
[[nodiscard]] const char* gitCommit();
// "0.1.0 (git 3d7b324)", or "0.1.0" without a commit.
[[nodiscard]] std::string versionText();
// What `PROGRAM --version` prints: "positioner-cli 0.1.0 (git 3d7b324)\n".
[[nodiscard]] std::string versionLine(std::string_view program);
// "GCC 12.2.0", "clang 14.0.6": the compiler of this build.
[[nodiscard]] std::string compilerName();

// For the mains whose own parsers know no --version (the docs tool, the benches): true when the
// command line is exactly `PROGRAM --version`.
[[nodiscard]] bool isVersionRequest(int argc, const char* const* argv);
// Prints versionLine(program) on stdout; returns the exit code, 0.
int printVersion(std::string_view program);

}  // namespace ps
