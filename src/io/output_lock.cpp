#include "io/output_lock.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace floe {

namespace fs = std::filesystem;

namespace {

std::string host_name() {
  char h[256] = {0};
  gethostname(h, sizeof h - 1);
  return h;
}

/// Whether process pid runs on this host: it exists and is not a zombie (a rank
/// killed under mpirun stays one until something reaps it, which in a container
/// may be never).
bool running(long pid) {
  if (pid <= 0 || (kill(pid_t(pid), 0) != 0 && errno == ESRCH)) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  std::getline(stat, text);
  size_t close = text.rfind(')');  // "pid (name) state ...": the name may hold spaces
  if (close == std::string::npos || close + 2 >= text.size()) return true;
  char state = text[close + 2];
  return state != 'Z' && state != 'X';
}

/// The holder a lock file names, and whether it is gone: on this host its pid
/// no longer runs (or is a zombie); on any host the file has not been touched for kStaleSeconds.
struct Holder {
  std::string host, started;
  long pid = 0;
  double idle = 0;  // seconds since the holder last touched the file
  bool stale() const {
    if (idle > OutputLock::kStaleSeconds) return true;
    return host == host_name() && !running(pid);
  }
  std::string text() const {
    return "pid " + std::to_string(pid) + " on host " + host + " (started " + started + ")";
  }
};

bool read_holder(const std::string& path, Holder& h) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  std::getline(in, line);
  std::istringstream words(line);
  words >> h.host >> h.pid;
  std::getline(words >> std::ws, h.started);
  struct stat st {};
  if (stat(path.c_str(), &st) == 0) h.idle = std::difftime(std::time(nullptr), st.st_mtime);
  return !h.host.empty();
}

/// Creates the file with `text` only if it does not exist (O_EXCL: of two runs
/// that start together, one wins).
bool create_exclusive(const std::string& path, const std::string& text) {
  int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) return false;
  bool ok = write(fd, text.data(), text.size()) == ssize_t(text.size());
  close(fd);
  return ok;
}

/// Rank 0's attempt: "" when the lock is ours, else why not.
std::string take(const std::string& dir, const std::string& path, const std::string& mine) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create the output folder " + dir + ": " + ec.message();
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (create_exclusive(path, mine)) return "";
    Holder h;
    if (!read_holder(path, h)) continue;  // removed meanwhile, or being written
    if (!h.stale())
      return "the output folder " + dir + " is in use by the run of " + h.text() + " (" + path +
             "); give this run another --out, or remove the lock if that run is gone";
    std::printf("floe: taking over %s, left by the run of %s, which is gone\n", path.c_str(),
                h.text().c_str());
    fs::remove(path, ec);
  }
  return "cannot take " + path + " (another run is taking it)";
}

}  // namespace

std::string OutputLock::this_process() {
  std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  return host_name() + " " + std::to_string(long(getpid())) + " " + when + "\n";
}

OutputLock::OutputLock(const std::string& dir, MPI_Comm comm)
    : path_((fs::path(dir) / "floe.lock").string()), mine_(this_process()) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::string why;
  if (rank == 0) why = take(dir, path_, mine_);
  int n = int(why.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, comm);
  why.resize(n);
  MPI_Bcast(&why[0], n, MPI_CHAR, 0, comm);
  if (!why.empty()) throw OutputBusy(why);
  held_ = rank == 0;
  if (held_) beat_ = std::thread([this] { heartbeat(); });
}

void OutputLock::heartbeat() {
  std::unique_lock<std::mutex> lock(m_);
  while (!cv_.wait_for(lock, std::chrono::seconds(kHeartbeatSeconds), [this] { return stop_; }))
    utimensat(AT_FDCWD, path_.c_str(), nullptr, 0);  // now
}

OutputLock::~OutputLock() {
  if (!held_) return;
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
  }
  cv_.notify_all();
  beat_.join();
  // Only our own lock goes (a run that took it over as stale holds it now).
  std::ifstream in(path_);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  if (text == mine_) std::remove(path_.c_str());
}

}  // namespace floe
