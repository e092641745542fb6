// The soak test (issue 19, label soak): a small dynamic model for more than 10^5 steps
// with output on at every step, its resident memory and open files sampled from /proc
// while it runs. After the warm-up (the model, the solver's pattern, the first rows)
// nothing may grow with the step count: a leak of a few bytes a step is megabytes here.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

// VmRSS of a process in kB (0 if it is gone).
long resident_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return 0;
}

long open_files(pid_t pid) {
  std::error_code ec;
  long n = 0;
  for (fs::directory_iterator it("/proc/" + std::to_string(pid) + "/fd", ec), end;
       !ec && it != end; it.increment(ec))
    ++n;
  return n;
}

struct Sample {
  double t;  // s since the start
  long rss_kb, files;
};

}  // namespace

TEST(Soak, MemoryAndOpenFilesStayFlatOverAHundredThousandSteps) {
  const fs::path dir =
      fs::temp_directory_path() / ("alula_soak_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string config =
      std::string(ALULA_SOURCE_DIR) + "/configs/mechanisms/pendulum.json";
  // 100 s of the pendulum: about 160,000 IDA steps, a probe row at each (about 13 MB of
  // probes.csv) and a VTU frame every second.
  const std::vector<std::string> args{ALULA_BIN,
                                      "run",
                                      config,
                                      "-o",
                                      dir.string(),
                                      "--threads",
                                      "1",
                                      "--set",
                                      "/analysis/t_end=100",
                                      "--set",
                                      "/output/interval=0",
                                      "--set",
                                      "/output/vtu_interval=1"};
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 2);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(ALULA_BIN, argv.data());
    _exit(127);
  }
  std::vector<Sample> samples;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    const long rss = resident_kb(pid), files = open_files(pid);
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (rss > 0) samples.push_back({t, rss, files});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  std::ifstream in(dir / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  const long steps = summary["statistics"]["steps"];
  EXPECT_GE(steps, 100000);
  ASSERT_GE(samples.size(), 20u) << "too few samples of a run that short";
  // Warm-up: the first quarter of the samples. Flat: the largest resident size of the
  // last half within 2 MB of the largest of the second quarter (the allocator's own
  // fluctuation; a leak of 16 bytes a step would be 2.5 MB over the run).
  const std::size_t n = samples.size();
  long warm = 0, late = 0;
  for (std::size_t k = n / 4; k < n / 2; ++k) warm = std::max(warm, samples[k].rss_kb);
  for (std::size_t k = n / 2; k < n; ++k) late = std::max(late, samples[k].rss_kb);
  long files_min = samples[n / 4].files, files_max = files_min;
  for (std::size_t k = n / 4; k < n; ++k) {
    files_min = std::min(files_min, samples[k].files);
    files_max = std::max(files_max, samples[k].files);
  }
  std::cout << "  " << steps << " steps in " << samples.back().t << " s; resident "
            << samples.front().rss_kb << " kB at the start, " << warm
            << " kB after the warm-up, " << late
            << " kB at most in the second half; open "
            << "files " << files_min << " .. " << files_max << "\n";
  RecordProperty("resident_after_warmup_kB", std::to_string(warm));
  RecordProperty("resident_second_half_kB", std::to_string(late));
  EXPECT_LE(late, warm + 2048);
  // One more file at most while a VTU frame or the summary is being written.
  EXPECT_LE(files_max - files_min, 1);
  fs::remove_all(dir);
}
