// Running a command line, as the CLI tests do: its exit status and everything it wrote to stdout
// and stderr. run_cli runs the `candela` binary the tests were built with (CANDELA_CLI_PATH, a
// compile definition of candela_tests).
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace candela::testing {

struct CommandResult {
    int status = -1;     // the exit status; -1 if it did not exit (a signal) or could not start
    std::string output;  // stdout and stderr together, in the order written
};

// Runs `cmd` with /bin/sh, its stderr (of the last command, if `cmd` is a list) merged into
// stdout, and waits for it.
inline CommandResult run_command(const std::string& cmd) {
    CommandResult r;
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    if (!p) return r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

#ifdef CANDELA_CLI_PATH
// `candela ARGS`: `args` is shell words, as typed after the command's name.
inline CommandResult run_cli(const std::string& args) {
    return run_command(std::string(CANDELA_CLI_PATH) + " " + args);
}
#endif

}  // namespace candela::testing
