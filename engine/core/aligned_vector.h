#pragma once
//! std::vector with 64-byte aligned storage (a cache line, one AVX-512 register).

#include <cstddef>
#include <new>
#include <vector>

namespace platoon {

template <class T>
struct CacheAligned {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  CacheAligned() = default;
  template <class U>
  CacheAligned(const CacheAligned<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, kAlign); }
  template <class U>
  bool operator==(const CacheAligned<U>&) const { return true; }
};

using AlignedDoubles = std::vector<double, CacheAligned<double>>;
using AlignedFloats = std::vector<float, CacheAligned<float>>;

}  // namespace platoon
