// The cell list against a plain set per cell, through inserts, moves and removals.
#include "reference_engine/cell_grid.hpp"
#include "reference_engine/random_stream.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace gfdr {
namespace {

std::vector<std::uint32_t> members(const CellGrid& grid, std::uint32_t cell) {
    std::vector<std::uint32_t> found;
    for (std::uint32_t j = grid.first(cell); j != CellGrid::none; j = grid.next(j))
        found.push_back(j);
    std::sort(found.begin(), found.end());
    return found;
}

TEST(CellGrid, SameMembersAsASetPerCellThroughMoves) {
    CellGrid grid;
    grid.reset(8.0, 1.0, 8.0, 200); // 8 x 8 cells
    const std::uint32_t cells = grid.columns() * grid.rows();
    std::vector<std::vector<std::uint32_t>> expected(cells);
    std::vector<std::uint32_t> cell_of(200);
    for (std::uint32_t i = 0; i < 200; ++i) {
        // The first 20 crowd into cell 5, the rest are spread.
        cell_of[i] = i < 20 ? 5 : (i * 7) % cells;
        grid.insert(i, cell_of[i]);
        expected[cell_of[i]].push_back(i);
    }
    const RandomStream random(3, 0);
    for (std::uint64_t step = 0; step < 5000; ++step) {
        const RandomBits bits = random.bits(Stream::initial_positions, 0, step);
        const auto i = static_cast<std::uint32_t>(bits.word[0] % 200);
        const auto to = static_cast<std::uint32_t>(bits.word[1] % cells);
        grid.remove(i, cell_of[i]);
        auto& from = expected[cell_of[i]];
        from.erase(std::find(from.begin(), from.end(), i));
        grid.insert(i, to);
        expected[to].push_back(i);
        cell_of[i] = to;
    }
    for (std::uint32_t cell = 0; cell < cells; ++cell) {
        std::sort(expected[cell].begin(), expected[cell].end());
        EXPECT_EQ(members(grid, cell), expected[cell]) << "cell " << cell;
    }
}

} // namespace
} // namespace gfdr
