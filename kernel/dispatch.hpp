// Run-time SIMD dispatch: how a lane-generic kernel becomes code for every
// target the package is built for.
//
// dtraj is built for the portable x86-64 baseline; the batch paths are
// compiled once more for each SIMD target Highway builds (CMakeLists.txt:
// AVX-512, AVX2, and the baseline, Highway's SCALAR target with one lane),
// and the best target the CPU supports is chosen the first time a batch path
// runs (hwy/foreach_target.h, HWY_DYNAMIC_DISPATCH). Each pass defines the
// target's code in dtraj::HWY_NAMESPACE under that target's code-generation
// attributes (#pragma GCC target, HWY_BEFORE_NAMESPACE).
//
// The kernels' templates (kernel/*.hpp, geometry/rebound.hpp, ...) are
// defined once, outside those regions: GCC gives a function the target of
// the place it is defined, so an instantiation of, say, Derivatives<V> for
// an AVX2 lane type, emitted on its own, would be baseline code calling the
// AVX2 lane operations out of line. The root of each hot path is therefore
// a per-target function marked DTRAJ_TARGET_FLATTEN: GCC inlines its whole
// call tree into it, and so into the target's code. What a flattened root
// does not inline (virtual calls, out-of-line scalar functions) takes no
// lane types. tests/kernel/dispatch_symbols checks the objects for any lane
// template left out of line.
//
// A type with a target's vectors in it is never held in a std container or
// made with new: GCC 12 allocates those at the default 16-byte alignment
// inside a target's region, and the target's aligned loads then fault. Such
// arrays come from hwy::AllocateAligned (64-byte aligned), built in place.
//
// Templates instantiated with double stay where they are defined: they are
// baseline code wherever they are used, so no target's instructions leak
// into the code every CPU runs.
#pragma once

#define DTRAJ_TARGET_FLATTEN __attribute__((flatten))
