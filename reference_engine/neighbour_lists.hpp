// Symmetric neighbour lists in flat storage: each disk's list holds the disks it may meet
// before either of the two leaves its shell (the engine decides who that is). `capacity`
// entries per disk; when a list fills, every list's capacity doubles (an O(N) copy, rare: the
// capacity only grows to the densest neighbourhood seen).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace gfdr {

class NeighbourLists {
  public:
    void reset(std::uint32_t disks, std::uint32_t capacity = 16) {
        capacity_ = capacity;
        count_.assign(disks, 0);
        entry_.assign(static_cast<std::size_t>(disks) * capacity_, 0);
    }

    std::span<const std::uint32_t> of(std::uint32_t i) const {
        return {entry_.data() + static_cast<std::size_t>(i) * capacity_, count_[i]};
    }

    void add_pair(std::uint32_t i, std::uint32_t j) {
        add(i, j);
        add(j, i);
    }

    // Takes i out of every list it is in (those of its neighbours) and empties its own.
    void remove_disk(std::uint32_t i) {
        for (const std::uint32_t j : of(i)) {
            std::uint32_t* list = entry_.data() + static_cast<std::size_t>(j) * capacity_;
            std::uint32_t* last = list + count_[j] - 1;
            *std::find(list, last, i) = *last; // i is in j's list: the lists are symmetric
            --count_[j];
        }
        count_[i] = 0;
    }

    std::uint32_t capacity() const { return capacity_; }
    std::size_t memory_bytes() const {
        return count_.capacity() * sizeof(std::uint32_t) +
               entry_.capacity() * sizeof(std::uint32_t);
    }

  private:
    void add(std::uint32_t i, std::uint32_t j) {
        if (count_[i] == capacity_) grow();
        entry_[static_cast<std::size_t>(i) * capacity_ + count_[i]++] = j;
    }
    void grow() {
        std::vector<std::uint32_t> wider(entry_.size() * 2);
        for (std::size_t i = 0; i < count_.size(); ++i)
            std::copy_n(entry_.begin() + static_cast<std::ptrdiff_t>(i * capacity_), count_[i],
                        wider.begin() + static_cast<std::ptrdiff_t>(i * 2 * capacity_));
        entry_.swap(wider);
        capacity_ *= 2;
    }

    std::uint32_t capacity_ = 16;
    std::vector<std::uint32_t> count_, entry_;
};

} // namespace gfdr
