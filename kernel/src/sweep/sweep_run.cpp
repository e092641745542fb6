// `alula sweep`: the cases of a study, each its own `alula run` child process in its own
// directory; finished cases skipped by their hash; the table built from the directories.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "alula/config/error.hpp"
#include "alula/config/overrides.hpp"
#include "alula/config/source.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/loader.hpp"
#include "alula/kernel/log.hpp"
#include "alula/kernel/output.hpp"
#include "alula/kernel/row_file.hpp"
#include "alula/kernel/sweep.hpp"
#include "alula/version.hpp"
#include "sweep_spec.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace alula::kernel::sweep {
namespace {

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("alula") : p.string();
}

// What identifies the build a case ran with: Alula's version and every plugin file on
// the search path (name, size, modification time), so a rebuilt plugin reruns a case.
std::string build_identity() {
  std::string id = ALULA_SDK_VERSION;
  for (const auto& d : plugin_search_path()) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("libalula_", 0) != 0 || e.path().extension() != ".so") continue;
      const auto size = fs::file_size(e.path(), ec);
      const auto time = fs::last_write_time(e.path(), ec).time_since_epoch().count();
      files.push_back(n + ":" + std::to_string(size) + ":" + std::to_string(time));
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) id += ";" + f;
  }
  return id;
}

// The case's effective config (base + overrides) hashed with the build's identity; an
// override that does not apply is the case's failure, reported in the table.
std::string case_hash(const Spec& s, const Case& c, const std::string& build,
                      std::string& error) {
  try {
    config::Source src = config::load_file(s.base.string());
    for (const auto& o : c.overrides) config::apply_override(src, o);
    return fnv1a_hex(src.root.dump() + "|" + build);
  } catch (const std::exception& e) {
    error = e.what();
    return "";
  }
}

json read_json(const fs::path& f) {
  std::ifstream in(f);
  if (!in) return nullptr;
  return json::parse(in, nullptr, false);
}

// A case whose directory holds an "ok" summary of a run with this hash.
bool finished(const fs::path& dir, const std::string& hash) {
  const json c = read_json(dir / "case.json");
  const json s = read_json(dir / "summary.json");
  return c.is_object() && s.is_object() && c.value("hash", "") == hash &&
         s.value("status", "") == "ok";
}

