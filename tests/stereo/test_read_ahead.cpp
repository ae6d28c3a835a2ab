// ReadAhead: items in order, at most `depth` waiting, handed-back items produced into again,
// the producer's error after the items before it, and a stop in the middle that does not hang.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "huecap/read_ahead.hpp"

namespace huecap {
namespace {

struct Buffer {
    std::vector<int> values;
    bool keep = false;  // the test still holds it: not to be reused
};

// Items 0..count-1, each a buffer of `size` copies of its number.
struct Counter {
    int count = 0, size = 64;
    std::atomic<int> made{0};
    bool operator()(Buffer& b) {
        const int i = made.load();
        if (i >= count) return false;
        b.values.assign(static_cast<std::size_t>(size), i);
        made.store(i + 1);
        return true;
    }
};

TEST(ReadAhead, ItemsInOrderForEveryDepth) {
    for (const int depth : {1, 2, 3, 8}) {
        for (const int count : {0, 1, 2, 5, 40}) {
            Counter counter;
            counter.count = count;
            ReadAhead<Buffer> ahead([&](Buffer& b) { return counter(b); }, depth);
            Buffer b;
            int seen = 0;
            while (ahead.next(b)) {
                ASSERT_EQ(b.values.size(), 64u);
                EXPECT_EQ(b.values.front(), seen) << "depth " << depth;
                ++seen;
            }
            EXPECT_EQ(seen, count) << "depth " << depth;
            EXPECT_FALSE(ahead.next(b));  // and stays at the end
        }
    }
}

TEST(ReadAhead, ProducesAtMostDepthAhead) {
    for (const int depth : {1, 3, 5}) {
        Counter counter;
        counter.count = 100;
        ReadAhead<Buffer> ahead([&](Buffer& b) { return counter(b); }, depth);
        Buffer b;
        for (int taken = 1; taken <= 10; ++taken) {
            ASSERT_TRUE(ahead.next(b));
            // The producer fills the queue to `depth` waiting items and then waits itself.
            const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
            while (counter.made.load() < taken + depth && std::chrono::steady_clock::now() < until)
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            std::this_thread::sleep_for(std::chrono::milliseconds(2));  // time to overrun, were it able to
            EXPECT_EQ(counter.made.load(), taken + depth) << "depth " << depth;
        }
    }
}

// Counts the items produced into a buffer that had not grown yet (a new allocation).
struct FreshCounter {
    Counter counter;
    int fresh = 0;  // producer thread only; read once the reader has ended
    bool operator()(Buffer& b) {
        const bool grown = b.values.capacity() >= static_cast<std::size_t>(counter.size);
        const bool got = counter(b);
        fresh += got && !grown;
        return got;
    }
};

TEST(ReadAhead, HandedBackItemsAreReusedUnlessHeld) {
    for (const int depth : {1, 2, 4}) {
        FreshCounter reusing;
        reusing.counter.count = 50;
        Buffer b;
        {
            ReadAhead<Buffer> ahead([&](Buffer& x) { return reusing(x); }, depth, [](const Buffer& x) { return !x.keep; });
            int seen = 0;
            while (ahead.next(b)) ++seen;
            EXPECT_EQ(seen, 50);
        }
        // Once grown, buffers cycle: the caller's, the waiting ones, the free ones, the producer's.
        EXPECT_LE(reusing.fresh, 2 * depth + 2) << "depth " << depth;
    }
    // Items the caller keeps are never produced into again: every buffer is new.
    FreshCounter keeping;
    keeping.counter.count = 10;
    std::vector<Buffer> kept;
    {
        ReadAhead<Buffer> ahead([&](Buffer& x) { return keeping(x); }, 2, [](const Buffer& x) { return !x.keep; });
        Buffer k;
        while (ahead.next(k)) {
            k.keep = true;
            kept.push_back(k);
            EXPECT_EQ(k.values.front(), static_cast<int>(kept.size()) - 1);
        }
    }
    EXPECT_EQ(keeping.fresh, 10);
    for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(kept[i].values.back(), static_cast<int>(i));
}

TEST(ReadAhead, ErrorComesAfterTheItemsBeforeIt) {
    int made = 0;
    ReadAhead<Buffer> ahead([&](Buffer& b) {
        if (made == 3) throw std::runtime_error("frame 4 is broken");
        b.values.assign(1, made++);
        return true;
    }, 3);
    Buffer b;
    for (int i = 0; i < 3; ++i) {
        ASSERT_TRUE(ahead.next(b));
        EXPECT_EQ(b.values.front(), i);
    }
    EXPECT_THROW(
        {
            try {
                ahead.next(b);
            } catch (const std::runtime_error& e) {
                EXPECT_STREQ(e.what(), "frame 4 is broken");
                throw;
            }
        },
        std::runtime_error);
    EXPECT_FALSE(ahead.next(b));  // thrown once, then the end
}

TEST(ReadAhead, StopsInTheMiddleWithoutHanging) {
    // An endless producer: destroying the reader after a few items must return.
    for (const int depth : {1, 3}) {
        Counter counter;
        counter.count = 1 << 30;
        {
            ReadAhead<Buffer> ahead([&](Buffer& b) { return counter(b); }, depth);
            Buffer b;
            ASSERT_TRUE(ahead.next(b));
        }
        EXPECT_LE(counter.made.load(), 1 + depth + 1);
    }
}

}  // namespace
}  // namespace huecap
