#pragma once

// Batches that release the GIL and stop at the next item when Ctrl-C is pressed.

#include <functional>

namespace trigrasp::python {

// 0: all cores, as the library counts them; otherwise `threads`.
int ResolveThreads(int threads);

// Runs body(i) for every i in [0, count) on up to `threads` threads (the library's pool, the
// calling thread among them) with the GIL released; the threads take the items in chunks of
// `chunk` consecutive ones. The calling thread checks for signals (PyErr_CheckSignals) before
// each of its items, at most every few milliseconds; when a handler raises (Ctrl-C:
// KeyboardInterrupt) no thread starts another item, and once the items under way are done the
// Python error is raised (pybind11::error_already_set). The first exception a body throws is
// rethrown likewise, after every thread stopped. Call with the GIL held.
void RunInterruptible(long count, int threads, long chunk, const std::function<void(long)>& body);

}  // namespace trigrasp::python
