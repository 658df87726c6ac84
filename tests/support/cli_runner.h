// Runs the dm642tb binary from system tests: arguments quoted for the shell, stdout and stderr
// captured in files under DM642_SYSTEM_OUT/logs, exit code decoded. Needs the compile
// definitions DM642TB_BINARY and DM642_SYSTEM_OUT (tests/system/CMakeLists.txt sets them).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace dm642::testing {

struct RunResult {
    int exit_code = -1;
    std::string out;
    std::string err;
};

inline std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

inline std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// `tag` names the log files, so a failing test's output can be read afterwards.
inline RunResult run_dm642tb(const std::vector<std::string>& args, const std::string& tag) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(DM642_SYSTEM_OUT) / "logs";
    fs::create_directories(dir);
    const std::string out = (dir / (tag + ".out")).string();
    const std::string err = (dir / (tag + ".err")).string();
    std::string command = shell_quote(DM642TB_BINARY);
    for (const auto& a : args)
        command += " " + shell_quote(a);
    command += " >" + shell_quote(out) + " 2>" + shell_quote(err);
    const int status = std::system(command.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

// An empty directory of that name under DM642_SYSTEM_OUT.
inline std::filesystem::path fresh_dir(const std::string& name) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(DM642_SYSTEM_OUT) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

}  // namespace dm642::testing
