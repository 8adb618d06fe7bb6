// Calendar (bucket) queue of one pending event time per disk, in the style of Paul,
// J. Comput. Phys. 221, 615 (2007): near-future events sit unsorted in buckets of width w,
// only the current bucket is kept sorted, and far-future events wait in an overflow structure.
// Same interface and same total order (time, then index: event_before()) as HeapQueue, so it
// pops exactly as HeapQueue does and a queue rebuilt from the same times pops identically.
//
// Layout. With the bucket coordinate x(t) = (t - origin) / w and the current bucket number
// c (an integer), every entry is in exactly one of
//   near heap      x < c + 1             (the current bucket and anything earlier), sorted;
//   bucket k       c + 1 <= x < c + B    (k = floor(x), list k mod B, unsorted, O(1) update);
//   overflow heap  x >= c + B            (far future and +infinity), sorted.
// x is computed with one rounded subtraction and one rounded multiplication by 1/w, both
// monotone, so t_a <= t_b implies x_a <= x_b: every near entry is earlier than every bucket
// entry, which is earlier than every overflow entry, whatever the roundoff. The bucket width
// affects only the speed, never the pop order.
//
// Why heaps at both ends. Paul gross-sorts events into a circular array of linear lists and
// fine-sorts only the candidates for the next event in a binary tree; his array is long enough
// for the largest increment. The near heap plays the tree's part; it also takes any update
// earlier than the current bucket (after a clock shift all times jump back), so an update to
// the past is simply an insertion there. Here the increments span many decades (flights of
// 1e3..1e4 time units among collisions every 1e-3..1), so B lists as fine as the head needs
// cannot cover the tail: events beyond the window wait in an overflow heap, and each time the
// calendar steps one bucket the overflow entries that the window end has passed are popped
// into the lists. The window is B w = 3 B / N mean increments (hold model, B >= N), so only
// the tail pays O(log M): 8-11% of the updates for six log-uniform decades, about 1% on the
// recorded paper column -- there cell crossings (cells of one diameter, |vx| ~ 1) cut most
// flights short, and the recorded increments span 1e-6..17, median 0.7.
//
// Adaptive width (Brown, Commun. ACM 31, 1220 (1988) samples the head of the queue; Paul sizes
// the buckets from the event rate). A bucket should hold events_per_bucket pops: with pops at
// rate lambda near the head, w = events_per_bucket / lambda. The mean spacing 1/lambda is
// measured from the popped events (a pop is an update of the current top) or, when no such
// history is valid, from the spacing of the earliest pending times. See rebuild triggers below.
#pragma once

#include "event_queue.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace gfdr {

class CalendarQueue {
  public:
    // Pops per bucket, k. Per pop: 1/k bucket visits (plus the empty ones, a fraction e^-k for
    // Poisson arrivals) and near-heap work on ~k entries. In bench_queues (N = 5000 and 1e5,
    // hold and replay) k = 2..6 are equal within the machine's noise, k = 1.5 is 20-40% slower;
    // 3 is Brown's choice.
    static constexpr double events_per_bucket = 3.0;

    void reset(std::uint32_t size) {
        size_ = size;
        // B >= N buckets: with w = 3 / lambda the window B w covers >= 3 N / lambda, three
        // times the mean time an event waits (Little's law: N pending, popped at rate lambda),
        // so only the tail overflows. B = 2N measured no faster, B = N/2 slower.
        buckets_ = std::bit_ceil(std::max<std::uint32_t>(size, 16));
        bucket_mask_ = buckets_ - 1;
        head_.assign(buckets_, none);
        node_.assign(size, Node{});
        near_.clear();
        overflow_.resize(size);
        // All at +infinity, in index order: already a valid heap.
        for (std::uint32_t i = 0; i < size; ++i) {
            overflow_[i] = {infinity, i};
            node_[i] = {infinity, in_overflow, none, none, i};
        }
        in_buckets_ = 0;
        width_ = 1.0;
        inverse_width_ = 1.0;
        origin_ = 0.0;
        set_current(0);
        rebuilds_ = 0;
        updates_since_pop_ = 0;
        reset_statistics();
    }

    std::uint32_t top() const { return near_.empty() ? overflow_[0].id : near_[0].id; }
    double top_time() const { return near_.empty() ? overflow_[0].time : near_[0].time; }
    double time(std::uint32_t i) const { return node_[i].time; }

