// The driver of a fuzz target in the ordinary (g++) build, where libFuzzer is not available:
// runs every file of the seed corpus folders through LLVMFuzzerTestOneInput, then `-runs=N`
// inputs mutated from them with a fixed seed (bit flips, byte changes, insertions and
// deletions, nesting runs, valid deep nesting, tokens that break parsers, splices), so `make test` repeats the
// same short fuzz run on every machine. A crash, a sanitizer report or an abort fails the
// test. `make fuzz` builds the same targets with clang's libFuzzer for coverage-guided runs.
//
//   spec_json_fuzzer [-runs=N] [-seed=S] CORPUS_DIR...
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

constexpr size_t kMaxInputBytes = 1 << 20;

struct Random {  // splitmix64: the same sequence on every machine
  uint64_t state;
  uint64_t Next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  size_t Below(size_t n) { return n == 0 ? 0 : static_cast<size_t>(Next() % n); }
};

const char* const kTokens[] = {"{", "}", "[", "]", "\"", "\\", ",", ":", "null", "true", "-0", "1e400", "-1e400",
                               "NaN", "\"\\ud800\"", "\xff\xfe", "\xc3\x28", "\n", "ply\n", "end_header\n",
                               "element vertex 4294967295\n", "property float x\n", "format binary_little_endian 1.0\n",
                               "\"seed\":", "\"scene\":{", "\"display_name\":", "9223372036854775808", "%00", "/..", "//"};

// A balanced run of nesting as the value of a random member, the original value moved to a
// new member "x": `"k": [[[...]]], "x": v`. Still valid JSON, so it reaches past the parser
// (the deep documents that crashed the server were valid).
void NestValue(std::string& s, Random& random) {
  const size_t colon = s.find(':', random.Below(s.size() + 1));
  if (colon == std::string::npos) return;
  const size_t depth = random.Below(100000) + 1;
  const bool array = random.Below(2) == 0;
  std::string nested;
  if (array) {
    nested.append(depth, '[');
    nested.append(depth, ']');
  } else {
    for (size_t i = 0; i < depth; ++i) nested.append("{\"a\":");
    nested.append(1, '0');
    nested.append(depth, '}');
  }
  nested.append(",\"x\":");
  s.insert(colon + 1, nested);
}

void Mutate(std::string& s, const std::vector<std::string>& corpus, Random& random) {
  switch (random.Below(9)) {
    case 8:
      NestValue(s, random);
      break;
    case 0:
      if (!s.empty()) s[random.Below(s.size())] ^= static_cast<char>(1 << random.Below(8));
      break;
    case 1:
      if (!s.empty()) s[random.Below(s.size())] = static_cast<char>(random.Next());
      break;
    case 2:
      s.insert(random.Below(s.size() + 1), kTokens[random.Below(std::size(kTokens))]);
      break;
    case 3:
      if (!s.empty()) {
        const size_t at = random.Below(s.size());
        s.erase(at, random.Below(s.size() - at) + 1);
      }
      break;
    case 4:
      if (!s.empty()) {
        const size_t at = random.Below(s.size());
        s.insert(random.Below(s.size() + 1), s.substr(at, random.Below(64) + 1));
      }
      break;
    case 5: {  // a run of nesting, the shape that overflowed the stack
      const size_t at = random.Below(s.size() + 1);
      const char open = random.Below(2) ? '[' : '{';
      s.insert(at, std::string(random.Below(100000) + 1, open));
      break;
    }
    case 6:
      s.resize(random.Below(s.size() + 1));
      break;
    default:
      if (!corpus.empty()) {
        const std::string& other = corpus[random.Below(corpus.size())];
        s = s.substr(0, random.Below(s.size() + 1)) + other.substr(random.Below(other.size() + 1));
      }
      break;
  }
  if (s.size() > kMaxInputBytes) s.resize(kMaxInputBytes);
}

void Run(const std::string& input) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(input.data()), input.size());
}

}  // namespace

int main(int argc, char** argv) {
  long runs = 1000;
  uint64_t seed = 20261217;
  std::vector<std::string> corpus;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "-runs=", 6) == 0) {
      runs = std::strtol(argv[i] + 6, nullptr, 10);
    } else if (std::strncmp(argv[i], "-seed=", 6) == 0) {
      seed = std::strtoull(argv[i] + 6, nullptr, 10);
    } else {
      std::error_code error;
      for (const auto& entry : std::filesystem::directory_iterator(argv[i], error)) {
        std::ifstream file(entry.path(), std::ios::binary);
        std::ostringstream bytes;
        bytes << file.rdbuf();
        corpus.push_back(bytes.str());
      }
      if (error) {
        std::cerr << argv[0] << ": cannot read corpus folder " << argv[i] << ": " << error.message() << "\n";
        return 2;
      }
    }
  }
  if (corpus.empty()) corpus.push_back("");
  for (const std::string& input : corpus) Run(input);
  Random random{seed};
  for (long i = 0; i < runs; ++i) {
    std::string input = corpus[random.Below(corpus.size())];
    const size_t mutations = 1 + random.Below(4);
    for (size_t m = 0; m < mutations; ++m) Mutate(input, corpus, random);
    Run(input);
  }
  std::cout << argv[0] << ": " << corpus.size() << " corpus inputs and " << runs << " mutations, no crash\n";
  return 0;
}
