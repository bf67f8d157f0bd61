#pragma once
// Work sharing of a loop over particle blocks: each part (a thread's share, from a plan) is a
// contiguous range of blocks that its thread takes from the front; a thread that has finished
// its own takes blocks from the back of the part with the most left. A thread keeps the same
// blocks from step to step (their data stay in its core's caches) as long as the plan fits
// the speeds of the cores, and the loop still ends together on all threads when it does not:
// on a shared machine one core can run far slower than the other for minutes.
//
// Which thread computes a block never changes what is computed: every block's sums are its
// own, in a fixed order, so results do not depend on the sharing.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace rockslide::dem::detail {

class BlockShare {
public:
    // Parts [bounds[p], bounds[p + 1]) for p < bounds.size() - 1. Called outside a parallel
    // region (its start orders these stores before the threads' loads).
    void reset(const std::vector<std::int64_t>& bounds) {
        const int parts = setParts(static_cast<int>(bounds.size()) - 1);
        for (int p = 0; p < parts; ++p)
            m_ranges[p].fb.store(pack(bounds[p], bounds[p + 1]), std::memory_order_relaxed);
    }
    // Part p is the blocks [ranges[p].first, ranges[p].second), in any order of the parts.
    void reset(const std::vector<std::pair<std::int64_t, std::int64_t>>& ranges) {
        const int parts = setParts(static_cast<int>(ranges.size()));
        for (int p = 0; p < parts; ++p)
            m_ranges[p].fb.store(pack(ranges[p].first, ranges[p].second), std::memory_order_relaxed);
    }
    // nb blocks in `parts` parts of equal block counts.
    void resetEven(std::int64_t nb, int parts) {
        std::vector<std::int64_t>& b = m_bounds;
        b.resize(static_cast<std::size_t>(parts) + 1);
        for (int p = 0; p <= parts; ++p) b[p] = p * nb / parts;
        reset(b);
    }
    // Inside a parallel region of nThreads threads: calls f(block) for every block this thread
    // takes, its own parts (tid, tid + nThreads, ...) first. Each block goes to one thread.
    template <class F>
    void run(int tid, int nThreads, F&& f) {
        std::int64_t b;
        for (int p = tid; p < m_parts; p += nThreads)
            while (takeFront(p, b)) f(b);
        for (;;) {  // then help: the back of the part with the most left
            int victim = -1;
            std::int64_t most = 0;
            for (int p = 0; p < m_parts; ++p) {
                const std::uint64_t v = m_ranges[p].fb.load(std::memory_order_relaxed);
                const std::int64_t left = back(v) - front(v);
                if (left > most) {
                    most = left;
                    victim = p;
                }
            }
            if (victim < 0) return;
            if (takeBack(victim, b)) f(b);
        }
    }

private:
    struct alignas(64) Range {  // a cache line each: the owner updates it per block
        std::atomic<std::uint64_t> fb{0};
    };
    // Room for `parts` parts (none if negative); returns how many.
    int setParts(int parts) {
        parts = std::max(parts, 0);
        if (parts != m_parts) {
            m_ranges = std::make_unique<Range[]>(static_cast<std::size_t>(parts));
            m_parts = parts;
        }
        return parts;
    }
    static std::uint64_t pack(std::int64_t f, std::int64_t b) {
        return static_cast<std::uint64_t>(f) << 32 | static_cast<std::uint64_t>(b);
    }
    static std::int64_t front(std::uint64_t v) { return static_cast<std::int64_t>(v >> 32); }
    static std::int64_t back(std::uint64_t v) { return static_cast<std::int64_t>(v & 0xffffffffu); }
    bool takeFront(int p, std::int64_t& b) {
        std::atomic<std::uint64_t>& a = m_ranges[p].fb;
        std::uint64_t v = a.load(std::memory_order_relaxed);
        while (front(v) < back(v))
            if (a.compare_exchange_weak(v, pack(front(v) + 1, back(v)), std::memory_order_relaxed)) {
                b = front(v);
                return true;
            }
        return false;
    }
    bool takeBack(int p, std::int64_t& b) {
        std::atomic<std::uint64_t>& a = m_ranges[p].fb;
        std::uint64_t v = a.load(std::memory_order_relaxed);
        while (front(v) < back(v))
            if (a.compare_exchange_weak(v, pack(front(v), back(v) - 1), std::memory_order_relaxed)) {
                b = back(v) - 1;
                return true;
            }
        return false;
    }
    std::unique_ptr<Range[]> m_ranges;
    int m_parts = -1;
    std::vector<std::int64_t> m_bounds;
};

}  // namespace rockslide::dem::detail