    [[gnu::always_inline]] void update(std::uint32_t i, double t) {
        assert(!std::isnan(t));
        const bool pop = !near_.empty() && near_[0].id == i;
        const double popped_time = pop ? near_[0].time : 0.0;
        Node& node = node_[i];
        const std::uint32_t where = location(t);
        if (where == node.where) {
            if (where == in_near)
                rekey(near_, i, t);
            else if (where == in_overflow)
                rekey(overflow_, i, t);
            node.time = t; // same bucket: the list is unsorted, nothing moves
        } else {
            remove(i);
            node.time = t;
            insert(i, where);
        }
        ++updates_since_rebuild_;
        if (near_.empty()) advance();
        if (pop)
            note_pop(popped_time);
        else
            ++updates_since_pop_;
        // Trigger 2, crowded current bucket: w is too large for the head density, or a block
        // of updates went to the past (clock shift). More than 64 in a bucket of Poisson mean 3
        // has probability ~1e-60: it never fires on fluctuations. A cluster of > 64 exact ties
        // cannot be split by any width; the budget then limits it to one O(N) rebuild per N/4
        // updates.
        if (near_.size() > crowded_near && updates_since_rebuild_ >= rebuild_budget())
            rebuild(head_spacing_width());
    }

    // Heap memory held: ~56 bytes per disk (node 24, bucket heads 4-8, heap items 16 as the
    // overflow heap's capacity is N, rebuild scratch 8), against HeapQueue's 16.
    std::size_t memory_bytes() const {
        return node_.capacity() * sizeof(Node) + head_.capacity() * sizeof(std::uint32_t) +
               (near_.capacity() + overflow_.capacity()) * sizeof(Item) +
               scratch_.capacity() * sizeof(double);
    }

    // For tests and benchmarks.
    double bucket_width() const { return width_; }
    std::uint32_t buckets() const { return buckets_; }
    std::uint64_t rebuilds() const { return rebuilds_; }

  private:
    static constexpr std::uint32_t none = 0xffffffffu;
    static constexpr std::uint32_t in_near = 0xffffffffu, in_overflow = 0xfffffffeu;
    static constexpr double infinity = std::numeric_limits<double>::infinity();
    static constexpr std::size_t crowded_near = 64;
    // Rebuild when a check shows w off by more than this factor either way, i.e. k outside
    // 1.5..6, where the cost per pop stays within ~30% of its best (see events_per_bucket);
    // the band also keeps the noise of the estimate from triggering rebuilds.
    static constexpr double width_tolerance = 2.0;
    static constexpr std::uint64_t pops_per_check = 1024; // relative error of 1/lambda ~ 3%
    static constexpr std::uint32_t head_sample = 64;      // relative error ~ 1/8
    // Bucket numbers stay below 2^50 so that c + 1 and c + B are exact in a double.
    static constexpr double coordinate_limit = 1125899906842624.0;

    struct Node {
        double time = infinity;
        std::uint32_t where = in_overflow;      // bucket list, in_near or in_overflow
        std::uint32_t prev = none, next = none; // bucket list links
        std::uint32_t heap_position = 0;        // index in near_ or overflow_
    };
    // Heaps store the time beside the index: sifting reads one contiguous array.
    struct Item {
        double time;
        std::uint32_t id;
    };
    static bool before(const Item& a, const Item& b) {
        return event_before(a.time, a.id, b.time, b.id);
    }

    // A rebuild costs O(N); it is allowed only after N/4 updates, so it adds O(1) per update.
    std::uint64_t rebuild_budget() const { return std::max<std::uint64_t>(size_ / 4, 16); }

    std::uint32_t location(double t) const {
        const double x = (t - origin_) * inverse_width_;
        if (x < near_end_) return in_near;
        if (x < window_end_)
            return static_cast<std::uint32_t>(static_cast<std::uint64_t>(x)) & bucket_mask_;
        return in_overflow; // also +infinity
    }

    void set_current(std::uint64_t bucket) {
        current_ = bucket;
        near_end_ = static_cast<double>(bucket + 1);
        window_end_ = static_cast<double>(bucket + buckets_);
    }

    // insert() and remove() are forced inline (into update(); insert() also into advance() and
    // rebuild()), and note_pop() is kept out of line: GCC 12 decides the other way round, at 4%
    // more instructions per collision (callgrind, box at area fraction 0.5: 2654 -> 2760).
    // The heap steps under them (push, erase, rekey, sift_up) are forced inline too: with the
    // list engine's extra call sites of update() GCC moved them out of line, and the cell
    // engine lost 2-3% on crossing-heavy scenes (interleaved bench_events).
    [[gnu::always_inline]] void insert(std::uint32_t i, std::uint32_t where) {
        Node& node = node_[i];
        node.where = where;
        if (where == in_near)
            push(near_, i);
        else if (where == in_overflow)
            push(overflow_, i);
        else {
            node.prev = none;
            node.next = head_[where];
            if (node.next != none) node_[node.next].prev = i;
            head_[where] = i;
            ++in_buckets_;
        }
    }