// Runs `alula run` for the case in its directory, output into alula.log; waits.
int run_child(const Spec& s, const Case& c, const fs::path& dir) {
  std::vector<std::string> args = {self_exe(),
                                   "run",
                                   s.base.string(),
                                   "-o",
                                   dir.string(),
                                   "--threads",
                                   std::to_string(s.threads_per_case)};
  for (const auto& o : c.overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_file = (dir / "alula.log").string();
  const pid_t pid = fork();
  if (pid < 0) throw KernelError("sweep: cannot start a case: fork failed");
  if (pid == 0) {
    const int fd =
        ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int null = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    if (null >= 0) ::dup2(null, 0);
    ::execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// probes.csv as columns by name (the first column is the abscissa).
std::map<std::string, std::vector<double>> read_columns(const fs::path& f,
                                                        std::string& abscissa) {
  std::map<std::string, std::vector<double>> cols;
  std::ifstream in(f);
  std::string line;
  if (!std::getline(in, line)) return cols;
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  if (!names.empty()) abscissa = names[0];
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::size_t k = 0;
    for (std::string v; std::getline(ls, v, ',') && k < names.size(); ++k)
      cols[names[k]].push_back(std::strtod(v.c_str(), nullptr));
  }
  return cols;
}

// The statistic of column y over the rows whose window value w lies in [from, to]; t is
// the abscissa (time), for the trapezoidal mean and the rate.
double statistic(const Collect& c, const std::vector<double>& w,
                 const std::vector<double>& t, const std::vector<double>& y) {
  const double nan = std::nan("");
  if (y.empty() || w.size() != y.size() || t.size() != y.size()) return nan;
  if (c.stat == Collect::Stat::Final) return y.back();
  double best = nan, area = 0.0, span = 0.0;
  long first = -1, last = -1;
  for (std::size_t k = 0; k < y.size(); ++k) {
    // A tolerance of 1e-9 of the window's scale: a row meant to be at `from` (a cycle
    // boundary) is printed with 12 digits.
    const double tol = 1e-9 * (1.0 + std::abs(w[k]));
    if (w[k] < c.from - tol || w[k] > c.to + tol) continue;
    if (first < 0) {
      first = static_cast<long>(k);
    } else {
      area += 0.5 * (y[k] + y[k - 1]) * (t[k] - t[k - 1]);
      span += t[k] - t[k - 1];
    }
    last = static_cast<long>(k);
    if (c.stat == Collect::Stat::Max)
      best = std::isnan(best) ? y[k] : std::max(best, y[k]);
    if (c.stat == Collect::Stat::Min)
      best = std::isnan(best) ? y[k] : std::min(best, y[k]);
  }
  if (first < 0) return nan;
  const auto f = static_cast<std::size_t>(first), l = static_cast<std::size_t>(last);
  switch (c.stat) {
    case Collect::Stat::Mean:
      return span > 0.0 ? area / span : nan;
    case Collect::Stat::Change:
      return y[l] - y[f];
    case Collect::Stat::Rate:
      return t[l] > t[f] ? (y[l] - y[f]) / (t[l] - t[f]) : nan;
    default:
      return best;
  }
}

std::string number_text(double v) {
  if (std::isnan(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

std::string csv_cell(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// One row of sweep.csv from the case's directory.
std::string table_row(const Spec& s, const Case& c, const fs::path& dir) {
  std::string row = std::to_string(c.index);
  for (const auto& v : c.values)
    row += "," + csv_cell(v.is_number() ? number_text(v.get<double>()) : v.dump());
  const json summary = read_json(dir / "summary.json");
  const json info = read_json(dir / "case.json");
  std::string abscissa;
  const auto cols = read_columns(dir / "probes.csv", abscissa);
  for (const auto& col : s.collect) {
    double v = std::nan("");
    if (!col.probe.empty()) {
      const auto it = cols.find(col.probe);
      const auto ts = cols.find(abscissa);
      const auto ws = cols.find(col.window.empty() ? abscissa : col.window);
      if (it != cols.end() && ts != cols.end() && ws != cols.end())
        v = statistic(col, ws->second, ts->second, it->second);
    } else if (summary.is_object()) {
      const json::json_pointer p(col.summary);
      if (summary.contains(p) && summary.at(p).is_number())
        v = summary.at(p).get<double>();
    }
    row += "," + number_text(v);
  }
  std::string status = "not run", message;
  if (info.is_object() && info.contains("error")) {
    status = "failed";
    message = info["error"].get<std::string>();
  } else if (summary.is_object()) {
    status = summary.value("status", "unknown");
    message = summary.value("reason", "");
  }
  row += "," + status + "," + csv_cell(message);
  const double wall =
      summary.is_object() ? summary.value("wall_time_s", std::nan("")) : std::nan("");
  row += "," + number_text(wall) + "\n";
  return row;
}

void write_table(const Spec& s, const std::vector<Case>& all, const fs::path& out) {
  std::string text = "case";
  for (const auto& p : s.parameters) text += "," + csv_cell(p.name);
  for (const auto& c : s.collect) text += "," + csv_cell(c.name);
  text += ",status,message,wall_time_s\n";
  for (const auto& c : all) text += table_row(s, c, out / c.dir);
  write_file_atomically(out / "sweep.csv", text);
}

// The local engine: up to N cases at a time, each run by its own thread waiting for its
// child process.
class LocalEngine : public Engine {
 public:
  explicit LocalEngine(int workers) : workers_(workers) {}
  std::string name() const override { return "local"; }
  void run(const std::vector<std::size_t>& todo,
           const std::function<void(std::size_t)>& run_case) override {
    std::size_t next = 0;
    std::mutex m;
    auto worker = [&] {
      for (;;) {
        std::size_t k;
        {
          std::lock_guard<std::mutex> lock(m);
          if (next == todo.size()) return;
          k = todo[next++];
        }
        run_case(k);
      }
    };
    std::vector<std::thread> pool;
    const int n = std::max(1, std::min<int>(workers_, static_cast<int>(todo.size())));
    for (int i = 0; i < n; ++i) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }

 private:
  int workers_;
};

}  // namespace

std::unique_ptr<Engine> local_engine(int workers) {
  if (workers <= 0)
    workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::make_unique<LocalEngine>(workers);
}

int command_sweep(const Options& o) {
  try {
    // --collect DIR: the table from the directory alone.
    if (!o.collect.empty()) {
      const json j = read_json(o.collect / "sweep.json");
      if (!j.is_object())
        throw KernelError("sweep --collect " + o.collect.string() +
                          ": no sweep.json there (not a sweep's output directory)");
      const Spec s = spec_from_json(j, o.collect / "sweep.json");
      write_table(s, cases(s), o.collect);
      log().info("sweep: table {}", (o.collect / "sweep.csv").string());
      return 0;
    }
    const Spec s = read_spec(o.sweep_file);
    const std::vector<Case> all = cases(s);
    const fs::path out = o.output_dir.empty()
                             ? fs::path("out") / fs::path(o.sweep_file).stem()
                             : o.output_dir;
    fs::create_directories(out);
    std::unique_ptr<Engine> own;
    Engine* engine = o.engine;
    if (engine == nullptr) {
      own = local_engine(o.workers);
      engine = own.get();
    }
    // The study as run (base path absolute): `--collect DIR` and array tasks need only
    // DIR. Written by one process of the engine.
    if (engine->writes_table())
      write_file_atomically(out / "sweep.json", spec_json(s).dump(2) + "\n");
    const std::string build = build_identity();

    std::vector<std::size_t> todo;
    if (o.case_index >= 0) {
      if (static_cast<std::size_t>(o.case_index) >= all.size())
        throw KernelError("sweep: case index " + std::to_string(o.case_index) +
                          " is beyond the study's " + std::to_string(all.size()) +
                          " cases (0.." + std::to_string(all.size() - 1) + ")");
      todo.push_back(static_cast<std::size_t>(o.case_index));
    } else {
      for (std::size_t k = 0; k < all.size(); ++k) todo.push_back(k);
    }
    // Finished cases (same effective config and build) are not run again.
    std::vector<std::size_t> run;
    std::vector<std::string> hashes(all.size()), errors(all.size());
    std::size_t skipped = 0;
    for (std::size_t k : todo) {
      hashes[k] = case_hash(s, all[k], build, errors[k]);
      if (!hashes[k].empty() && finished(out / all[k].dir, hashes[k]))
        ++skipped;
      else
        run.push_back(k);
    }
    log().info("sweep: {} cases, {} to run ({} finished before), engine {}, output {}",
               all.size(), run.size(), skipped, engine->name(), out.string());

    std::mutex m;
    std::size_t done = 0, failed = 0, running = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto progress = [&] {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::string eta = done == 0
                                  ? "unknown"
                                  : number_text(el / static_cast<double>(done) *
                                                static_cast<double>(run.size() - done) /
                                                std::max<std::size_t>(1, running)) +
                                        " s";
      std::fprintf(stderr, "sweep: %zu/%zu done, %zu running, %zu failed, ETA %s\n", done,
                   run.size(), running, failed, eta.c_str());
    };
    engine->run(run, [&](std::size_t k) {
      const Case& c = all[k];
      const fs::path dir = out / c.dir;
      fs::create_directories(dir);
      json info = {{"case", k}, {"overrides", c.overrides}, {"hash", hashes[k]}};
      int code = 1;
      {
        std::lock_guard<std::mutex> lock(m);
        ++running;
      }
      if (!errors[k].empty()) {
        info["error"] = errors[k];
        write_file_atomically(dir / "case.json", info.dump(2) + "\n");
        fs::remove(dir / "summary.json");
      } else {
        write_file_atomically(dir / "case.json", info.dump(2) + "\n");
        code = run_child(s, c, dir);
      }
      std::lock_guard<std::mutex> lock(m);
      --running;
      ++done;
      if (code != 0) ++failed;
      progress();
    });
    if (engine->writes_table() && o.case_index < 0) {
      write_table(s, all, out);
      log().info("sweep: {} cases, {} failed; table {}", all.size(), failed,
                 (out / "sweep.csv").string());
    }
    return failed == 0 ? 0 : 1;
  } catch (const config::ConfigError& e) {
    log().error("{}", e.what());
  } catch (const std::exception& e) {
    log().error("{}", e.what());
  }
  return 1;
}

}  // namespace alula::kernel::sweep
