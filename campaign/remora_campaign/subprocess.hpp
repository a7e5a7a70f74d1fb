#pragma once
// Runs a program to completion and keeps what it printed: how the Slurm backend talks to
// sbatch, squeue and scontrol. No shell is involved, so arguments need no quoting.
#include <string>
#include <vector>

namespace remora::campaign {

struct ProgramOutput {
    int exit_code = 0; // 127 when the program could not be started, 128 + N when signal N
    std::string out;
    std::string err;
};

// arguments[0] is looked up on PATH.
ProgramOutput run_program(const std::vector<std::string>& arguments);

} // namespace remora::campaign
