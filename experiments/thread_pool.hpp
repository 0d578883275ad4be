// Work spread over threads: body(i) for every i in [0, n), handed out in order to `jobs`
// workers (the calling thread is one of them). The first exception stops the handing out
// and is rethrown once the workers are done; a stop flag (a signal handler's) stops it
// quietly, the items in flight finishing.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

namespace magnav::experiments {

void parallel_for(std::size_t n, int jobs, const std::function<void(std::size_t)>& body,
                  const std::atomic<bool>* stop = nullptr);

}  // namespace magnav::experiments
