#pragma once
// The machine code the vectorized loops are compiled for: AVX-512 (x86-64-v4), AVX2
// (x86-64-v3) and baseline x86-64; the loader picks the best the CPU has (kernel_variant.hpp).
// A build with SWEEP_AVX2_ONLY (for benchmarks) leaves the AVX-512 clone out, so that an
// AVX-512 machine runs the code an AVX2 machine runs, with the same bits.

#ifdef SWEEP_WITHOUT_AVX512_CLONE
#define SWEEP_KERNEL_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define SWEEP_KERNEL_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
