#include "selp/common/allocator.h"

#include <atomic>
#include <chrono>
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

void TrimFreedMemoryAbove(std::size_t threshold_bytes) {
#if defined(__GLIBC__)
  using Clock = std::chrono::steady_clock;
  static std::atomic<Clock::rep> last_check{0};
  const Clock::rep now = Clock::now().time_since_epoch().count();
  Clock::rep last = last_check.load();
  const Clock::rep second =
      std::chrono::duration_cast<Clock::duration>(std::chrono::seconds(1))
          .count();
  if (now - last < second || !last_check.compare_exchange_strong(last, now)) {
    return;
  }
  const struct mallinfo2 info = ::mallinfo2();
  if (info.fordblks > threshold_bytes) ::malloc_trim(0);
#else
  (void)threshold_bytes;
#endif
}

}  // namespace selp
