#pragma once
// Sorting of short fixed-size arrays for flight code: insertion sort of the first n entries,
// no allocation, bounded by the array size.
#include <array>
#include <cstddef>

namespace spinhold {

/// Sorts v[0..n) ascending in place; n must not exceed N.
template <typename T, std::size_t N>
void sort_prefix(std::array<T, N>& v, const int n) {
  for (int i = 1; i < n; ++i) {
    const T key = v[static_cast<std::size_t>(i)];
    int j = i - 1;
    while (j >= 0 && v[static_cast<std::size_t>(j)] > key) {
      v[static_cast<std::size_t>(j + 1)] = v[static_cast<std::size_t>(j)];
      --j;
    }
    v[static_cast<std::size_t>(j + 1)] = key;
  }
}

}  // namespace spinhold