    [[gnu::always_inline]] void remove(std::uint32_t i) {
        const Node& node = node_[i];
        if (node.where == in_near)
            erase(near_, node.heap_position);
        else if (node.where == in_overflow)
            erase(overflow_, node.heap_position);
        else {
            if (node.prev != none)
                node_[node.prev].next = node.next;
            else
                head_[node.where] = node.next;
            if (node.next != none) node_[node.next].prev = node.prev;
            --in_buckets_;
        }
    }

    // Restores "the near heap is non-empty, or nothing finite is left": moves the calendar to
    // the next non-empty bucket, or jumps straight to the earliest overflow entry when all
    // buckets are empty (no empty-bucket scan over a gap in the event times).
    void advance() {
        while (near_.empty()) {
            if (in_buckets_ == 0) {
                if (overflow_.empty() || overflow_[0].time == infinity) return;
                const double x = (overflow_[0].time - origin_) * inverse_width_;
                if (x < coordinate_limit) {
                    set_current(static_cast<std::uint64_t>(x));
                } else {
                    // Everything is in the overflow heap, whose order does not depend on the
                    // coordinate: re-origin at its earliest entry, O(1).
                    origin_ = overflow_[0].time;
                    set_current(0);
                }
            } else {
                set_current(current_ + 1);
                const std::uint32_t slot = static_cast<std::uint32_t>(current_) & bucket_mask_;
                for (std::uint32_t i = head_[slot]; i != none; i = node_[i].next) {
                    node_[i].where = in_near;
                    push(near_, i);
                    --in_buckets_;
                }
                head_[slot] = none;
            }
            // The window end moved: overflow entries now inside it join the calendar.
            while (!overflow_.empty() &&
                   (overflow_[0].time - origin_) * inverse_width_ < window_end_) {
                const std::uint32_t i = overflow_[0].id;
                erase(overflow_, 0);
                insert(i, location(node_[i].time));
            }
        }
    }

    // Trigger 1 (refill) and trigger 3 (measured pop spacing), at each pop.
    [[gnu::noinline]] void note_pop(double t) {
        // At least N/2 updates without a pop: the times were (re)filled in bulk (initial
        // prediction, restore, gravity step, clock shift). Size the buckets for the new times.
        const bool refilled = updates_since_pop_ >= std::max<std::uint64_t>(size_ / 2, 16);
        updates_since_pop_ = 0;
        if (refilled) {
            rebuild(head_spacing_width());
            return;
        }
        if (pops_in_check_ == 0) first_pop_time_ = t;
        last_pop_time_ = t;
        if (++pops_in_check_ < pops_per_check) return;
        const double spacing =
            (last_pop_time_ - first_pop_time_) / static_cast<double>(pops_in_check_ - 1);
        pops_in_check_ = 0;
        if (!(spacing > 0.0) || !std::isfinite(spacing)) return; // ties only, or a shift
        const double wanted = events_per_bucket * spacing;
        const bool off = width_ > width_tolerance * wanted || width_ * width_tolerance < wanted;
        if (off && updates_since_rebuild_ >= rebuild_budget()) rebuild(wanted);
    }

