#include "child_process.hpp"

#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "huecap/error.hpp"

namespace huecap::batch_detail {

namespace fs = std::filesystem;

namespace {

std::vector<char*> argv_of(const fs::path& executable, std::vector<std::string>& words) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(executable.c_str()));
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    return argv;
}

}  // namespace

pid_t start_child(const fs::path& executable, const std::vector<std::string>& args, const fs::path& cwd,
                  const fs::path& log) {
    std::vector<std::string> words = args;
    std::vector<char*> argv = argv_of(executable, words);  // built before fork: no allocation in the child
    const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) throw Error("cannot write " + log.string() + ": " + std::strerror(errno));
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(log_fd);
        throw Error("cannot start " + executable.string() + ": " + std::strerror(errno));
    }
    if (pid == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (::getppid() != parent) ::_exit(128 + SIGTERM);  // the batch died before prctl
        const int null_fd = ::open("/dev/null", O_RDONLY);
        if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
        ::dup2(log_fd, STDOUT_FILENO);
        ::dup2(log_fd, STDERR_FILENO);
        if (::chdir(cwd.c_str()) != 0) ::_exit(126);
        ::execv(executable.c_str(), argv.data());
        const char msg[] = "huecap: error: cannot run the huecap executable\n";
        (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
        ::_exit(127);
    }
    ::close(log_fd);
    return pid;
}

pid_t wait_any_child(int& status) {
    for (;;) {
        const pid_t pid = ::waitpid(-1, &status, 0);
        if (pid >= 0 || errno != EINTR) return pid;
    }
}

bool exited_cleanly(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

std::string describe_exit(int status) {
    if (exited_cleanly(status)) return {};
    if (WIFSIGNALED(status))
        return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" + ::strsignal(WTERMSIG(status)) + ")";
    return "exited with status " + std::to_string(WEXITSTATUS(status));
}

std::string run_capturing_stdout(const fs::path& executable, const std::vector<std::string>& args) {
    int fd[2];
    if (::pipe2(fd, O_CLOEXEC) != 0) throw Error("cannot run " + executable.string() + ": no pipe");
    std::vector<std::string> words = args;
    std::vector<char*> argv = argv_of(executable, words);
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(fd[0]);
        ::close(fd[1]);
        throw Error("cannot run " + executable.string() + ": " + std::strerror(errno));
    }
    if (pid == 0) {
        ::dup2(fd[1], STDOUT_FILENO);
        const int null_fd = ::open("/dev/null", O_RDWR);
        if (null_fd >= 0) {
            ::dup2(null_fd, STDIN_FILENO);
            ::dup2(null_fd, STDERR_FILENO);
        }
        ::execv(executable.c_str(), argv.data());
        ::_exit(127);
    }
    ::close(fd[1]);
    std::string out;
    char buffer[4096];
    for (;;) {
        const ssize_t n = ::read(fd[0], buffer, sizeof buffer);
        if (n > 0) out.append(buffer, static_cast<std::size_t>(n));
        else if (n == 0 || errno != EINTR) break;
    }
    ::close(fd[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!exited_cleanly(status)) throw Error("cannot run " + executable.string() + ": " + describe_exit(status));
    while (!out.empty() && std::isspace(static_cast<unsigned char>(out.back()))) out.pop_back();
    return out;
}

}  // namespace huecap::batch_detail
