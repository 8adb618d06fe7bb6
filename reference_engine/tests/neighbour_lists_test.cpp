// The neighbour lists against a plain set of pairs, through additions, removals and growth.
#include "reference_engine/neighbour_lists.hpp"
#include "reference_engine/random_stream.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

namespace gfdr {
namespace {

std::vector<std::uint32_t> sorted(std::span<const std::uint32_t> list) {
    std::vector<std::uint32_t> v(list.begin(), list.end());
    std::sort(v.begin(), v.end());
    return v;
}

TEST(NeighbourLists, SameAsASetOfPairsThroughRemovalsAndGrowth) {
    constexpr std::uint32_t disks = 40;
    NeighbourLists lists;
    lists.reset(disks, 2); // tiny capacity: the lists must grow several times
    std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
    const RandomStream random(5, 0);
    for (std::uint64_t step = 0; step < 4000; ++step) {
        const RandomBits bits = random.bits(Stream::initial_positions, 0, step);
        const auto i = static_cast<std::uint32_t>(bits.word[0] % disks);
        if (bits.word[2] % 5 == 0) { // as a rebuild: i leaves every list
            lists.remove_disk(i);
            std::erase_if(pairs, [&](const auto& p) { return p.first == i || p.second == i; });
            continue;
        }
        const auto j = static_cast<std::uint32_t>(bits.word[1] % disks);
        if (i == j || pairs.count({std::min(i, j), std::max(i, j)})) continue;
        lists.add_pair(i, j);
        pairs.insert({std::min(i, j), std::max(i, j)});
    }
    EXPECT_GT(lists.capacity(), 2u);
    for (std::uint32_t i = 0; i < disks; ++i) {
        std::vector<std::uint32_t> expected;
        for (const auto& [a, b] : pairs)
            if (a == i || b == i) expected.push_back(a == i ? b : a);
        std::sort(expected.begin(), expected.end());
        EXPECT_EQ(sorted(lists.of(i)), expected) << "disk " << i;
    }
}

} // namespace
} // namespace gfdr
