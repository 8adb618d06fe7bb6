// Event queues holding one pending event time per disk. Ties are broken by the disk index, so
// the pop order is a total order fixed by the event times alone: a queue rebuilt from a
// checkpoint pops exactly as the one that was saved.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace gfdr {

inline bool event_before(double time_a, std::uint32_t a, double time_b, std::uint32_t b) {
    return time_a < time_b || (time_a == time_b && a < b);
}

// Indexed binary min-heap: update(i, t) moves disk i's entry up or down, O(log N).
class HeapQueue {
  public:
    void reset(std::uint32_t size) {
        time_.assign(size, std::numeric_limits<double>::infinity());
        heap_.resize(size);
        position_.resize(size);
        for (std::uint32_t i = 0; i < size; ++i) heap_[i] = position_[i] = i;
    }
    std::uint32_t top() const { return heap_[0]; }
    double top_time() const { return time_[heap_[0]]; }
    double time(std::uint32_t i) const { return time_[i]; }

    void update(std::uint32_t i, double t) {
        const double old = time_[i];
        time_[i] = t;
        if (event_before(t, i, old, i))
            sift_up(position_[i]);
        else
            sift_down(position_[i]);
    }

  private:
    bool less(std::uint32_t slot_a, std::uint32_t slot_b) const {
        const std::uint32_t a = heap_[slot_a], b = heap_[slot_b];
        return event_before(time_[a], a, time_[b], b);
    }
    void swap_slots(std::uint32_t s, std::uint32_t t) {
        std::swap(heap_[s], heap_[t]);
        position_[heap_[s]] = s;
        position_[heap_[t]] = t;
    }
    void sift_up(std::uint32_t slot) {
        while (slot > 0) {
            const std::uint32_t parent = (slot - 1) / 2;
            if (!less(slot, parent)) break;
            swap_slots(slot, parent);
            slot = parent;
        }
    }
    void sift_down(std::uint32_t slot) {
        const auto size = static_cast<std::uint32_t>(heap_.size());
        for (;;) {
            std::uint32_t smallest = slot;
            const std::uint32_t left = 2 * slot + 1, right = left + 1;
            if (left < size && less(left, smallest)) smallest = left;
            if (right < size && less(right, smallest)) smallest = right;
            if (smallest == slot) break;
            swap_slots(slot, smallest);
            slot = smallest;
        }
    }

    std::vector<double> time_;
    std::vector<std::uint32_t> heap_, position_;
};

// The simplest queue, for the oracle: a linear scan for the earliest event.
class ScanQueue {
  public:
    void reset(std::uint32_t size) { time_.assign(size, std::numeric_limits<double>::infinity()); }
    std::uint32_t top() const {
        std::uint32_t best = 0;
        for (std::uint32_t i = 1; i < time_.size(); ++i)
            if (event_before(time_[i], i, time_[best], best)) best = i;
        return best;
    }
    double top_time() const { return time_[top()]; }
    double time(std::uint32_t i) const { return time_[i]; }
    void update(std::uint32_t i, double t) { time_[i] = t; }

  private:
    std::vector<double> time_;
};

} // namespace gfdr
