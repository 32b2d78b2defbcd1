// cli_process.h — runs the built `tessera` binary (the TESSERA_CLI path the
// test binary is compiled with) as a child process, for the few end-to-end
// tests per command: exit status, stdout and stderr. Everything else tests
// the commands' library functions in-process.
#pragma once

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/temp_dir.h"

#ifndef TESSERA_CLI
#error "cli_process.h needs TESSERA_CLI, the path of the tessera binary"
#endif

namespace tessera::testing {

struct CliResult {
  int exitCode;
  std::string out, err;
};

inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

namespace detail {
inline CliResult collect(const TempDir& dir, int status) {
  CliResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = readWholeFile(dir / "cli.stdout");
  r.err = readWholeFile(dir / "cli.stderr");
  std::filesystem::remove(dir / "cli.stdout");
  std::filesystem::remove(dir / "cli.stderr");
  return r;
}
}  // namespace detail

// Runs `tessera ARGS...` with `dir` as the working directory, after
// `prefix` (a command such as "timeout 60") when one is given.
inline CliResult runCli(const TempDir& dir, const std::vector<std::string>& args, const std::string& prefix = "") {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on " " + string.
  std::string command = "cd ";
  command += shellQuote(dir.path().string());
  command += " && ";
  command += prefix;
  command += ' ';
  command += shellQuote(TESSERA_CLI);
  for (const std::string& a : args) {
    command += ' ';
    command += shellQuote(a);
  }
  command += " >cli.stdout 2>cli.stderr";
  return detail::collect(dir, std::system(command.c_str()));
}

// Runs `tessera ARGS...` in `dir` with its file-size limit (RLIMIT_FSIZE)
// at `maxFileBytes` and SIGXFSZ ignored, so that a write past the limit
// fails with EFBIG as on a full disk (fork and exec directly: only
// async-signal-safe calls between the two).
inline CliResult runCliWithFileSizeLimit(const TempDir& dir, const std::vector<std::string>& args,
                                         rlim_t maxFileBytes) {
  std::vector<std::string> argvStrings = {TESSERA_CLI};
  argvStrings.insert(argvStrings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argvStrings) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string dirName = dir.path().string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dirName.c_str()) != 0) ::_exit(126);
    const int o = ::open("cli.stdout", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open("cli.stderr", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(126);
    const struct rlimit limit = {maxFileBytes, maxFileBytes};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
    ::signal(SIGXFSZ, SIG_IGN);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return detail::collect(dir, status);
}

}  // namespace tessera::testing
