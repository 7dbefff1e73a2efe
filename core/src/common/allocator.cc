#include "selp/common/allocator.h"

#include <cstddef>  // defines __GLIBC__ on glibc systems

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace selp {

void RetainFreedMemory() {
#if defined(__GLIBC__)
  ::mallopt(M_TRIM_THRESHOLD, 512 << 20);
  ::mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum
  // Without a pad the heap still grows page by page on every build.
  ::mallopt(M_TOP_PAD, 64 << 20);
#endif
}

}  // namespace selp
