// libFuzzer target: any argument vector (the input split at NUL bytes) is split into
// floe's and PETSc's and read, or refused with std::invalid_argument; nothing else may
// escape or crash. PETSc's share ends in a null pointer and no argument goes missing.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "driver/args.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words{"floe"};
  std::string word;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      words.push_back(word), word.clear();
    } else {
      word += char(data[i]);
    }
  }
  words.push_back(word);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(&w[0]);
  argv.push_back(nullptr);
  std::vector<char*> ours, petsc;
  floe::split_args(int(words.size()), argv.data(), ours, petsc);
  if (petsc.empty() || petsc.back() != nullptr) std::abort();
  if (ours.size() + petsc.size() - 1 != words.size()) std::abort();
  try {
    floe::parse_args(ours);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
