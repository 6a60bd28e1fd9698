// Replays fuzz corpora without libFuzzer: linked with one fuzz target (fuzz/<reader>_fuzz.cpp) into
// <reader>_replay, it runs LLVMFuzzerTestOneInput on every regular file under each argument (a file
// or a folder, searched recursively, in sorted order so runs are reproducible). ctest runs it on
// fuzz/corpus/<reader> on every build, so a crash that libFuzzer once found stays fixed.
// A crash or an escaping exception ends the process (the file being replayed is printed first).
// Hangs and memory blow-ups fail fast instead of stalling ctest or starving the machine: each input
// gets kSecondsPerInput (SIGALRM ends the process) and, outside sanitizer builds (whose shadow
// memory needs a huge address space), the address space is capped at kAddressSpaceBytes, so a
// runaway allocation becomes an uncaught std::bad_alloc.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

constexpr unsigned kSecondsPerInput = 20;
constexpr rlim_t kAddressSpaceBytes = rlim_t(4) << 30;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

extern "C" void onAlarm(int) {
  const char message[] = "replay: input timed out (a hang)\n";
  (void)!::write(2, message, sizeof(message) - 1);
  ::_exit(124);
}

std::vector<std::filesystem::path> inputsOf(const std::filesystem::path& arg) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(arg)) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(arg)) {
      if (entry.is_regular_file()) files.push_back(entry.path());
    }
  } else if (std::filesystem::is_regular_file(arg)) {
    files.push_back(arg);
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR_OR_FILE...\n", argv[0]);
    return 2;
  }
  if (!kSanitized) {
    const rlimit limit{kAddressSpaceBytes, kAddressSpaceBytes};
    ::setrlimit(RLIMIT_AS, &limit);
  }
  std::signal(SIGALRM, onAlarm);
  std::size_t count = 0;
  for (int i = 1; i < argc; ++i) {
    const auto files = inputsOf(argv[i]);
    if (files.empty()) {
      std::fprintf(stderr, "%s: no corpus files in %s\n", argv[0], argv[i]);
      return 2;  // an empty or misspelt corpus must not pass silently
    }
    for (const auto& file : files) {
      std::ifstream in(file, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
      std::fprintf(stderr, "replay %s (%zu bytes)\n", file.c_str(), bytes.size());
      std::fflush(stderr);
      ::alarm(kSecondsPerInput);
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ::alarm(0);
      ++count;
    }
  }
  std::fprintf(stderr, "%s: %zu inputs replayed, no crash\n", argv[0], count);
  return 0;
}
