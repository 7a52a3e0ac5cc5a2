#pragma once
/* @file export.h
 * SURGE_API marks the declarations libsurge.so exports. The library's objects are compiled
 * with hidden visibility (-fvisibility=hidden -fvisibility-inlines-hidden), so the internals
 * (core/src, simd/, parallel/) stay out of its dynamic symbol table and only what is marked
 * is its ABI: the public API declared in the installed headers. Classes are marked
 * whole, so their typeinfo and vtables are shared with user code (a surge::Error thrown by
 * the library is caught by `catch (const surge::Error&)` in the program). The static
 * library is built from the same objects; there the attribute changes nothing.
 * C-compatible, so C headers may use it too. */

#if defined(__GNUC__) || defined(__clang__)
#define SURGE_API __attribute__((visibility("default")))
#else
#define SURGE_API
#endif
