// The one place the pipeline starts threads. Work goes beside the caller's on a second core
// (start_beside) or is handed out over workers (parallel_for), as a Parallelism allows:
// with threads = 1 none is started and every result is the same, to the bit (the tests
// compare one thread with two wherever work is shared out).
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <future>
#include <type_traits>
#include <utility>

namespace magnav {

// How many cores the pipeline may use. Where a stage shares its work out is its own
// choice (a log long enough to gain from it); this says whether it may.
struct Parallelism {
  int threads = 2;  // the reference machine's cores
  bool parallel() const { return threads > 1; }
};

// f run on a thread of its own when p allows, else on the caller's thread when the future
// is waited on: a future either way (its destructor joins a thread it started, also when
// the caller throws). f must not wait on the caller.
template <class F>
std::future<std::invoke_result_t<std::decay_t<F>>> start_beside(const Parallelism& p, F&& f) {
  return std::async(p.parallel() ? std::launch::async : std::launch::deferred, std::forward<F>(f));
}

// body(i) for every i in [0, n), handed out in order to `jobs` workers (the calling thread
// is one of them). The first exception stops the handing out and is rethrown once the
// workers are done; a stop flag (a signal handler's) stops it quietly, the items in flight
// finishing.
void parallel_for(std::size_t n, int jobs, const std::function<void(std::size_t)>& body,
                  const std::atomic<bool>* stop = nullptr);

}  // namespace magnav
