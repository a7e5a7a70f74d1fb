#include "remora_campaign/subprocess.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <poll.h>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace remora::campaign {

namespace {

[[noreturn]] void exec_child(const std::vector<std::string>& arguments, int out, int err) {
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    std::vector<char*> argv;
    for (const std::string& argument : arguments)
        argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    const std::string message = "cannot run " + arguments[0] + ": " + std::strerror(errno) + "\n";
    (void)!write(STDERR_FILENO, message.data(), message.size());
    _exit(127);
}

// Reads both pipes until the child closes them; polled together so that a child filling one
// pipe while we block on the other cannot deadlock.
void drain(int out, int err, ProgramOutput& output) {
    std::array<pollfd, 2> pipes{{{out, POLLIN, 0}, {err, POLLIN, 0}}};
    std::array<std::string*, 2> texts{&output.out, &output.err};
    std::array<char, 4096> buffer{};
    for (int open = 2; open > 0;) {
        if (poll(pipes.data(), pipes.size(), -1) < 0) {
            if (errno == EINTR) continue;
            throw std::runtime_error(std::string("poll failed: ") + std::strerror(errno));
        }
        for (std::size_t index = 0; index < pipes.size(); ++index) {
            if (pipes[index].fd < 0 || pipes[index].revents == 0) continue;
            const ssize_t count = read(pipes[index].fd, buffer.data(), buffer.size());
            if (count > 0) {
                texts[index]->append(buffer.data(), static_cast<std::size_t>(count));
                continue;
            }
            if (count < 0 && errno == EINTR) continue;
            close(pipes[index].fd);
            pipes[index].fd = -1;
            --open;
        }
    }
}

} // namespace

ProgramOutput run_program(const std::vector<std::string>& arguments) {
    if (arguments.empty()) throw std::invalid_argument("run_program: no program given");
    int out[2], err[2];
    if (pipe(out) != 0 || pipe(err) != 0)
        throw std::runtime_error("cannot make pipes to run " + arguments[0]);
    const pid_t child = fork();
    if (child < 0) throw std::runtime_error("cannot fork to run " + arguments[0]);
    if (child == 0) {
        close(out[0]);
        close(err[0]);
        exec_child(arguments, out[1], err[1]);
    }
    close(out[1]);
    close(err[1]);
    ProgramOutput output;
    drain(out[0], err[0], output);
    int status = 0;
    while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    output.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return output;
}

} // namespace remora::campaign
