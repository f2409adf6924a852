// Runs the registered C++ tests (check.h): all of them, or those whose names
// contain one of the arguments. Prints a line per case and exits 1 on any failure.
#include <algorithm>
#include <chrono>
#include <cstring>

#include "check.h"

int main(int argc, char **argv) {
    std::vector<check::Case> run;
    for (const check::Case &c : check::cases()) {
        bool wanted = argc < 2;
        for (int i = 1; i < argc; ++i) wanted = wanted || std::strstr(c.name, argv[i]);
        if (wanted) run.push_back(c);
    }
    std::sort(run.begin(), run.end(), [](const check::Case &a, const check::Case &b) {
        return std::strcmp(a.name, b.name) < 0;
    });
    int failed = 0;
    for (const check::Case &c : run) {
        check::failures() = 0;
        const auto start = std::chrono::steady_clock::now();
        c.body();
        const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
        const bool ok = check::failures() == 0;
        failed += !ok;
        std::printf("%s %s (%.2f s)\n", ok ? "ok  " : "FAIL", c.name, took.count());
        std::fflush(stdout);
    }
    std::printf("core tests: %zu run, %d failed: %s\n", run.size(), failed,
                failed ? "FAILED" : "ok");
    return failed || run.empty() ? 1 : 0;
}
