#pragma once
// One job at a time on a thread of its own, reused: the capture detects the right view there
// while the caller's thread detects the left. A thread per frame would cost its start every
// frame; this one waits on a condition variable between jobs.
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace huecap {

class BackgroundJob {
public:
    BackgroundJob();
    ~BackgroundJob();
    BackgroundJob(const BackgroundJob&) = delete;
    BackgroundJob& operator=(const BackgroundJob&) = delete;

    // Starts `job` (the previous one must have been waited for).
    void start(std::function<void()> job);
    // Waits for the job started last; rethrows what it threw.
    void wait();

private:
    void run();

    std::mutex mutex_;
    std::condition_variable changed_;
    std::function<void()> job_;
    bool busy_ = false, stop_ = false;
    std::exception_ptr error_;
    std::thread thread_;
};

}  // namespace huecap
