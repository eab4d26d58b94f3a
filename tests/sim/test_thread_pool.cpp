// Tests include/iapf/sim/thread_pool.hpp: a worker thread that cannot be started (std::thread
// throws std::system_error, e.g. under RLIMIT_AS or RLIMIT_NPROC) is an error the constructor
// reports, after joining the workers it had started; it never hangs (issue 13, item 3). The
// failure is injected through ThreadStarter, the same way for the pool and the Simulator.
#include <atomic>
#include <catch2/catch.hpp>
#include <future>
#include <iapf/all.hpp>
#include <system_error>
#include <thread>

#include "support/bare_scenario.hpp"
#include "support/crowded_scenario.hpp"

using namespace iapf;

namespace {

std::atomic<int> g_started{0};
std::atomic<int> g_finished{0};
int g_fail_at = 0;  ///< the starter throws for this start (1-based) and every later one

std::thread failing_starter(std::function<void()> body) {
  if (g_started.load() + 1 >= g_fail_at)
    throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again),
                            "injected: cannot start a thread");
  ++g_started;
  return std::thread([body = std::move(body)] {
    body();
    ++g_finished;
  });
}

/// Runs f on another thread and fails the test if it does not end within 20 s (the bug: the
/// constructor blocked forever in pthread_cond_destroy). On a hang the test process must not
/// wait for the stuck thread either, so it is detached and the process exits.
template <class F>
void require_ends(F f) {
  std::packaged_task<void()> task(std::move(f));
  std::future<void> done = task.get_future();
  std::thread t(std::move(task));
  if (done.wait_for(std::chrono::seconds(20)) != std::future_status::ready) {
    t.detach();
    FAIL_CHECK("did not end within 20 s: a hang");
    std::_Exit(1);
  }
  t.join();
  done.get();
}

}  // namespace

TEST_CASE("ThreadPool reports a thread it cannot start and joins the ones it did",
          "[thread_pool]") {
  for (int fail_at : {1, 2, 5}) {
    INFO("the start of worker " << fail_at << " of 7 fails");
    g_started = 0;
    g_finished = 0;
    g_fail_at = fail_at;
    bool threw = false;
    require_ends([&] {
      try {
        ThreadPool pool(8, failing_starter);
      } catch (const std::system_error& e) {
        threw = e.code() == std::errc::resource_unavailable_try_again;
      }
    });
    CHECK(threw);
    CHECK(g_started.load() == fail_at - 1);
    CHECK(g_finished.load() == g_started.load());  // every started worker was joined
  }
}

TEST_CASE("ThreadPool with a working starter runs every chunk", "[thread_pool]") {
  g_started = 0;
  g_finished = 0;
  g_fail_at = 1000;
  {
    ThreadPool pool(4, failing_starter);
    REQUIRE(pool.size() == 4);
    std::atomic<int> sum{0};
    pool.run(100, [&](std::size_t c, unsigned) { sum += static_cast<int>(c); });
    CHECK(sum.load() == 4950);
  }
  CHECK(g_started.load() == 3);
  CHECK(g_finished.load() == 3);
}

TEST_CASE("Simulator passes a thread that cannot be started on as std::system_error",
          "[thread_pool][simulator]") {
  g_started = 0;
  g_finished = 0;
  g_fail_at = 3;
  SimulatorOptions options;
  options.threads = 6;
  options.start_thread = failing_starter;
  // 100 UAVs: more than one chunk of work, so the pool starts its workers.
  const Scenario<double> sc = iapf_test::crowded(100, 0, 400, Algorithm::iapf_consensus, 5);
  REQUIRE(validate(sc).empty());  // the only failure is the thread
  bool threw = false;
  require_ends([&] {
    try {
      Simulator<double> sim(sc, options);
    } catch (const std::system_error&) {
      threw = true;
    }
  });
  CHECK(threw);
  CHECK(g_finished.load() == 2);
}

TEST_CASE("a Simulator with no work to share starts no worker thread", "[thread_pool][simulator]") {
  g_started = 0;
  g_finished = 0;
  g_fail_at = 1;  // any start throws
  SimulatorOptions options;
  options.threads = 6;
  options.start_thread = failing_starter;
  Scenario<double> sc = iapf_test::bare<double>(2);
  iapf_test::link(sc, 0, 1);
  sc.uavs[1].start.position = Vec3<double>(10, 0, 0);
  sc.uavs[1].formation_offset = Vec3<double>(10, 0, 0);
  REQUIRE(validate(sc).empty());
  Simulator<double> sim(sc, options);  // would throw had it started a worker
  CHECK(sim.threads() == 1);
  CHECK(g_started.load() == 0);
  sim.step();
  CHECK(sim.states()[0].position.allFinite());
}
