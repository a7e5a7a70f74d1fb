#pragma once
// Hierarchical power-of-two time steps (block steps). The run advances in blocks; a block of
// length dt_block is 2^max_bin ticks, and a particle in bin b takes steps of 2^(max_bin - b)
// ticks, each starting on a multiple of its own length, so that a step always ends together
// with the steps of every shorter bin. A particle's bin is the lowest (longest step) that its
// own time step limit allows, and the limiter of Saitoh & Makino (2009) keeps it within
// neighbour_bins of its neighbours': a particle whose neighbour starts a much shorter step is
// woken, its own step cut short to end with the neighbour's new bin.
//
// With max_bin = 0 every particle is in bin 0 and a block is one global step.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace remora {

class TimeBins {
public:
    TimeBins(std::size_t count, int max_bin, int neighbour_bins);

    int max_bin() const { return max_bin_; }
    int neighbour_bins() const { return neighbour_bins_; }

    // True at the end of a block, and before the first: start_block() comes next.
    bool synchronised() const { return now_ == block_ticks_; }
    // Starts a block of length dt_block at this point; every particle's step has ended.
    void start_block(double dt_block);

    // The bin whose step is the longest no longer than dt; above max_bin() when even the
    // shortest step is too long.
    int bin_for(double dt) const;
    // bin raised until its steps may start now (on a multiple of their length).
    int aligned(int bin) const;
    // Starts particle i's next step, in the given bin (at most max_bin()), now.
    void start_step(std::size_t i, int bin);
    // Cuts particle i's step short to end at the first end of the given bin after now, if
    // that comes before its own end. Returns whether it did.
    bool shorten(std::size_t i, int bin);

    // The earliest end of any particle's step, and the move to it.
    std::int64_t next_end() const;
    void advance_to(std::int64_t tick) { now_ = tick; }

    bool ends_now(std::size_t i) const { return end_[i] == now_; }
    int bin(std::size_t i) const { return bin_[i]; }
    // Times within the block, in the block's time units.
    double time_in_block() const { return tick_length_ * static_cast<double>(now_); }
    double step_length(std::size_t i) const {
        return tick_length_ * static_cast<double>(end_[i] - start_[i]);
    }
    // From the midpoint of particle i's step to now: the drift of its predicted velocity.
    double since_midpoint(std::size_t i) const {
        return tick_length_ * (static_cast<double>(now_ - start_[i]) -
                               0.5 * static_cast<double>(end_[i] - start_[i]));
    }
    double since_start(std::size_t i) const {
        return tick_length_ * static_cast<double>(now_ - start_[i]);
    }
    double ticks_to_time(std::int64_t ticks) const {
        return tick_length_ * static_cast<double>(ticks);
    }
    std::int64_t now() const { return now_; }

    // Moves each particle's state to its place in order (particles reordered by cell).
    void reorder(const std::vector<std::uint32_t>& order);

private:
    std::int64_t ticks_of(int bin) const { return std::int64_t{1} << (max_bin_ - bin); }

    int max_bin_, neighbour_bins_;
    std::int64_t block_ticks_, now_;
    double block_length_ = 0.0, tick_length_ = 0.0;
    std::vector<std::int64_t> start_, end_; // each particle's step, in ticks of the block
    std::vector<std::int8_t> bin_;
    std::vector<std::int64_t> scratch_ticks_;
    std::vector<std::int8_t> scratch_bins_;
};

} // namespace remora
