// A zero-filled array from calloc. A large one comes from the kernel as zero
// pages, faulted in by whichever worker first writes each page, instead of being
// cleared up front by the thread that sets a render up: std::vector's fill of a
// 640 x 480 render's outputs took 3.5 ms before a 1-spp render of about 25.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>

namespace tracer {

template <typename T>
class ZeroBuffer {
    static_assert(std::is_trivially_copyable_v<T>, "all-zero bytes must be a valid T");

  public:
    ZeroBuffer() = default;
    explicit ZeroBuffer(size_t n)
        : data_(static_cast<T *>(std::calloc(n > 0 ? n : 1, sizeof(T)))), size_(n) {
        if (!data_) throw std::bad_alloc();
    }

    T &operator[](size_t i) { return data_.get()[i]; }
    const T &operator[](size_t i) const { return data_.get()[i]; }
    T *data() { return data_.get(); }
    const T *data() const { return data_.get(); }
    size_t size() const { return size_; }
    // Hands the array to the caller, who frees it with std::free.
    T *release() {
        size_ = 0;
        return data_.release();
    }

  private:
    struct Free {
        void operator()(T *p) const { std::free(p); }
    };
    std::unique_ptr<T, Free> data_;
    size_t size_ = 0;
};

}  // namespace tracer
