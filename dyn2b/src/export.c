/* Emit one external definition of every inline kernel, under the same name,
 * so libdyn2b.{a,so} can be called without the headers (ctypes, FFI, or C
 * code compiled with -fno-inline).  See DYN2B_INLINE in common.h. */
#define DYN2B_INLINE
#define DYN2B_OUTLINE
#include "dyn2b/dyn2b.h"
