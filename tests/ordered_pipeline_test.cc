// lib/track/ordered_pipeline.h: items consumed in the order produced, at
// most max_in_flight at a time, whatever the threads and the work's
// durations; the first exception of any stage stops the run and is
// rethrown.
#include "pushlab/track/ordered_pipeline.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace pushlab {
namespace {

struct Item {
  int index = 0;
  long squared = 0;
};

// Runs 200 items through the pipeline; the work squares the index after a
// pause that varies with it, so later items often finish first.
struct Outcome {
  std::vector<int> consumed;
  std::vector<long> squares;
  int most_in_flight = 0;
};

Outcome run_items(int threads, size_t max_in_flight, int throw_at_work = -1,
                  int throw_at_produce = -1, bool background = false,
                  int throw_at_consume = -1) {
  Outcome out;
  int next = 0;
  std::atomic<int> in_flight{0};
  std::atomic<int> most{0};
  run_ordered_pipeline<Item>(
      threads, max_in_flight, background,
      [&]() -> std::unique_ptr<Item> {
        if (next == throw_at_produce) throw std::runtime_error("produce");
        if (next == 200) return nullptr;
        auto item = std::make_unique<Item>();
        item->index = next++;
        const int now = ++in_flight;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {
        }
        return item;
      },
      [&](Item& item) {
        if (item.index == throw_at_work) throw std::runtime_error("work");
        std::this_thread::sleep_for(
            std::chrono::microseconds(50 * ((item.index * 7) % 5)));
        item.squared = static_cast<long>(item.index) * item.index;
      },
      [&](std::unique_ptr<Item> item) {
        if (item->index == throw_at_consume) {
          throw std::runtime_error("consume");
        }
        --in_flight;
        out.consumed.push_back(item->index);
        out.squares.push_back(item->squared);
      });
  out.most_in_flight = most.load();
  return out;
}

TEST(OrderedPipeline, ConsumesInTheOrderProducedWithinTheBound) {
  for (const int threads : {1, 2, 3, 8}) {
    for (const size_t bound : {size_t{1}, size_t{4}, size_t{16}}) {
      SCOPED_TRACE(testing::Message()
                   << threads << " threads, " << bound << " in flight");
      const Outcome r = run_items(threads, bound, -1, -1, threads > 1);
      ASSERT_EQ(r.consumed.size(), 200u);
      for (int i = 0; i < 200; ++i) {
        EXPECT_EQ(r.consumed[i], i);
        EXPECT_EQ(r.squares[i], static_cast<long>(i) * i);
      }
      EXPECT_LE(r.most_in_flight, static_cast<int>(bound));
      EXPECT_GE(r.most_in_flight, 1);
    }
  }
}

TEST(OrderedPipeline, FirstExceptionStopsTheRunAndIsRethrown) {
  struct Case {
    int work, produce, consume;
    const char* what;
  };
  for (const Case& c : {Case{57, -1, -1, "work"}, Case{-1, 120, -1, "produce"},
                        Case{-1, -1, 33, "consume"}}) {
    for (const int threads : {1, 3}) {
      SCOPED_TRACE(testing::Message() << c.what << ", " << threads);
      try {
        run_items(threads, 4, c.work, c.produce, threads > 1, c.consume);
        ADD_FAILURE() << "no exception";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), c.what);
      }
    }
  }
}

// No thread, or no room, is taken as one.
TEST(OrderedPipeline, ZeroThreadsOrRoomIsOne) {
  const Outcome none = run_items(0, 0);
  ASSERT_EQ(none.consumed.size(), 200u);
  EXPECT_EQ(none.consumed.back(), 199);
  EXPECT_EQ(none.most_in_flight, 1);
}

// Nothing stops a run whose producer ends at once.
TEST(OrderedPipeline, NoItemsIsAnEmptyRun) {
  int consumed = 0;
  run_ordered_pipeline<Item>(
      3, 4, true, []() -> std::unique_ptr<Item> { return nullptr; },
      [](Item&) {}, [&](std::unique_ptr<Item>) { ++consumed; });
  EXPECT_EQ(consumed, 0);
}

}  // namespace
}  // namespace pushlab
