#pragma once
//! PLATOON_INLINE: for the small physics functions the kernel runs across SIMD lanes.
//! always_inline keeps each per-ISA kernel object from calling an out-of-line copy compiled for
//! another instruction set (the linker keeps one copy of an inline function, whichever it sees first).
#define PLATOON_INLINE inline __attribute__((always_inline))
//! A function GCC must keep out of line: a hot lane loop whose register allocation suffers when it
//! is inlined into a larger caller. (No kernel file uses it at present; kernel/step_body.inc's
//! rare-path record_hits spells out the attribute itself.)
#define PLATOON_NOINLINE __attribute__((noinline))
