#include "version/version.h"

#include <cstdio>
#include <cstring>

namespace ps {

const char* projectVersion() { return POSITIONER_PROJECT_VERSION; }

std::string versionText() {
  std::string text = projectVersion();
  if (const char* commit = gitCommit(); *commit != '\0')
    text += std::string(" (git ") + commit + ")";
  return text;
}

std::string versionLine(std::string_view program) {
  return std::string(program) + ' ' + versionText() + '\n';
}

std::string compilerName() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("GCC ") + __VERSION__;
#else
  return "unknown";
#endif
}

bool isVersionRequest(int argc, const char* const* argv) {
  return argc == 2 && std::strcmp(argv[1], "--version") == 0;
}

int printVersion(std::string_view program) {
  std::fputs(versionLine(program).c_str(), stdout);
  return 0;
}

}  // namespace ps
