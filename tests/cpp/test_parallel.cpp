// parallel_for and the cores it uses: every index once; the cores are the process's affinity.
#include <catch2/catch.hpp>

#include <atomic>
#include <thread>
#include <vector>

#include "meshseq/parallel.h"

using namespace meshseq;

TEST_CASE("parallel_for does every index once", "[parallel]") {
  for (std::size_t n : {0u, 1u, 7u, 1000u}) {
    std::vector<std::atomic<int>> done(n);
    parallel_for(n, [&](std::size_t i) { ++done[i]; });
    for (const auto& d : done) CHECK(d.load() == 1);
  }
}

TEST_CASE("The usable cores are at least one and no more than the machine has", "[parallel]") {
  const unsigned c = usable_cores();
  CHECK(c >= 1);
  if (std::thread::hardware_concurrency() > 0) CHECK(c <= std::thread::hardware_concurrency());
}

// Run by ctest under `taskset -c 0` (CMakeLists.txt): one core allowed, one core used.
TEST_CASE("Under an affinity of one core the usable cores are one", "[.affinity]") {
  CHECK(usable_cores() == 1);
}
