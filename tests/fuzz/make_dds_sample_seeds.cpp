// Writes the dds_sample fuzz target's seeds (dds_sample_seeds.hpp) into the folder given:
//   build/release/tests/fuzz/make_dds_sample_seeds tests/fuzz/corpus/dds_sample
#include <cstdio>
#include <filesystem>

#include "dds_sample_seeds.hpp"
#include "fuzz_support.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_dds_sample_seeds DIR\n");
    return 2;
  }
  std::filesystem::create_directories(argv[1]);
  const aerobat::fuzz::SampleCodec codec;
  for (const auto& [name, bytes] : aerobat::fuzz::ddsSampleSeeds(codec)) {
    aerobat::fuzz::writeFile(std::filesystem::path(argv[1]) / name, bytes);
    std::printf("%s: %zu bytes\n", name.c_str(), bytes.size());
  }
  return 0;
}
