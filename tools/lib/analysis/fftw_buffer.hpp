// Private to the .cpp files of gfdr_analysis: RAII for FFTW buffers and plans.
#pragma once

#include <fftw3.h>

#include <cstddef>
#include <new>

namespace gfdr::analysis::detail {

template <typename T>
class FftwBuffer {
  public:
    explicit FftwBuffer(std::size_t size)
        : data_(static_cast<T*>(fftw_malloc(sizeof(T) * (size == 0 ? 1 : size)))), size_(size) {
        if (!data_) throw std::bad_alloc();
    }
    ~FftwBuffer() { fftw_free(data_); }
    FftwBuffer(const FftwBuffer&) = delete;
    FftwBuffer& operator=(const FftwBuffer&) = delete;
    T* data() const { return data_; }
    std::size_t size() const { return size_; }
    T& operator[](std::size_t i) const { return data_[i]; }

  private:
    T* data_;
    std::size_t size_;
};

class FftwPlan {
  public:
    explicit FftwPlan(fftw_plan plan) : plan_(plan) {
        if (!plan_) throw std::bad_alloc();
    }
    ~FftwPlan() { fftw_destroy_plan(plan_); }
    FftwPlan(const FftwPlan&) = delete;
    FftwPlan& operator=(const FftwPlan&) = delete;
    // FFTW_ESTIMATE plans: deterministic, and cheap to make for one-off sizes.
    void execute() const { fftw_execute(plan_); }

  private:
    fftw_plan plan_;
};

// Smallest n' ≥ n of the form 2^a 3^b 5^c, where FFTW is fastest.
inline std::size_t fast_fft_length(std::size_t n) {
    for (std::size_t m = n < 1 ? 1 : n;; ++m) {
        std::size_t r = m;
        for (std::size_t p : {2u, 3u, 5u})
            while (r % p == 0) r /= p;
        if (r == 1) return m;
    }
}

} // namespace gfdr::analysis::detail
