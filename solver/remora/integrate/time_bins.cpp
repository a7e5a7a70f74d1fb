#include "remora/integrate/time_bins.hpp"

#include "remora/core/particles.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace remora {

namespace {

// Checked before it sizes the block: a shift past the type's width is undefined.
int checked_max_bin(int max_bin) {
    if (max_bin < 0 || max_bin > 30) throw std::invalid_argument("max_bin must lie in [0, 30]");
    return max_bin;
}

} // namespace

TimeBins::TimeBins(std::size_t count, int max_bin, int neighbour_bins)
    : max_bin_(checked_max_bin(max_bin)), neighbour_bins_(neighbour_bins),
      block_ticks_(std::int64_t{1} << max_bin_), now_(block_ticks_), start_(count, block_ticks_),
      end_(count, block_ticks_), bin_(count, 0) {}

void TimeBins::start_block(double dt_block) {
    if (!synchronised()) throw std::logic_error("a block starts only when the last has ended");
    block_length_ = dt_block;
    // A power-of-two fraction of the block: exact, so that the last tick lands on its end.
    tick_length_ = std::ldexp(dt_block, -max_bin_);
    now_ = 0;
    std::fill(start_.begin(), start_.end(), 0);
    std::fill(end_.begin(), end_.end(), 0);
}

int TimeBins::bin_for(double dt) const {
    int bin = 0;
    while (bin <= max_bin_ && std::ldexp(block_length_, -bin) > dt)
        ++bin;
    return bin;
}

int TimeBins::aligned(int bin) const {
    while (bin < max_bin_ && now_ % ticks_of(bin) != 0)
        ++bin;
    return bin;
}

void TimeBins::start_step(std::size_t i, int bin) {
    start_[i] = now_;
    end_[i] = now_ + ticks_of(bin);
    bin_[i] = static_cast<std::int8_t>(bin);
}

bool TimeBins::shorten(std::size_t i, int bin) {
    const std::int64_t length = ticks_of(bin);
    // The step started on a multiple of its own length, hence of this shorter one.
    const std::int64_t end = (now_ / length + 1) * length;
    if (end >= end_[i]) return false;
    end_[i] = end;
    bin_[i] = static_cast<std::int8_t>(bin);
    return true;
}

std::int64_t TimeBins::next_end() const {
    std::int64_t earliest = block_ticks_;
    const std::size_t count = end_.size();
#pragma omp parallel for reduction(min : earliest)
    for (std::size_t i = 0; i < count; ++i)
        earliest = std::min(earliest, end_[i]);
    return earliest;
}

void TimeBins::reorder(const std::vector<std::uint32_t>& order) {
    reorder_values(order, start_, scratch_ticks_);
    reorder_values(order, end_, scratch_ticks_);
    reorder_values(order, bin_, scratch_bins_);
}

} // namespace remora
