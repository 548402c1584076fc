// The parsers at the edge, as fuzz targets: arbitrary bytes in, and either an answer or a clean
// InputError out, never a crash, a hang or a broken invariant (abort() marks a finding).
// Built two ways (tests/fuzz/CMakeLists.txt): with libFuzzer under clang
// (-DCUSPIDAL_FUZZ=ON, ctest label `fuzz`), and as replay programs that run the seed corpus
// in every build.
#pragma once
#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
