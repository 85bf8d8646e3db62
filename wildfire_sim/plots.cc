#include "plots.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

extern char** environ;

namespace wildfire {
namespace {

std::string ExecutableDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string path(buf, n);
  return path.substr(0, path.rfind('/'));
}

std::string FindScript() {
  if (const char* env = std::getenv("WILDFIRE_PLOT_SCRIPT"); env && *env) return env;
  const std::string dir = ExecutableDir();
  for (const std::string& c :
       {dir + "/../../scripts/plot_run.py", dir + "/../share/wildfire-swarm/plot_run.py"})
    if (access(c.c_str(), R_OK) == 0) return c;
  return "";
}

}  // namespace

int RenderPlots(const std::string& run_dir, bool quiet) {
  const std::string script = FindScript();
  if (script.empty()) {
    std::fprintf(stderr, "plots: scripts/plot_run.py not found near %s; set WILDFIRE_PLOT_SCRIPT\n",
                 ExecutableDir().c_str());
    return -1;
  }
  // The interpreter scripts/setup.sh provides (Debian's, with numpy, matplotlib and yaml),
  // as the scripts themselves name it: not whichever python3 is first on PATH.
  static const char kPython[] = "/usr/bin/python3";
  std::vector<std::string> args = {kPython, script, run_dir};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid;
  const int err = posix_spawn(&pid, kPython, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) {
    std::fprintf(stderr, "plots: cannot run %s: %s (scripts/setup.sh installs it)\n", kPython,
                 std::strerror(err));
    return -1;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (rc != 0) std::fprintf(stderr, "plots: %s failed (status %d)\n", script.c_str(), rc);
  return rc;
}

}  // namespace wildfire
