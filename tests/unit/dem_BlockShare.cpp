// The sharing of block loops among threads (dem/detail/BlockShare.hpp): every block is
// handed out exactly once, each thread starts on its own part in ascending order, and a
// thread that is done takes over the rest of a slow one's part.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <utility>
#include <vector>

#include "dem/detail/BlockShare.hpp"

namespace {

using rockslide::dem::detail::BlockShare;

// Runs share over nt threads; returns, per block, the thread that took it (-1: none) and
// counts how many times each block was handed out.
std::vector<int> runShare(BlockShare& share, int nt, std::int64_t nb, std::vector<int>& count,
                          int slowThread = -1) {
    std::vector<std::atomic<int>> times(static_cast<std::size_t>(nb));
    std::vector<int> taker(static_cast<std::size_t>(nb), -1);
#pragma omp parallel num_threads(nt)
    {
        const int tid = omp_get_thread_num();
        share.run(tid, omp_get_num_threads(), [&](std::int64_t b) {
            times[static_cast<std::size_t>(b)].fetch_add(1);
            taker[static_cast<std::size_t>(b)] = tid;
            if (tid == slowThread) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        });
    }
    count.assign(static_cast<std::size_t>(nb), 0);
    for (std::int64_t b = 0; b < nb; ++b) count[static_cast<std::size_t>(b)] = times[static_cast<std::size_t>(b)].load();
    return taker;
}

TEST(BlockShare, HandsOutEveryBlockOnceForAnyPlan) {
    for (int nt : {1, 2, 3, 4}) {
        for (std::int64_t nb : {0, 1, 7, 100, 1001}) {
            BlockShare share;
            share.resetEven(nb, nt);
            std::vector<int> count;
            runShare(share, nt, nb, count);
            for (std::int64_t b = 0; b < nb; ++b) ASSERT_EQ(count[static_cast<std::size_t>(b)], 1) << nt << " " << nb << " " << b;
            // Uneven parts, more parts than threads, and an empty part.
            if (nb == 0) continue;
            share.reset({0, 0, nb / 3, nb / 3 + 1, nb});
            runShare(share, nt, nb, count);
            for (std::int64_t b = 0; b < nb; ++b) ASSERT_EQ(count[static_cast<std::size_t>(b)], 1) << nt << " " << nb << " " << b;
        }
    }
}

TEST(BlockShare, OneThreadTakesItsBlocksInOrder) {
    BlockShare share;
    share.reset({0, 5, 12});
    std::vector<std::int64_t> order;
    share.run(0, 1, [&](std::int64_t b) { order.push_back(b); });
    std::vector<std::int64_t> expect;
    for (std::int64_t b = 0; b < 12; ++b) expect.push_back(b);
    EXPECT_EQ(order, expect);
    // A part already taken is not handed out again until the next reset.
    order.clear();
    share.run(0, 1, [&](std::int64_t b) { order.push_back(b); });
    EXPECT_TRUE(order.empty());
}

TEST(BlockShare, PartsGivenAsRangesRunInTheirOrder) {
    // The force pass runs a part's tail first: parts as ranges, not in block order.
    BlockShare share;
    share.reset(std::vector<std::pair<std::int64_t, std::int64_t>>{{8, 12}, {3, 3}, {0, 8}});
    std::vector<std::int64_t> order;
    share.run(0, 1, [&](std::int64_t b) { order.push_back(b); });
    const std::vector<std::int64_t> expect = {8, 9, 10, 11, 0, 1, 2, 3, 4, 5, 6, 7};
    EXPECT_EQ(order, expect);
    // Two threads: each block once, whoever takes it.
    share.reset(std::vector<std::pair<std::int64_t, std::int64_t>>{{30, 40}, {90, 100}, {0, 30}, {40, 90}});
    std::vector<int> count;
    runShare(share, 2, 100, count);
    for (std::int64_t b = 0; b < 100; ++b) ASSERT_EQ(count[static_cast<std::size_t>(b)], 1) << b;
}

TEST(BlockShare, AFreeThreadTakesOverTheBackOfASlowOnesPart) {
    // Thread 0 sleeps 2 ms per block and thread 1's blocks are instant, so thread 1 must take
    // over much of thread 0's part. In each part the owner's blocks are a run at its front and
    // the helper's a run at its back (thread 0 may even start after thread 1 took it all).
    constexpr std::int64_t nb = 40;
    BlockShare share;
    share.resetEven(nb, 2);
    std::vector<int> count;
    const std::vector<int> taker = runShare(share, 2, nb, count, /*slowThread=*/0);
    for (std::int64_t b = 0; b < nb; ++b) ASSERT_EQ(count[static_cast<std::size_t>(b)], 1);
    for (int part = 0; part < 2; ++part) {
        const std::int64_t b0 = part * nb / 2, b1 = (part + 1) * nb / 2;
        for (std::int64_t b = b0 + 1; b < b1; ++b)
            if (taker[static_cast<std::size_t>(b - 1)] != part)
                EXPECT_NE(taker[static_cast<std::size_t>(b)], part) << "part " << part << " block " << b;
    }
    int takenOver = 0;
    for (std::int64_t b = 0; b < nb / 2; ++b) takenOver += taker[static_cast<std::size_t>(b)] == 1;
    EXPECT_GE(takenOver, 5);
}

}  // namespace
