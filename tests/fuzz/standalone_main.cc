// The harnesses' main() where libFuzzer is not linked (g++ builds, ThreadSanitizer):
// runs LLVMFuzzerTestOneInput once on every file named, or in a folder named, so
// that every build runs the seed corpora and the kept crash inputs as regression
// cases. Prints how many inputs ran; a failing input aborts, as under libFuzzer.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

int RunFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot read\n", p.c_str());
    return 1;
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  // A copy of exactly the input's size, so that a read past its end is one past the buffer.
  std::vector<uint8_t> data(bytes.begin(), bytes.end());
  LLVMFuzzerTestOneInput(data.data(), data.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int ran = 0, bad = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path p(argv[i]);
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        bad += RunFile(f);
        ++ran;
      }
    } else {
      bad += RunFile(p);
      ++ran;
    }
  }
  std::printf("%s: %d inputs run\n", argc > 0 ? argv[0] : "harness", ran);
  return bad == 0 && ran > 0 ? 0 : 1;
}
