// The vector kernels are built three times (AVX-512, AVX2, the x86-64
// baseline) and the loader picks one (target_clones): the same operations in
// each, no FMA (-ffp-contract=off), so the same bits (docs/choices.md,
// "Batches"). Not under ThreadSanitizer, whose runtime is not ready when the
// loader runs the clones' resolvers.
#pragma once

#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define TPDM_NO_TARGET_CLONES 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define TPDM_NO_TARGET_CLONES 1
#endif

#if defined(TPDM_NO_TARGET_CLONES)
#define TPDM_CLONES
#else
#define TPDM_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
