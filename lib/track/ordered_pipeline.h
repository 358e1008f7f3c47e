#pragma once

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace pushlab {

// Items through three stages: produce (serial, in order; nullptr ends the
// run), work (in parallel) and consume (serial, in the order produced), at
// most max_in_flight of them between produce and consume. The calling
// thread and threads - 1 others run it; a thread with nothing to do sleeps
// on a condition variable. (TBB's parallel_pipeline, which this replaces in
// the tracker, keeps idle workers spinning and yielding: 3-7 % of
// extract's CPU on 2 cores, for the same or a shorter wall time.) With
// background, the last of the other threads runs at nice 19: it takes what
// the others leave idle and never slows them. The first exception a stage
// throws stops the run and is rethrown here once every thread has stopped.
template <typename Item>
void run_ordered_pipeline(
    int threads, size_t max_in_flight, bool background,
    const std::function<std::unique_ptr<Item>()>& produce,
    const std::function<void(Item&)>& work,
    const std::function<void(std::unique_ptr<Item>)>& consume) {
  threads = std::max(threads, 1);
  max_in_flight = std::max<size_t>(max_in_flight, 1);
  std::mutex mutex;
  std::condition_variable changed;
  bool producing = false, produced_all = false, consuming = false;
  size_t next_produced = 0, next_consumed = 0, in_flight = 0;
  std::deque<std::pair<size_t, std::unique_ptr<Item>>> to_work;
  std::map<size_t, std::unique_ptr<Item>> worked;
  std::exception_ptr error;

  // Runs one stage outside the lock. What it throws leaves the lock
  // released and reaches guarded() below, which stops the run.
  const auto outside = [](std::unique_lock<std::mutex>& lock, auto&& stage) {
    lock.unlock();
    stage();
    lock.lock();
  };
  // Each thread takes, in this order: the consumer's role when the next
  // item in order is worked (consuming frees room); the producer's when
  // there is room and fewer items wait than there are threads to take them
  // (it is the serial chain: never the background thread's, which would
  // hold it back); an item to work on; else it waits for a change.
  const auto loop = [&](bool may_produce) {
    std::unique_lock<std::mutex> lock(mutex);
    while (!error) {
      if (!consuming && !worked.empty() &&
          worked.begin()->first == next_consumed) {
        consuming = true;
        while (!error && !worked.empty() &&
               worked.begin()->first == next_consumed) {
          std::unique_ptr<Item> item = std::move(worked.begin()->second);
          worked.erase(worked.begin());
          outside(lock, [&] { consume(std::move(item)); });
          ++next_consumed;
          --in_flight;
          changed.notify_all();  // room for the producer
        }
        consuming = false;
        changed.notify_all();
      } else if (may_produce && !producing && !produced_all &&
                 in_flight < max_in_flight &&
                 to_work.size() < static_cast<size_t>(threads)) {
        producing = true;
        std::unique_ptr<Item> item;
        outside(lock, [&] { item = produce(); });
        producing = false;
        if (item) {
          to_work.emplace_back(next_produced++, std::move(item));
          ++in_flight;
        } else {
          produced_all = true;
        }
        changed.notify_all();
      } else if (!to_work.empty()) {
        std::pair<size_t, std::unique_ptr<Item>> next =
            std::move(to_work.front());
        to_work.pop_front();
        outside(lock, [&] { work(*next.second); });
        worked.emplace(next.first, std::move(next.second));
        changed.notify_all();
      } else if (produced_all && in_flight == 0) {
        break;
      } else {
        changed.wait(lock);
      }
    }
    changed.notify_all();
  };
  // The first exception, a stage's or the bookkeeping's own (bad_alloc),
  // stops the run: every loop sees it and returns; nothing escapes a
  // thread.
  const auto guarded = [&](bool may_produce) {
    try {
      loop(may_produce);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      changed.notify_all();
    }
  };

  std::vector<std::thread> others;
  try {
    others.reserve(static_cast<size_t>(threads - 1));
    for (int k = 1; k < threads; ++k) {
      const bool low = background && k == threads - 1;
      others.emplace_back([&guarded, low] {
        if (low) {
          setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
        }
        guarded(!low);
      });
    }
  } catch (...) {
    // No thread to spare: the ones running finish the run.
  }
  guarded(true);
  for (std::thread& t : others) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace pushlab
