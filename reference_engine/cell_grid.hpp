// Cell list: columns periodic in x, rows from the bottom wall up. The top row is unbounded
// above, so a disk at any height belongs to a cell and is checked against its neighbours; the
// grid height is only chosen so that the top row is nearly always empty.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace gfdr {

class CellGrid {
  public:
    static constexpr std::uint32_t none = 0xffffffffu;

    void reset(double width, double min_cell_size, double grid_height, std::uint32_t particles) {
        columns_ = static_cast<std::uint32_t>(std::floor(width / min_cell_size));
        cell_width_ = width / columns_;
        cell_height_ = min_cell_size;
        rows_ = static_cast<std::uint32_t>(std::max(1.0, std::ceil(grid_height / cell_height_)));
        head_.assign(static_cast<std::size_t>(columns_) * rows_, none);
        next_.assign(particles, none);
        previous_.assign(particles, none);
    }

    std::uint32_t columns() const { return columns_; }
    std::uint32_t rows() const { return rows_; }
    double cell_width() const { return cell_width_; }
    double cell_height() const { return cell_height_; }
    std::uint32_t cell(std::uint32_t column, std::uint32_t row) const {
        return row * columns_ + column;
    }
    std::uint32_t column_of(std::uint32_t cell) const { return cell % columns_; }
    std::uint32_t row_of(std::uint32_t cell) const { return cell / columns_; }

    // The cell a position falls in (x in [0, width), z >= 0), clamped into the grid.
    std::uint32_t locate(double x, double z) const {
        auto column = static_cast<std::int64_t>(std::floor(x / cell_width_));
        column = std::clamp<std::int64_t>(column, 0, columns_ - 1);
        const double row_real = std::floor(z / cell_height_);
        const auto row =
            row_real >= rows_ - 1 ? rows_ - 1 : static_cast<std::uint32_t>(std::max(0.0, row_real));
        return cell(static_cast<std::uint32_t>(column), row);
    }

    std::uint32_t first(std::uint32_t cell) const { return head_[cell]; }
    std::size_t memory_bytes() const { return head_.size() * sizeof(std::uint32_t); }
    std::uint32_t next(std::uint32_t particle) const { return next_[particle]; }

    void insert(std::uint32_t particle, std::uint32_t cell) {
        next_[particle] = head_[cell];
        previous_[particle] = none;
        if (head_[cell] != none) previous_[head_[cell]] = particle;
        head_[cell] = particle;
    }
    void remove(std::uint32_t particle, std::uint32_t cell) {
        if (previous_[particle] != none)
            next_[previous_[particle]] = next_[particle];
        else
            head_[cell] = next_[particle];
        if (next_[particle] != none) previous_[next_[particle]] = previous_[particle];
    }

  private:
    std::uint32_t columns_ = 0, rows_ = 0;
    double cell_width_ = 1.0, cell_height_ = 1.0;
    std::vector<std::uint32_t> head_, next_, previous_;
};

} // namespace gfdr
