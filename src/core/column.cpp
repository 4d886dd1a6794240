#include "core/column.hpp"

#include <cstdlib>
#include <cstring>

namespace booming::core::detail {

namespace {
constexpr std::size_t kPage = 4096;
constexpr std::size_t kStep = 128;  // two cache lines: 32 distinct offsets per page
std::atomic<std::uint32_t> next{0};
}  // namespace

void* allocateStaggered(std::size_t bytes) {
  const std::size_t offset = (next.fetch_add(1, std::memory_order_relaxed) % (kPage / kStep)) * kStep;
  // Room for the page alignment, the offset and the pointer malloc gave (stored just before the column).
  void* raw = std::malloc(bytes + kPage + offset + sizeof(void*));
  if (!raw) throw std::bad_alloc();
  const std::uintptr_t base = (reinterpret_cast<std::uintptr_t>(raw) + sizeof(void*) + kPage - 1) / kPage * kPage;
  auto* column = reinterpret_cast<unsigned char*>(base + offset);
  std::memcpy(column - sizeof(void*), &raw, sizeof(void*));
  return column;
}

void releaseStaggered(void* p) noexcept {
  if (!p) return;
  void* raw = nullptr;
  std::memcpy(&raw, static_cast<unsigned char*>(p) - sizeof(void*), sizeof(void*));
  std::free(raw);
}

}  // namespace booming::core::detail
