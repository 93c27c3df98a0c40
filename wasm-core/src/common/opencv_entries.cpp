#include "lumicap/opencv_entries.h"

#include <atomic>

namespace lumicap {

namespace {
std::atomic<std::uint64_t> gEntries{0};
}  // namespace

void countOpenCvEntry() { gEntries.fetch_add(1, std::memory_order_relaxed); }
std::uint64_t openCvEntryCount() { return gEntries.load(std::memory_order_relaxed); }

}  // namespace lumicap
