#pragma once
// Items made a few ahead of the caller on a thread of their own: `produce` fills the next item
// on that thread while the caller works on the one before. At most `depth` items wait; the items
// the caller hands back are produced into again (their buffers reused), so memory does not grow
// with the number of items and an item costs no allocation once the buffers have grown. An
// error thrown by `produce` is thrown again by the next() that reaches it, after the items made
// before it.
//
// An owner whose `produce` uses its other members declares its ReadAhead after them, so that
// the thread is stopped (by ReadAhead's destructor) before they are destroyed.
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace huecap {

template <class Item>
class ReadAhead {
public:
    // Fills `item` (an item handed back, or a new one) with the next item; false at the end.
    using Produce = std::function<bool(Item& item)>;
    // Whether an item the caller hands back may be produced into again (false when someone else
    // still holds part of it); none given: always.
    using Reusable = std::function<bool(const Item& item)>;

    explicit ReadAhead(Produce produce, int depth = 3, Reusable reusable = {})
        : produce_(std::move(produce)), reusable_(std::move(reusable)), depth_(std::max(1, depth)) {
        thread_ = std::thread([this] { run(); });
    }

    ~ReadAhead() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        changed_.notify_all();
        thread_.join();  // it finishes the item it is on, then sees stop_
    }

    ReadAhead(const ReadAhead&) = delete;
    ReadAhead& operator=(const ReadAhead&) = delete;

    // The next item into `item`, whose previous contents go back to be produced into again;
    // false at the end, leaving `item` as it was. Throws what `produce` threw.
    bool next(Item& item) {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return !ready_.empty() || ended_; });
        if (ready_.empty()) {
            if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
            return false;
        }
        if (static_cast<int>(free_.size()) < depth_ && (!reusable_ || reusable_(item))) free_.push_back(std::move(item));
        item = std::move(ready_.front());
        ready_.pop_front();
        lock.unlock();
        changed_.notify_all();
        return true;
    }

private:
    void run() {
        for (;;) {
            Item item;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                changed_.wait(lock, [&] { return stop_ || static_cast<int>(ready_.size()) < depth_; });
                if (stop_) return;
                if (!free_.empty()) {
                    item = std::move(free_.back());
                    free_.pop_back();
                }
            }
            bool got = false;
            std::exception_ptr error;
            try {
                got = produce_(item);
            } catch (...) {
                got = false;
                error = std::current_exception();
            }
            {
                std::lock_guard<std::mutex> lock(mutex_);
                if (got) {
                    ready_.push_back(std::move(item));
                } else {
                    ended_ = true;
                    error_ = error;
                }
            }
            changed_.notify_all();
            if (!got) return;
        }
    }

    const Produce produce_;
    const Reusable reusable_;
    const int depth_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<Item> ready_;
    std::vector<Item> free_;
    bool ended_ = false, stop_ = false;
    std::exception_ptr error_;
    std::thread thread_;  // last: started once everything above exists
};

}  // namespace huecap
