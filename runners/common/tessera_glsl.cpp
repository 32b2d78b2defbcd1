// tessera_glsl.cpp — the `tessera glsl` child process, the temporary
// directory it writes into, and reading a whole file (tessera_glsl.h).
#include "tessera_glsl.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "runner.h"

extern char** environ;

namespace runner {

TempDir::TempDir(const std::string& prefix) {
  std::string pattern = (fs::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) fail(pattern + ": cannot create a temporary directory: " + std::strerror(errno));
  path = pattern;
}

TempDir::~TempDir() {
  std::error_code ignored;
  fs::remove_all(path, ignored);
}

fs::path tesseraExecutable() {
  if (const char* env = std::getenv("TESSERA"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) fail("/proc/self/exe: " + ec.message() + " (set TESSERA to the tessera executable)");
  return self.parent_path() / "tessera";
}

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file.string() + ": cannot open: " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) fail(file.string() + ": read error");
  return s.str();
}

void runTesseraGlsl(const fs::path& scene, const fs::path& dir, const std::string& size, const fs::path& log) {
  const fs::path tessera = tesseraExecutable();
  if (access(tessera.c_str(), X_OK) != 0) fail(tessera.string() + ": not an executable (set TESSERA to the tessera executable)");
  std::vector<std::string> args = {tessera.string(), "glsl", scene.string(), "-o", dir.string()};
  if (!size.empty()) args.insert(args.end(), {"--size", size});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) fail(tessera.string() + ": cannot run: " + std::strerror(rc) + " (set TESSERA to the tessera executable)");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) fail(tessera.string() + ": waitpid: " + std::strerror(errno));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    fail("`tessera glsl " + scene.string() + "` failed (" +
         (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                            : "signal " + std::to_string(WTERMSIG(status))) + "):\n" + readFile(log));
  }
}

}  // namespace runner
