#pragma once
// Running the oris program (or any shell command) from a test: exit code, stdout, stderr.
// Tests that use it define ORIS_BINARY (the program's path) at compile time.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

namespace oris::test {

struct Run {
    int code = -1;
    std::string out, err;
};

//! A scratch folder per test process: <tmp>/<name>_<pid>.
inline std::filesystem::path scratch_dir(const std::string& name) {
    auto d = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
}

//! Runs `cmd_line` through the shell; stderr goes to a file in `scratch` and is read back.
inline Run run_shell(const std::string& cmd_line, const std::filesystem::path& scratch) {
    const std::filesystem::path err = scratch / "stderr.txt";
    Run r;
    FILE* pipe = popen((cmd_line + " 2>" + err.string()).c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buf{};
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
    const int status = pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream e(err);
    r.err.assign(std::istreambuf_iterator<char>(e), {});
    return r;
}

#ifdef ORIS_BINARY
//! Runs `oris ARGS`.
inline Run run_oris(const std::string& args, const std::filesystem::path& scratch) {
    return run_shell(std::string(ORIS_BINARY) + " " + args, scratch);
}
#endif

}  // namespace oris::test
