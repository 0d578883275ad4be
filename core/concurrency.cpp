#include "core/concurrency.hpp"

#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace magnav {

void parallel_for(std::size_t n, int jobs, const std::function<void(std::size_t)>& body,
                  const std::atomic<bool>* stop) {
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (std::size_t k = next++; k < n; k = next++) {
      if (stop && stop->load()) return;
      try {
        body(k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = n;  // stop handing out work
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace magnav
