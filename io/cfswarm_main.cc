// cfswarm's main(): the command line (io/commands.h), and the last resort for what escapes it.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "io/commands.h"

namespace {

// An exception that escapes a thread (or a destructor) would call std::abort and print only
// libstdc++'s "terminate called after...": say what it was, and fail with status 1.
[[noreturn]] void OnTerminate() {
  const char* what = "an unknown error";
  std::string text;
  if (const std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      text = x.what();
      what = text.c_str();
    } catch (...) {
    }
  }
  std::fprintf(stderr, "cfswarm: internal error: %s\n", what);
  std::fflush(stderr);
  std::_Exit(1);
}

// glibc's allocator hands out the heap in 4 KiB pages, each first touched through a page fault,
// and on a virtual machine a fault costs microseconds: at 10^6 vehicles (about 7 GB) the faults
// were half of the setup. glibc's tunable glibc.malloc.hugetlb=1 lets the heap use transparent
// huge pages (2 MiB) where the system allows them (madvise or always), which measured setup at
// 10^6 vehicles twice as fast, but glibc reads it only when a process starts. So main runs its own
// executable once more with the tunable added (same process id, arguments and environment
// otherwise); if that fails, or the tunable is set already, it carries on as it is.
void UseHugePages(char** argv) {
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string before = tunables ? tunables : "";
  if (before.find(kTunable) != std::string::npos) return;
  const std::string after = (before.empty() ? "" : before + ":") + kTunable + "=1";
  if (::setenv("GLIBC_TUNABLES", after.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  if (tunables) {
    ::setenv("GLIBC_TUNABLES", before.c_str(), 1);
  } else {
    ::unsetenv("GLIBC_TUNABLES");
  }
}

}  // namespace

int main(int argc, char** argv) {
  UseHugePages(argv);
  std::set_terminate(OnTerminate);
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return cfswarm::RunCommandLine(std::vector<std::string>(argv + 1, argv + argc),
                                 ec ? std::string(argv[0]) : self.string());
}
