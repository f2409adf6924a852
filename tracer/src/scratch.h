// Room for up to N values of T that are each written before they are read. An
// array T[N] would construct all N first: a pixel's 16 camera rays and records,
// zeroed per pixel before the first was written, took 5% of a 4-spp render.
#pragma once

#include <new>
#include <type_traits>

namespace tracer {

template <typename T, int N>
class Scratch {
    static_assert(std::is_trivially_destructible_v<T>, "nothing is destroyed");

  public:
    Scratch() {}
    // Constructs item k as a copy of `value`.
    T &set(int k, const T &value) { return *new (&items_[k]) T(value); }
    T &operator[](int k) { return items_[k]; }
    const T &operator[](int k) const { return items_[k]; }
    T *data() { return items_; }

  private:
    union {
        T items_[N];
    };
};

}  // namespace tracer