    // w from the earliest pending times: near the head the pending density equals the pop
    // rate lambda, so the mean gap among the first head_sample finite times estimates 1/lambda.
    // Doubles the sample while the gap is zero (exact ties). 0: no information (keep w).
    double head_spacing_width() {
        scratch_.clear();
        for (const Node& node : node_)
            if (std::isfinite(node.time)) scratch_.push_back(node.time);
        const std::size_t n = scratch_.size();
        for (std::size_t m = std::min<std::size_t>(head_sample, n - 1); n >= 2;
             m = std::min(2 * m, n - 1)) {
            std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(m),
                             scratch_.end());
            const double first = *std::min_element(
                scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(m));
            const double gap = (scratch_[m] - first) / static_cast<double>(m);
            if (gap > 0.0) return events_per_bucket * gap;
            if (m == n - 1) break;
        }
        return 0.0;
    }

    // Re-origins the calendar at the earliest finite time with bucket width `width` (0: keep
    // the current width) and redistributes every entry. O(N).
    void rebuild(double width) {
        ++rebuilds_;
        double origin = infinity;
        for (const Node& node : node_)
            if (node.time < origin && std::isfinite(node.time)) origin = node.time;
        origin_ = std::isfinite(origin) ? origin : 0.0;
        if (width > 0.0 && std::isfinite(width)) width_ = width;
        // Buckets finer than the resolution of the times (or than the smallest normal double)
        // cannot separate anything and would make 1/w overflow.
        width_ = std::clamp(width_, std::max(std::fabs(origin_) * 0x1p-50, 0x1p-1000), 0x1p1000);
        inverse_width_ = 1.0 / width_;
        set_current(0);
        std::fill(head_.begin(), head_.end(), none);
        near_.clear();
        overflow_.clear();
        in_buckets_ = 0;
        for (std::uint32_t i = 0; i < size_; ++i) {
            const std::uint32_t where = location(node_[i].time);
            if (where == in_near)
                near_.push_back({node_[i].time, i});
            else if (where == in_overflow)
                overflow_.push_back({node_[i].time, i});
            else
                insert(i, where);
            node_[i].where = where;
        }
        heapify(near_);
        heapify(overflow_);
        reset_statistics();
        advance();
    }

    void reset_statistics() {
        updates_since_rebuild_ = 0;
        pops_in_check_ = 0;
    }

    // Indexed binary heaps (hole-based sifts); node_[id].heap_position tracks each entry.
    void place(std::vector<Item>& heap, std::size_t slot, const Item& item) {
        heap[slot] = item;
        node_[item.id].heap_position = static_cast<std::uint32_t>(slot);
    }
    [[gnu::always_inline]] bool sift_up(std::vector<Item>& heap, std::size_t slot) {
        const Item item = heap[slot];
        const std::size_t start = slot;
        while (slot > 0) {
            const std::size_t parent = (slot - 1) / 2;
            if (!before(item, heap[parent])) break;
            place(heap, slot, heap[parent]);
            slot = parent;
        }
        place(heap, slot, item);
        return slot != start;
    }
    [[gnu::noinline]] void sift_down(std::vector<Item>& heap, std::size_t slot) {
        const Item item = heap[slot];
        const std::size_t size = heap.size();
        for (;;) {
            std::size_t child = 2 * slot + 1;
            if (child >= size) break;
            if (child + 1 < size && before(heap[child + 1], heap[child])) ++child;
            if (!before(heap[child], item)) break;
            place(heap, slot, heap[child]);
            slot = child;
        }
        place(heap, slot, item);
    }
    [[gnu::always_inline]] void push(std::vector<Item>& heap, std::uint32_t i) {
        heap.push_back({node_[i].time, i});
        sift_up(heap, heap.size() - 1);
    }
    [[gnu::always_inline]] void erase(std::vector<Item>& heap, std::size_t slot) {
        const Item last = heap.back();
        heap.pop_back();
        if (slot == heap.size()) return;
        heap[slot] = last;
        if (!sift_up(heap, slot)) sift_down(heap, slot);
    }
    [[gnu::always_inline]] void rekey(std::vector<Item>& heap, std::uint32_t i, double t) {
        const std::size_t slot = node_[i].heap_position;
        heap[slot].time = t;
        if (!sift_up(heap, slot)) sift_down(heap, slot);
    }
    void heapify(std::vector<Item>& heap) {
        for (std::size_t slot = heap.size() / 2; slot-- > 0;) sift_down(heap, slot);
        for (std::size_t slot = heap.size() / 2; slot < heap.size(); ++slot)
            node_[heap[slot].id].heap_position = static_cast<std::uint32_t>(slot);
    }

    std::uint32_t size_ = 0, buckets_ = 0, bucket_mask_ = 0;
    std::vector<Node> node_;
    std::vector<std::uint32_t> head_; // first entry of each bucket list
    std::vector<Item> near_, overflow_;
    std::uint64_t in_buckets_ = 0;
    double width_ = 1.0, inverse_width_ = 1.0, origin_ = 0.0;
    std::uint64_t current_ = 0;
    double near_end_ = 1.0, window_end_ = 1.0; // current_ + 1 and current_ + buckets_
    std::uint64_t rebuilds_ = 0, updates_since_rebuild_ = 0, updates_since_pop_ = 0;
    std::uint64_t pops_in_check_ = 0;
    double first_pop_time_ = 0.0, last_pop_time_ = 0.0;
    std::vector<double> scratch_;
};

} // namespace gfdr
