#pragma once
// Which machine code of the crowd kernel's pair loop this process runs. The loop is compiled
// for AVX-512 (x86-64-v4), AVX2 (x86-64-v3) and baseline x86-64 (target_clones in
// crowd_kernel.cpp) and the loader picks the best the CPU has; a -march=native build
// (SWEEP_NATIVE) compiles the whole engine for the CPU it is built on. The clones with FMA
// round differently from the one without, so the variant can change a run's numbers.

#include <string>

namespace sweep::engine {

/// The clone the loader picked: "x86-64-v4", "x86-64-v3" or "x86-64"; with
/// " -march=native" appended in a native build.
std::string kernel_variant();

/// The variant as a run's identity names it: "" for the default (a portable build's
/// x86-64-v4 or x86-64-v3 clone, which give the same bits and made every run id before the
/// variant was recorded), else kernel_variant(): the baseline clone (no FMA) and native
/// builds make runs of their own, and reuse none of the default's.
std::string kernel_variant_identity();

}  // namespace sweep::engine
