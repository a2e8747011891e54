#include "interfaces/campaign/mpi.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#ifdef PINBLAST_HAS_MPI
#include <mpi.h>
#endif

namespace pinblast {

namespace {

// The launcher's environment: Open MPI, then PMI/PMIx (MPICH, Slurm).
int launched_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return 1;
}

std::optional<double> number(const std::string& s) {
  double x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) return std::nullopt;
  return x;
}

std::string full(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

#ifdef PINBLAST_HAS_MPI
enum Tag : int { kAsk = 1, kTask = 2, kResult = 3, kDone = 4 };

void send(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive(int from, int tag, MPI_Status& status) {
  MPI_Probe(from, tag, MPI_COMM_WORLD, &status);
  int n = 0;
  MPI_Get_count(&status, MPI_CHAR, &n);
  std::string text(static_cast<std::size_t>(n), '\0');
  MPI_Recv(text.data(), n, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

// A task: run id, timeout and the scene, one per line (the scene takes the rest).
std::string encode(const RunTask& t) {
  return t.run_id + "\n" + full(t.timeout_s) + "\n" + t.scene_yaml;
}

RunTask decode_task(const std::string& text) {
  RunTask t;
  const auto a = text.find('\n'), b = text.find('\n', a + 1);
  t.run_id = text.substr(0, a);
  t.timeout_s = number(text.substr(a + 1, b - a - 1)).value_or(3600);
  t.scene_yaml = text.substr(b + 1);
  return t;
}
#endif

}  // namespace

std::string encode(const RunResult& r) {
  std::string out = r.run_id + "\n" + (r.done ? "1" : "0") + "\n" + std::to_string(r.exit_code) +
                    "\n" + full(r.wall_s) + "\n" + r.error + "\n";
  for (const auto& [name, value] : r.metrics)
    out += name + "\t" + (value ? full(*value) : std::string("null")) + "\n";
  return out;
}

RunResult decode_result(const std::string& text) {
  std::istringstream in(text);
  RunResult r;
  std::string line;
  std::getline(in, r.run_id);
  std::getline(in, line);
  r.done = line == "1";
  std::getline(in, line);
  r.exit_code = std::atoi(line.c_str());
  std::getline(in, line);
  r.wall_s = number(line).value_or(0);
  std::getline(in, r.error);
  while (std::getline(in, line)) {
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    r.metrics.emplace_back(line.substr(0, tab), number(line.substr(tab + 1)));
  }
  return r;
}

#ifdef PINBLAST_HAS_MPI

MpiSession::MpiSession() {
  if (launched_size() <= 1) return;
  MPI_Init(nullptr, nullptr);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (initialised_) MPI_Finalize();
}

void mpi_coordinate(const MpiSession& mpi, const std::function<std::optional<RunTask>()>& next,
                    const std::function<void(const std::string&)>& started,
                    const std::function<void(const RunResult&)>& finished) {
  int working = mpi.size() - 1;
  bool exhausted = false;
  while (working > 0) {
    MPI_Status status;
    const std::string text = receive(MPI_ANY_SOURCE, MPI_ANY_TAG, status);
    if (status.MPI_TAG == kAsk) {
      std::optional<RunTask> task = exhausted ? std::nullopt : next();
      exhausted = !task;
      if (task) started(task->run_id);
      send(task ? encode(*task) : std::string(), status.MPI_SOURCE, kTask);
    } else if (status.MPI_TAG == kResult) {
      finished(decode_result(text));
    } else if (status.MPI_TAG == kDone) {
      --working;
    }
  }
}

void mpi_work(const MpiSession&, const PoolOptions& options) {
  run_pool(
      options,
      []() -> std::optional<RunTask> {
        send(std::string(), 0, kAsk);
        MPI_Status status;
        const std::string text = receive(0, kTask, status);
        if (text.empty()) return std::nullopt;
        return decode_task(text);
      },
      [](const std::string&) {}, [](const RunResult& r) { send(encode(r), 0, kResult); });
  send(std::string(), 0, kDone);
}

#else

MpiSession::MpiSession() : launched_without_mpi_(launched_size() > 1) {}
MpiSession::~MpiSession() = default;

void mpi_coordinate(const MpiSession&, const std::function<std::optional<RunTask>()>&,
                    const std::function<void(const std::string&)>&,
                    const std::function<void(const RunResult&)>&) {}
void mpi_work(const MpiSession&, const PoolOptions&) {}

#endif

}  // namespace pinblast
