// One run per output folder: OUT/floe.lock names the run that writes there (host,
// pid, start), and a second run on the same folder is refused before it writes
// anything. The holder's rank 0 touches the file every kHeartbeatSeconds, so a lock
// left by a killed run is known as stale (its pid gone on this host, or no touch for
// kStaleSeconds on any host) and taken over, with a line saying so.
#pragma once
#include <mpi.h>

#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace floe {

/// \brief The output folder is in use by another run (the message names it).
class OutputBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputLock {
 public:
  static constexpr int kHeartbeatSeconds = 10;
  static constexpr int kStaleSeconds = 60;

  /// Takes DIR/floe.lock for this run (collective over comm; rank 0 holds it).
  /// Throws OutputBusy on every rank when a live run holds it.
  OutputLock(const std::string& dir, MPI_Comm comm);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  /// What the lock file holds for this process: "host pid start".
  static std::string this_process();

 private:
  void heartbeat();

  std::string path_, mine_;
  bool held_ = false;
  std::thread beat_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
};

}  // namespace floe
