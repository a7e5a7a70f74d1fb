#pragma once
// The particles whose step ends now: those whose smoothing length, density and forces a step
// recomputes. With global steps that is every particle; with individual steps (time_bins.hpp)
// only those whose step ends at this sub-step. The others keep the values of their last step's
// end, and their neighbours read them.
//
// The loops over the active particles (the h solve, the density sums, the forces) split them
// among the threads by schedule(static): each thread takes the same contiguous range in every
// loop, as do the passes that fill the particle records, so that a thread mostly reads what it
// wrote itself, where with dynamic schedules it read ranges the other had just written. Two
// threads' step in the stirred box fell by 3-16% (results/bench.md, issue 20's fifth round).
// The particles of a range cost about the same, so the split stays even.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace remora {

class ActiveSet {
public:
    static ActiveSet all(std::size_t count) {
        ActiveSet set;
        set.select(count, [](std::size_t) { return true; });
        return set;
    }

    // Keeps the particles for which is_active(i) holds. Reuses its storage, so that selecting
    // allocates nothing once sized.
    template <class IsActive> void select(std::size_t count, IsActive&& is_active) {
        indices_.clear();
        member_.resize(count);
        for (std::size_t i = 0; i < count; ++i) {
            member_[i] = is_active(i) ? 1 : 0;
            if (member_[i]) indices_.push_back(static_cast<std::uint32_t>(i));
        }
    }

    std::size_t size() const { return indices_.size(); }
    // The n-th active particle, in index order.
    std::uint32_t operator[](std::size_t n) const { return indices_[n]; }
    bool contains(std::size_t i) const { return member_[i] != 0; }
    bool everyone() const { return indices_.size() == member_.size(); }

private:
    std::vector<std::uint32_t> indices_;
    std::vector<char> member_;
};

} // namespace remora
