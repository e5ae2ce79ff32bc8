#pragma once
// Large arrays (a model's vertices and triangles, a model file's bytes) in memory the kernel
// backs with transparent huge pages where it can: a first touch costs a page fault per page, and
// for models of millions of triangles 4 KiB pages make those faults much of the load time
// (BENCHMARKS.md "Loading large models").
#include <cstddef>
#include <vector>

namespace flypath {

// Asks for huge pages for the whole 2 MiB pages inside [data, data + bytes); ranges under
// 4 MiB are left alone. Only advice: memory and contents are unchanged, and it does nothing
// where the system has no transparent huge pages.
void adviseHugePages(const void* data, std::size_t bytes);

// Makes `array` hold exactly `count` default-initialised elements in memory advised for huge
// pages (the advice is given before the elements are first written). The old contents are
// dropped.
template <class T>
void allocateLarge(std::vector<T>& array, std::size_t count) {
    std::vector<T>().swap(array);
    array.reserve(count);
    adviseHugePages(array.data(), count * sizeof(T));
    array.resize(count);
}

// Reserves room for `count` elements, advised for huge pages when the array must grow.
template <class T>
void reserveLarge(std::vector<T>& array, std::size_t count) {
    if (count <= array.capacity()) return;
    array.reserve(count);
    adviseHugePages(array.data(), count * sizeof(T));
}

}  // namespace flypath
